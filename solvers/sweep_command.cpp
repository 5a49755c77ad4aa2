// `hyperarm sweep --over KEY=lo:hi:n ... [--samples M --seed S] --out DIR`: the metrics of the
// design at every point of a grid (or a sample) of numeric configuration keys, on a thread pool
// and over MPI ranks (campaign.hpp), resumable (--resume), one row per point in DIR/points.csv.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "campaign.hpp"
#include "hyperarm/parallel.hpp"
#include "hyperarm/studies.hpp"
#include "cluster.hpp"
#include "command.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "limits.hpp"

namespace hyperarm::cli {
namespace {

// One --over: a key and its range (n values on a grid; sampled when n == 0).
struct Axis {
  std::string key;
  double lo = 0, hi = 0;
  int n = 0;
  bool integer = false;
};

constexpr long long kMaxPoints = 1000000;

double parse_number(const std::string& text, const std::string& spec, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);  // (std::stod throws on subnormals)
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
    throw ConfigError("--over " + spec + ": " + what + " must be a finite number, got '" + text + "'");
  return v;
}

// KEY=lo:hi:n on a grid; KEY=lo:hi (or with :n, ignored) when sampled.
// Why the sweep's points (point_metrics of the top-level segment) do not read `key` ("" when they do).
std::string unread_by_sweep(const std::string& key, bool radius) {
  const auto starts = [&](const char* p) { return key.rfind(p, 0) == 0; };
  if (starts("segment[")) return "a point designs the top-level segment";
  if (starts("export.")) return "export's";
  if (starts("limits.")) return "the command's limits";
  for (const char* k : {"simulation.segments", "simulation.shape_times", "simulation.output_interval"})
    if (key == k) return "the arm's and the outputs'";
  for (const char* p : {"tuning.algorithm", "tuning.local_algorithm", "tuning.max_evaluations", "tuning.ftol_rel",
                        "tuning.xtol_rel", "tuning.max_time_s", "tuning.seed", "tuning.bounds.", "tuning.threads",
                        "tuning.scale_", "tuning.samples", "tuning.spread", "tuning.starts"})
    if (starts(p)) return "tune's search";
  if (starts("robustness.") && !radius) return "the robust radius, with --radius only";
  for (const char* p : {"robustness.map_", "robustness.compare", "robustness.refine", "robustness.threads"})
    if (starts(p)) return "the robustness command's";
  return "";
}

Axis parse_axis(const std::string& spec, bool sampled) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos) throw ConfigError("--over " + spec + ": expected KEY=lo:hi:n");
  Axis a;
  a.key = spec.substr(0, eq);
  const Key* k = find_key(a.key);
  if (!k) {
    const std::string near = closest_key(a.key);
    throw ConfigError("--over " + spec + ": unknown key '" + a.key + "'" +
                      (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  }
  if (k->kind != Kind::number && k->kind != Kind::integer)
    throw ConfigError("--over " + spec + ": " + a.key + " is not a numeric key");
  a.integer = k->kind == Kind::integer;
  std::vector<std::string> parts;
  std::stringstream ss(spec.substr(eq + 1));
  for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
  if (parts.size() != 3 && !(sampled && parts.size() == 2))
    throw ConfigError("--over " + spec + (sampled ? ": expected KEY=lo:hi" : ": expected KEY=lo:hi:n"));
  a.lo = parse_number(parts[0], spec, "lo");
  a.hi = parse_number(parts[1], spec, "hi");
  if (a.lo > a.hi) throw ConfigError("--over " + spec + ": lo must be <= hi");
  if (!sampled) {
    const double n = parse_number(parts[2], spec, "n");
    if (n < 1 || n != std::floor(n) || n > kMaxPoints)
      throw ConfigError("--over " + spec + ": n must be a whole number in [1, " + std::to_string(kMaxPoints) +
                        "]");
    a.n = static_cast<int>(n);
  }
  return a;
}

// The value of key `a` at grid index j, as the text --set takes (round-trips exactly).
std::string grid_value(const Axis& a, int j) {
  const double t = a.n == 1 ? 0.0 : static_cast<double>(j) / (a.n - 1);
  // lo + (hi - lo) t, or the same without forming hi - lo when that overflows (lo, hi near ±max).
  double v = std::isfinite(a.hi - a.lo) ? a.lo + (a.hi - a.lo) * j / std::max(1, a.n - 1)
                                        : a.lo * (1.0 - t) + a.hi * t;
  if (j == a.n - 1) v = a.hi;
  if (a.integer) v = std::round(v);
  return fmt_exact(v);
}

// The points: each a list of values, one per axis, as text.
std::vector<std::vector<std::string>> make_points(const std::vector<Axis>& axes, const SweepOptions& o) {
  std::vector<std::vector<std::string>> pts;
  if (o.samples > 0) {
    std::mt19937_64 rng(o.seed);
    for (int m = 0; m < o.samples; ++m) {
      std::vector<std::string> p;
      for (const Axis& a : axes) {
        double v = 0;
        const bool wide = !std::isfinite(a.hi - a.lo);  // a range whose width overflows
        if (o.distribution == "normal") {
          std::normal_distribution<double> d(wide ? 0.5 * a.lo + 0.5 * a.hi : 0.5 * (a.lo + a.hi),
                                             wide ? 0.25 * a.hi - 0.25 * a.lo : 0.25 * (a.hi - a.lo));
          v = d(rng);
        } else if (wide) {
          const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
          v = a.lo * (1.0 - u) + a.hi * u;
        } else {
          std::uniform_real_distribution<double> d(a.lo, a.hi);
          v = d(rng);
        }
        p.push_back(fmt_exact(a.integer ? std::round(v) : v));
      }
      pts.push_back(std::move(p));
    }
    return pts;
  }
  long long total = 1;
  for (const Axis& a : axes) {
    total *= a.n;
    if (total > kMaxPoints)
      throw ConfigError("--over: the grid has more than " + std::to_string(kMaxPoints) + " points");
  }
  for (long long i = 0; i < total; ++i) {  // the first axis varies slowest
    std::vector<std::string> p(axes.size());
    long long rest = i;
    for (std::size_t k = axes.size(); k-- > 0;) {
      p[k] = grid_value(axes[k], static_cast<int>(rest % axes[k].n));
      rest /= axes[k].n;
    }
    pts.push_back(std::move(p));
  }
  return pts;
}

std::string clean(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '\n' || c == '\r') c = ';';
  return s;
}

