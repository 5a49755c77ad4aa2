// `hyperarm verify [--quick] [--out DIR]`: every manufactured-solution study and spectral proof,
// a table per study (grid, error, observed order, expected order, pass/fail), convergence plots.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <vector>

#include "command.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "hyperarm/verification.hpp"

namespace hyperarm::cli {

CommandResult run_verify(bool quick, const std::string& out_dir) {
  const std::filesystem::path dir = output_directory(out_dir.empty() ? "hyperarm-verify" : out_dir);
  const auto studies = run_verification(quick);
  CommandResult r;
  std::ostringstream md, gp;
  md << "# hyperarm verify" << (quick ? " --quick" : "")
     << "\n\n| study | criterion | result |\n|---|---|---|\n";
  gp << "set terminal pngcairo size 640,420 font ',9'\nset logscale xy\nset grid\nset format y "
        "'10^{%L}'\nset key bottom right\n";
  std::vector<std::string> plot_lines;  // each study's plot command, for its figure and the overview
  int failed = 0;
  nlohmann::json js = nlohmann::json::array();
  for (const auto& v : studies) {
    std::ostringstream t;  // the header line first; what the study is goes to <id>.json
    t << "grid,h,error,observed_order,expected_order,pass\n";
    for (const auto& row : v.study.rows()) {
      char b[200];
      std::snprintf(b, sizeof b, "%lld,%.6e,%.6e,%s,%s,%s\n", row.size, row.h, row.error,
                    std::isnan(row.order) ? "" : std::to_string(row.order).c_str(),
                    v.expected_order > 0 ? std::to_string(v.expected_order).c_str() : "spectral",
                    v.pass ? "pass" : "FAIL");
      t << b;
    }
    const nlohmann::json about = {{"id", v.id},
                                  {"name", v.study.name()},
                                  {"criterion", v.criterion},
                                  {"expected_order", v.expected_order > 0 ? nlohmann::json(v.expected_order)
                                                                          : nlohmann::json("spectral")},
                                  {"pass", v.pass},
                                  {"table", v.id + ".csv"}};
    write_atomic(dir, v.id + ".csv", t.str());
    write_atomic(dir, v.id + ".json", summary_json_text(about));
    md << "| " << v.study.name() << " | " << v.criterion << " | " << (v.pass ? "pass" : "**FAIL**") << " |\n";
    std::ostringstream plot;
    plot << "plot '" << v.id << ".csv' every ::1 using 2:3 with linespoints pt 7 title 'observed'";
    if (v.expected_order > 0) {
      const auto rows = v.study.rows();
      plot << ", " << rows.back().error << "*(x/" << rows.back().h << ")**" << v.expected_order
           << " dt 2 title 'order " << v.expected_order << "'";
    }
    plot_lines.push_back(plot.str());
    gp << "set output '" << v.id << ".png'\nset title '" << v.id
       << "' noenhanced\nset xlabel 'h'\nset ylabel 'error'\n"
       << "set datafile separator ','\n"
       << plot.str() << "\n";
    failed += v.pass ? 0 : 1;
    js.push_back({{"id", v.id}, {"name", v.study.name()}, {"pass", v.pass}, {"criterion", v.criterion}});
    r.text += std::string(v.pass ? "  pass  " : "  FAIL  ") + v.id + "\n";
  }
  // The overview: every study in one figure, four panels a row.
  const int columns = 4, rows = (static_cast<int>(plot_lines.size()) + columns - 1) / columns;
  gp << "set terminal pngcairo size 1280," << 240 * std::max(rows, 1)
     << " font ',7'\nset output 'overview.png'\n"
     << "set multiplot layout " << std::max(rows, 1) << "," << columns
     << " title 'hyperarm verify: each study''s error against h (dashed: the expected order)'\n"
     << "set key off\nset xlabel 'h'\nset ylabel 'error'\n";
  for (std::size_t i = 0; i < plot_lines.size(); ++i)
    gp << "set title '" << studies[i].id << "' noenhanced\n" << plot_lines[i] << "\n";
  gp << "unset multiplot\n";
  write_atomic(dir, "plots.gp", gp.str());
  const std::string note = run_gnuplot(dir, "plots.gp");
  const bool plots = note.empty();
  if (!plots) std::fprintf(stderr, "hyperarm verify: %s\n", note.c_str());
  if (plots) md << "\n![every study's convergence](overview.png)\n";
  write_atomic(dir, "summary.md", md.str());
  r.text = "hyperarm verify" + std::string(quick ? " --quick" : "") + ": " +
           std::to_string(studies.size() - failed) + "/" + std::to_string(studies.size()) +
           " studies pass\n" + r.text + "  wrote " + dir.string() + "/summary.md" +
           (plots ? " and plots" : "") + "\n";
  r.json["studies"] = js;
  r.json["failed"] = failed;
  r.json["quick"] = quick;
  if (failed) r.exit_code = kExitNumericalFailure;
  return r;
}

Command verify_command() {
  struct Own {
    bool quick = false;
    std::string out_dir = "hyperarm-verify";
  };
  auto own = std::make_shared<Own>();
  Command c;
  c.name = "verify";
  c.help = "Run every convergence study and spectral proof; tables and plots";
  c.options = [own](CLI::App& app, CommonOptions& common) {
    app.add_flag("--quick", own->quick, "The subset CI runs");
    app.add_option("--out", own->out_dir, "Output directory (default ./hyperarm-verify)");
    app.add_flag("--json", common.json, "Print the summary as JSON");
  };
  c.standalone = [own](const CommonOptions& common) { return report(run_verify(own->quick, own->out_dir), common.json); };
  return c;
}

}  // namespace hyperarm::cli
