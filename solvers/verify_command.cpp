// `hyperarm verify [--quick] [--out DIR]`: every manufactured-solution study and spectral proof,
// a table per study (grid, error, observed order, expected order, pass/fail), convergence plots.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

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
    gp << "set output '" << v.id << ".png'\nset title '" << v.id
       << "' noenhanced\nset xlabel 'h'\nset ylabel 'error'\n"
       << "set datafile separator ','\nplot '" << v.id
       << ".csv' every ::1 using 2:3 with linespoints pt 7 title 'observed'";
    if (v.expected_order > 0) {
      const auto rows = v.study.rows();
      gp << ", " << rows.back().error << "*(x/" << rows.back().h << ")**" << v.expected_order
         << " dt 2 title 'order " << v.expected_order << "'";
    }
    gp << "\n";
    failed += v.pass ? 0 : 1;
    js.push_back({{"id", v.id}, {"name", v.study.name()}, {"pass", v.pass}, {"criterion", v.criterion}});
    r.text += std::string(v.pass ? "  pass  " : "  FAIL  ") + v.id + "\n";
  }
  write_atomic(dir, "summary.md", md.str());
  write_atomic(dir, "plots.gp", gp.str());
  bool plots = false;
  if (std::system("gnuplot --version >/dev/null 2>&1") == 0)
    plots = std::system(("cd '" + dir.string() + "' && gnuplot plots.gp > gnuplot.log 2>&1").c_str()) == 0;
  else
    std::fprintf(stderr, "hyperarm verify: gnuplot was not found; tables written, no plots\n");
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

}  // namespace hyperarm::cli