std::string num(double v) { return std::isfinite(v) ? fmt_g(v, 12) : "nan"; }

// The row of one point: point, the values, status, the metrics, message.
std::string evaluate_point(const SweepOptions& o, const std::vector<Axis>& axes,
                           const std::vector<std::string>& values, std::size_t index) {
  std::ostringstream row;
  row << index;
  for (const auto& v : values) row << ',' << v;
  const std::size_t nm = PointMetrics::names(o.radius).size();
  auto failed = [&](const std::string& status, const std::string& message) {
    row << ',' << status;
    for (std::size_t k = 0; k < nm; ++k) row << ",nan";
    row << ',' << clean(message) << '\n';
    return row.str();
  };
  std::vector<std::string> sets = o.sets;
  for (std::size_t k = 0; k < axes.size(); ++k) sets.push_back(axes[k].key + "=" + values[k]);
  try {
    Scenario sc = load_scenario(o.config_path, sets);
    sc.tuning.threads = 1;  // the sweep is parallel over its points
    sc.robustness.threads = 1;
    sc.tuning.robustness.threads = 1;
    PointOptions po{.spectrum = sc.spectrum_options, .tuning = sc.tuning, .simulation = sc.simulation, .radius = {}};
    if (o.radius) po.radius = sc.robustness;
    const PointMetrics pm = point_metrics(sc.segment, po);
    if (!pm.ok()) return failed("failed", pm.message);
    const std::vector<double> m = pm.values(o.radius);
    const std::string& message = pm.message;
    row << ",success";
    for (double v : m) row << ',' << num(v);
    row << ',' << clean(message) << '\n';
    return row.str();
  } catch (const ConfigError& ex) {
    return failed("refused", ex.what());
  } catch (const std::invalid_argument& ex) {
    return failed("refused", ex.what());
  } catch (const std::exception& ex) {
    return failed("failed", ex.what());
  }
}

