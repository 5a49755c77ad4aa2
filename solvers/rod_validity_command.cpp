// `hyperarm rod-validity --out DIR`: where the design keeps its promise on the planar rod
// (rod_validity.hpp, MATH.md §13): its decay rate and set point against the amplitude, the mass
// ratio and gravity, beside a second design (--compare FILE), with the figure.
#include <cmath>
#include <sstream>

#include "command.hpp"
#include "commands.hpp"
#include "json.hpp"
#include "output.hpp"

namespace hyperarm::cli {
namespace {

struct Design {
  std::string name;
  RodValidity study;
};

const std::vector<RodValidityPoint>& sweep(const RodValidity& v, int which) {
  return which == 0 ? v.amplitude : which == 1 ? v.mass_ratio : v.gravity;
}

// validity_<sweep>.csv: one row per swept value, each design's columns (nan where a design did not
// run the value, or lost the rod).
std::string sweep_csv(const std::vector<Design>& designs, int which) {
  std::ostringstream os;
  os << "value";
  for (std::size_t d = 1; d <= designs.size(); ++d)
    os << ",keeps_" << d << ",tip_error_" << d << ",largest_angle_" << d << ",held_" << d;
  os << "\n";
  const auto& first = sweep(designs[0].study, which);
  for (std::size_t k = 0; k < first.size(); ++k) {
    os << fmt_g(first[k].value, 10);
    for (const Design& d : designs) {
      const RodValidityPoint& p = sweep(d.study, which)[k];
      os << ',' << (p.ok() ? fmt_g(p.keeps, 8) : "nan") << ',' << (p.ok() ? fmt_g(p.tip_error, 8) : "nan")
         << ',' << fmt_g(p.largest_angle, 8) << ',' << (p.ok() ? 1 : 0);
    }
    os << "\n";
  }
  return os.str();
}

std::string figure_script(const std::vector<Design>& designs, double keep) {
  std::ostringstream gp;
  const auto lines = [&](const std::string& file, const std::string& column) {
    std::string s;
    for (std::size_t d = 1; d <= designs.size(); ++d)
      s += (d > 1 ? ", " : "") + std::string("'") + file + "' using 'value':'" + column + "_" +
           std::to_string(d) + "' with linespoints lw 2 pt 7 title '" + designs[d - 1].name + "'";
    return s;
  };
  gp << "set datafile separator ','\nset datafile columnheaders\nset key outside below\nset grid\n"
     << "set terminal pngcairo size 1200,820 font ',10' noenhanced\nset output 'validity.png'\nset format y "
        "'%g'\n"
     << "set multiplot layout 2,3 title 'Where the design holds on the rod: the decay rate it keeps (lost "
        "runs "
        "left out) and its set point'\n"
     << "set logscale x\nset yrange [0:*]\nset ylabel 'decay rate kept (of the linear loop)'\n"
     << "set arrow 1 from graph 0, first " << fmt_g(keep) << " to graph 1, first " << fmt_g(keep)
     << " nohead dt 2\n"
     << "set xlabel 'amplitude: set point q^d(l) [rad]'\nset title 'Amplitude'\nplot "
     << lines("validity_amplitude.csv", "keeps") << "\n"
     << "set xlabel 'mass ratio rho_A l^2 / I_rho'\nset title 'Translational inertia'\nplot "
     << lines("validity_mass_ratio.csv", "keeps") << "\n"
     << "unset logscale x\nset xlabel 'gravity rho_A g l^3 / EI'\nset title 'Gravity'\nplot "
     << lines("validity_gravity.csv", "keeps") << "\nunset arrow 1\nset yrange [*:*]\n"
     << "set logscale xy\nset ylabel '|q(t_end, l) - q^d(l)| [rad]'\nset xlabel 'amplitude [rad]'\n"
     << "set title 'Steady tip error'\nplot " << lines("validity_amplitude.csv", "tip_error") << "\n"
     << "set ylabel 'largest |angle| of the rod [rad]'\nset title 'Largest angle (lost runs too)'\nplot "
     << lines("validity_amplitude.csv", "largest_angle") << "\n"
     << "unset logscale x\nset xlabel 'gravity rho_A g l^3 / EI'\nset ylabel '|q(t_end, l) - q^d(l)| [rad]'\n"
     << "set title 'Steady tip error under gravity'\nplot " << lines("validity_gravity.csv", "tip_error")
     << "\nunset multiplot\n";
  return gp.str();
}

std::string text(const std::vector<Design>& designs, const RodValidityOptions& o, const std::string& out,
                 const std::string& note) {
  std::ostringstream t;
  const auto value = [](double v) { return std::isnan(v) ? std::string("none") : fmt_g(v, 3); };
  const auto lost = [](double v) {
    return std::isnan(v) ? std::string("never lost") : "lost from " + fmt_g(v, 3) + " rad";
  };
  t << "hyperarm rod-validity: " << o.elements << " elements, dt = " << fmt_g(o.dt)
    << " s, t_end = " << fmt_g(o.t_end)
    << " s; a design keeps its promise where its decay rate is >= " << fmt_g(o.keep)
    << " of the linear loop's\n";
  for (const Design& d : designs) {
    const RodValidity& v = d.study;
    t << "  " << d.name << ": linear decay " << fmt_g(v.linear_decay_rate, 4) << "/s; kept up to amplitude "
      << value(v.amplitude_kept) << " rad, " << lost(v.amplitude_lost) << "; kept up to mass ratio "
      << value(v.mass_ratio_kept) << ", gravity rho_A g l^3/EI " << value(v.gravity_kept) << " ("
      << fmt_g(v.wall_time_s, 3) << " s)\n";
  }
  t << "  wrote " << out
    << "/{summary.json,validity_amplitude.csv,validity_mass_ratio.csv,validity_gravity.csv,"
    << "validity.gp" << (note.empty() ? ",validity.png" : "") << "}\n";
  if (!note.empty()) t << "  " << note << "\n";
  return t.str();
}

}  // namespace

CommandResult run_rod_validity(const Scenario& sc, const std::string& config, const std::string& out_dir,
                               const std::string& compare) {
  const std::string name =
      config.empty() ? "default scenario" : std::filesystem::path(config).filename().string();
  std::vector<Design> designs{{name, rod_validity(sc.segment, sc.rod_validity)}};
  if (!compare.empty()) {
    const Scenario other = load_scenario(compare, {});
    designs.push_back(
        {std::filesystem::path(compare).filename().string(), rod_validity(other.segment, sc.rod_validity)});
  }
  for (const Design& d : designs)
    if (!d.study.ok()) {
      CommandResult r;
      r.exit_code = kExitNumericalFailure;
      r.json = {{"status", "failed"}, {"message", d.name + ": " + d.study.message}};
      r.text = "hyperarm rod-validity: FAILED: " + d.name + ": " + d.study.message + "\n";
      return r;
    }
  nlohmann::json j;
  j["status"] = "success";
  for (const Design& d : designs) j["designs"][d.name] = members_json(d.study);
  j["config"] = to_json(sc.resolved);
  const std::filesystem::path dir = output_directory(out_dir);
  write_set(dir,
            {{"validity_amplitude.csv", sweep_csv(designs, 0)},
             {"validity_mass_ratio.csv", sweep_csv(designs, 1)},
             {"validity_gravity.csv", sweep_csv(designs, 2)},
             {"validity.gp", figure_script(designs, sc.rod_validity.keep)}},
            j);
  const std::string note = run_gnuplot(dir, "validity.gp");
  CommandResult r;
  r.json = j;
  r.json["figure"] = note.empty();
  r.text = text(designs, sc.rod_validity, out_dir, note);
  return r;
}

Command rod_validity_command() {
  auto out_dir = std::make_shared<std::string>();
  auto compare = std::make_shared<std::string>();
  Command c;
  c.name = "rod-validity";
  c.help =
      "Where the design holds on the planar rod: its decay and set point against amplitude, mass ratio, "
      "gravity";
  c.options = [out_dir, compare](CLI::App& app, CommonOptions&) {
    app.add_option("--out", *out_dir, "Output directory (summary.json, validity_*.csv, validity.png)")
        ->required();
    app.add_option("--compare", *compare, "A second design's configuration file, studied beside it")
        ->check(CLI::ExistingFile);
  };
  c.run = [out_dir, compare](const Scenario& sc, const CommonOptions& common) {
    return run_rod_validity(sc, common.config_path, *out_dir, *compare);
  };
  c.threads = [](const Scenario& sc) { return sc.rod_validity.threads; };
  return c;
}

}  // namespace hyperarm::cli