std::string header(const std::vector<Axis>& axes, bool radius) {
  std::string h = "point";
  for (const Axis& a : axes) h += "," + a.key;
  h += ",status";
  for (const auto& m : PointMetrics::names(radius)) h += "," + m;
  return h + ",message\n";
}

// What makes two sweeps the same sweep: the resume check compares these.
nlohmann::json manifest(const Scenario& sc, const SweepOptions& o, std::size_t points) {
  nlohmann::json j;
  j["over"] = o.over;
  j["samples"] = o.samples;
  j["seed"] = o.seed;
  j["distribution"] = o.distribution;
  j["radius"] = o.radius;
  j["points"] = points;
  j["config"] = to_json(sc.resolved);
  return j;
}

// Two swept keys on a grid: points.dat (one block per value of the first) and a heat map of the
// chosen metric with the stability boundary (abscissa = 0).
std::string heat_map(const std::filesystem::path& dir, const std::vector<Axis>& axes,
                     const std::string& metric) {
  std::ifstream in(dir / "points.csv");
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> cols = split_fields(line);
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  };
  const std::size_t cx = col(axes[0].key), cy = col(axes[1].key), cm = col(metric), ca = col("abscissa");
  std::ostringstream dat;
  dat << "# " << axes[0].key << ' ' << axes[1].key << ' ' << metric << " abscissa\n";
  int k = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split_fields(line);
    dat << f[cx] << ' ' << f[cy] << ' ' << f[cm] << ' ' << f[ca] << '\n';
    if (++k % axes[1].n == 0) dat << '\n';
  }
  write_atomic(dir, "points.dat", dat.str());
  std::ostringstream gp;
  gp << "set table 'points_boundary.dat'\nset contour base\nset cntrparam levels discrete 0\nunset surface\n"
     << "splot 'points.dat' using 1:2:4 with lines\nunset table\nunset contour\nset surface\n"
     << "set terminal pngcairo size 760,640 font ',10'\nset output 'heatmap.png'\n"
     << "set title '" << metric << " over " << axes[0].key << " and " << axes[1].key
     << " (line: closed-loop abscissa = 0)'\nset xlabel '" << axes[0].key << "'\nset ylabel '" << axes[1].key
     << "'\nset key outside below\nset cblabel '" << metric << "'\n";
  auto range = [](const Axis& a) {  // the cells' edges
    const double half = 0.5 * (a.hi - a.lo) / (a.n - 1);
    std::ostringstream r;
    r << '[' << fmt_g(a.lo - half, 10) << ':' << fmt_g(a.hi + half, 10) << ']';
    return r.str();
  };
  gp << "set xrange " << range(axes[0]) << "\nset yrange " << range(axes[1]) << "\n";
  if (metric == "abscissa")
    gp << "set palette defined (-1 'blue', 0 'white', 1 'red')\nset cbrange [-0.5:0.5]\n";
  gp << "plot 'points.dat' using 1:2:3 with image notitle, "
     << "'points_boundary.dat' using 1:2 with lines lw 2 lc rgb 'black' title 'abscissa = 0'\n";
  write_atomic(dir, "heatmap.gp", gp.str());
  return run_gnuplot(dir, "heatmap.gp");
}

// Counts of the statuses in points.csv, and the range of the closed-loop abscissa.
nlohmann::json tally(const std::filesystem::path& file, std::size_t status_column) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::map<std::string, long long> counts;
  double lo = INFINITY, hi = -INFINITY;
  long long unstable = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split_fields(line);
    if (f.size() <= status_column + 1) continue;
    ++counts[f[status_column]];
    if (f[status_column] != "success") continue;
    const double a = std::strtod(f[status_column + 1].c_str(), nullptr);
    lo = std::min(lo, a);
    hi = std::max(hi, a);
    if (a > 0) ++unstable;
  }
  nlohmann::json j = {{"statuses", counts}, {"unstable", unstable}};
  j["abscissa_range"] = std::isfinite(lo) ? nlohmann::json::array({lo, hi}) : nlohmann::json(nullptr);
  return j;
}

std::string sweep_text(const nlohmann::json& j, const SweepOptions& o, const CampaignOutcome& c,
                       std::size_t first, const std::string& note) {
  const std::size_t points = j["points"];
  std::ostringstream t;
  t << "hyperarm sweep: " << c.rows << " of " << points << " points (" << (c.rows - first)
    << " computed now) in " << fmt_g(c.wall_time_s, 3) << " s on " << j["threads"].get<int>()
    << " thread(s) x " << j["ranks"].get<int>() << " rank(s)\n";
  t << "  statuses " << j["statuses"].dump()
    << ", unstable (abscissa > 0): " << j["unstable"].get<long long>() << "\n";
  if (c.rows < points)
    t << "  interrupted: " << points - c.rows
      << " points left; continue with the same command and --resume\n";
  t << "  wrote " << o.out_dir << "/{points.csv,sweep.json,summary.json"
    << (j.contains("heat_map") && j["heat_map"].is_string() ? ",heatmap.png" : "") << "}\n";
  if (!note.empty()) t << "  " << note << "\n";
  return t.str();
}

}  // namespace

// The --over axes: each parsed, read by the sweep's metrics, and swept once.
std::vector<Axis> parse_axes(const SweepOptions& o) {
  std::vector<Axis> axes;
  for (const auto& spec : o.over) {
    axes.push_back(parse_axis(spec, o.samples > 0));
    if (const std::string why = unread_by_sweep(axes.back().key, o.radius); !why.empty())
      throw ConfigError("--over " + spec + ": " + axes.back().key + " is not read by the sweep's metrics (" + why +
                        "): every point would be the same");
    for (std::size_t k = 0; k + 1 < axes.size(); ++k)
      if (axes[k].key == axes.back().key)
        throw ConfigError("--over " + spec + ": " + axes[k].key + " is swept twice");
  }
  return axes;
}

CommandResult run_sweep(const Scenario& sc, const SweepOptions& o) {
  if (o.over.empty()) throw ConfigError("--over KEY=lo:hi:n is required (at least one)");
  if (o.samples < 0 || o.samples > kMaxPoints)
    throw ConfigError("--samples must be in [0, " + std::to_string(kMaxPoints) + "]");
  if (o.distribution != "uniform" && o.distribution != "normal")
    throw ConfigError("--distribution must be uniform or normal, got '" + o.distribution + "'");
  if (o.threads < 0) throw ConfigError("--threads must be >= 0 (0 = all cores)");
  const std::vector<Axis> axes = parse_axes(o);
  const auto points = make_points(axes, o);
  const std::vector<std::string> metrics = PointMetrics::names(o.radius);
  if (std::find(metrics.begin(), metrics.end(), o.metric) == metrics.end())
    throw ConfigError("--metric '" + o.metric + "' is not a metric of the sweep");
  {  // the whole campaign against the limits, each point's sizes at the top of every range
    std::vector<std::string> sets = o.sets;
    for (const Axis& a : axes) sets.push_back(a.key + "=" + fmt_exact(a.hi));
    Scenario top = sc;
    try {
      top = load_scenario(o.config_path, sets);
    } catch (const std::exception&) {  // the top corner is refused: each point says so in its row
    }
    const int threads = o.threads == 0 ? hardware_threads() : o.threads;
    check_campaign(top, "sweep", static_cast<double>(points.size()), sweep_point_estimate(top, o.radius),
                   threads * Cluster::size());
  }
  const std::string head = header(axes, o.radius);
  const std::size_t fields = 1 + axes.size() + 1 + metrics.size() + 1;
  const nlohmann::json man = manifest(sc, o, points.size());

  const std::filesystem::path dir = output_directory(o.out_dir);
  const std::size_t first =
      start_campaign(dir, {"sweep.json", man, "points.csv", head, fields, o.resume, {"summary.json"}});

  install_interrupt_handlers();
  const CampaignOutcome c =
      run_campaign(points.size(), first,
                   // copies: a pool abandoned after a signal may outlive this frame
                   [o, axes, points](std::size_t i) { return evaluate_point(o, axes, points[i], i); },
                   dir / "points.csv", {.threads = o.threads, .progress = o.progress});
  CommandResult r;
  r.exit_code = c.interrupted ? kExitInterrupted : kExitOk;
  if (Cluster::rank() != 0) return r;

  const bool complete = c.rows == points.size();
  nlohmann::json j = tally(dir / "points.csv", 1 + axes.size());
  j["status"] = complete ? "complete" : "interrupted";
  j["points"] = points.size();
  j["done"] = c.rows;
  j["resumed_from"] = first;
  j["keys"] = nlohmann::json::array();
  for (const Axis& a : axes) j["keys"].push_back(a.key);
  j["mode"] = o.samples > 0 ? "samples" : "grid";
  j["threads"] = o.threads == 0 ? hardware_threads() : o.threads;
  j["ranks"] = Cluster::size();
  j["wall_time_s"] = c.wall_time_s;
  j["points_per_s"] = c.wall_time_s > 0 ? (c.rows - first) / c.wall_time_s : 0.0;
  j["metrics"] = metrics;
  j["manifest"] = man;
  std::string note;
  if (complete && axes.size() == 2 && o.samples == 0 && axes[0].n > 1 && axes[1].n > 1) {
    try {
      note = heat_map(dir, axes, o.metric);
    } catch (const Interrupted& e) {  // the points are complete; the figure is not drawn
      note = e.what();
      r.exit_code = kExitInterrupted;
    }
    j["heat_map"] = note.empty() ? nlohmann::json("heatmap.png") : nlohmann::json(nullptr);
  }
  write_atomic(dir, "summary.json", summary_json_text(j));
  r.json = j;
  r.text = sweep_text(j, o, c, first, note);
  return r;
}

Command sweep_command() {
  struct Own {
    SweepOptions sweep;
    bool quiet = false;
  };
  auto own = std::make_shared<Own>();
  Command c;
  c.name = "sweep";
  c.help = "Metrics of the design over a grid or a sample of config keys (threads, MPI, resumable)";
  c.options = [own](CLI::App& app, CommonOptions&) {
    SweepOptions& o = own->sweep;
    app.add_option("--over", o.over, "KEY=lo:hi:n: sweep KEY on n points (repeatable: the grid's axes)")->required();
    app.add_option("--samples", o.samples, "Sample M points instead (each --over KEY=lo:hi)");
    app.add_option("--seed", o.seed, "Seed of the samples (default 1)");
    app.add_option("--distribution", o.distribution, "uniform in [lo, hi], or normal: mean (lo+hi)/2, std (hi-lo)/4");
    app.add_flag("--radius", o.radius, "Also the robust radius at every point (robustness.*)");
    app.add_option("--metric", o.metric, "Metric of the heat map (two keys on a grid; default abscissa)");
    app.add_option("--threads", o.threads, "Threads per rank (default 0: all cores)");
    app.add_flag("--resume", o.resume, "Continue the interrupted sweep in --out");
    app.add_flag("--quiet", own->quiet, "No progress on stderr");
    app.add_option("--out", o.out_dir, "Output directory (points.csv, sweep.json, summary.json)")->required();
  };
  c.run = [own](const Scenario& sc, const CommonOptions& common) {
    SweepOptions so = own->sweep;
    so.config_path = common.config_path;
    so.sets = common.sets;
    so.progress = !own->quiet;
    return run_sweep(sc, so);
  };
  c.over_ranks = true;  // its points' estimate is its own (check_campaign), made once the points are known
  return c;
}

}  // namespace hyperarm::cli
