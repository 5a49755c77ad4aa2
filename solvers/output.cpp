#include "json.hpp"
#include "output.hpp"

#include "cluster.hpp"

#include "hyperarm/version.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <string_view>
#include <chrono>
#include <cmath>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

namespace hyperarm::cli {

namespace {
// The temporary file being written, for the signal handler (fixed storage: async-signal-safe).
char g_temp_path[4096];
volatile std::sig_atomic_t g_writing = 0;
// While gnuplot draws, a signal only raises the flag: the drawing loop stops gnuplot, removes its
// private directory and throws Interrupted.
volatile std::sig_atomic_t g_drawing = 0, g_interrupted = 0;
// A campaign in progress: a signal only raises the flag (its rows so far stay, its summary says
// interrupted), as while drawing.
volatile std::sig_atomic_t g_deferred = 0;
// Work that did not stop in time was abandoned: the process ends by _Exit after its outputs.
std::atomic<bool> g_abandoned{false};
// The output directory's lock file this process holds (fixed storage, for the signal handler).
char g_lock_path[4096];
volatile std::sig_atomic_t g_locked = 0;

extern "C" void release_lock() {
  if (g_locked) ::unlink(g_lock_path);
  g_locked = 0;
}

extern "C" void remove_temp_and_exit(int) {
  if (g_drawing || g_deferred) {
    g_interrupted = 1;
    return;
  }
  if (g_writing) ::unlink(g_temp_path);
  release_lock();
  static const char msg[] = "hyperarm: interrupted (no partial file left)\n";
  [[maybe_unused]] const auto n = ::write(2, msg, sizeof msg - 1);
  ::_exit(130);
}

// Temporary files of writers that no longer run (killed between opening and renaming).
void remove_stale_temporaries(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    const auto at = f.rfind(".tmp.");
    if (f.empty() || f[0] != '.' || at == std::string::npos) continue;
    const long pid = std::strtol(f.c_str() + at + 5, nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) std::filesystem::remove_all(e.path(), ec);
  }
}
// Takes DIR/.hyperarm.lock for this process: created exclusively with the pid; a lock whose
// process is gone (a killed run) is taken over; one held by a live process is a refusal.
void lock_directory(const std::filesystem::path& dir, const std::string& option) {
  const std::string path = (dir / ".hyperarm.lock").string();
  if (g_locked && path == g_lock_path) return;  // this process holds it already
  if (path.size() >= sizeof g_lock_path) return;
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd >= 0) {
      const std::string pid = std::to_string(::getpid()) + "\n";
      [[maybe_unused]] const auto n = ::write(fd, pid.data(), pid.size());
      ::close(fd);
      release_lock();  // one output directory at a time
      std::memcpy(g_lock_path, path.c_str(), path.size() + 1);
      g_locked = 1;
      static const bool registered = std::atexit(release_lock) == 0;
      (void)registered;
      return;
    }
    std::ifstream in(path);
    long pid = 0;
    in >> pid;
    const bool alive = pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
    if (alive && pid != ::getpid())
      throw ConfigError(option + " " + dir.string() + " is in use by process " + std::to_string(pid) +
                        " (another hyperarm writing there); wait for it to end or choose another directory");
    std::error_code ec;
    std::filesystem::remove(path, ec);  // stale: its process is gone
  }
  throw ConfigError(option + " " + dir.string() + ": cannot take the lock " + path);
}
}  // namespace

void defer_interrupts() { g_deferred = 1; }
bool interrupt_requested() { return g_interrupted != 0; }
void abandon_work() { g_abandoned = true; }
bool work_abandoned() { return g_abandoned.load(); }
void release_output_lock() { release_lock(); }

void install_cleanup_handlers() {
  std::signal(SIGINT, remove_temp_and_exit);
  std::signal(SIGTERM, remove_temp_and_exit);
}

void write_atomic(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const auto final_path = dir / name;
  const auto tmp = dir / ("." + name + ".tmp." + std::to_string(::getpid()));
  const std::string t = tmp.string();
  if (t.size() < sizeof g_temp_path) {
    g_writing = 0;
    std::memcpy(g_temp_path, t.c_str(), t.size() + 1);
    g_writing = 1;
  }
  struct Done {
    ~Done() { g_writing = 0; }
  } done;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw ConfigError("cannot write '" + tmp.string() + "'");
    out << text;
    out.flush();
    if (!out) throw ConfigError("writing '" + tmp.string() + "' failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, final_path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw ConfigError("cannot rename '" + tmp.string() + "' to '" + final_path.string() +
                      "': " + ec.message());
  }
}

std::string summary_json_text(nlohmann::json j) {
  if (j.is_object()) j["version"] = hyperarm::version();
  return j.dump(2) + "\n";
}

void write_set(const std::filesystem::path& dir, const std::vector<std::pair<std::string, std::string>>& files,
               nlohmann::json manifest, const std::string& manifest_name) {
  std::error_code ec;
  std::vector<std::string> before;  // the previous set's files, by its manifest
  {
    std::ifstream in(dir / manifest_name);
    const nlohmann::json old = nlohmann::json::parse(in, nullptr, false);
    if (old.is_object() && old.contains("files") && old["files"].is_array())
      for (const auto& f : old["files"])
        if (f.is_string() && f.get<std::string>().find('/') == std::string::npos) before.push_back(f);
  }
  std::filesystem::remove(dir / manifest_name, ec);
  nlohmann::json names = nlohmann::json::array();
  for (const auto& [name, text] : files) {
    write_atomic(dir, name, text);
    names.push_back(name);
  }
  for (const std::string& f : before)  // a file of the previous set that this one does not have
    if (std::find(names.begin(), names.end(), f) == names.end() && f != manifest_name)
      std::filesystem::remove(dir / f, ec);
  manifest["files"] = names;
  write_atomic(dir, manifest_name, summary_json_text(std::move(manifest)));
}

std::filesystem::path output_directory(const std::string& dir, const std::string& option) {
  if (dir.empty()) throw ConfigError(option + " DIR is required");
  const std::filesystem::path p(dir);
  std::error_code ec;
  std::filesystem::create_directories(p, ec);
  if (ec || !std::filesystem::is_directory(p))
    throw ConfigError(option + ": cannot create directory '" + dir + "'");
  if (Cluster::rank() == 0) lock_directory(p, option);  // rank 0 writes; the other ranks do not lock
  remove_stale_temporaries(p);
  return p;
}

std::string fmt_g(double v, int prec) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

namespace {
// Whether `name` (a key, or "segment[i].key") is an integer key: its value is a JSON integer.
bool integer_key(const std::string& name) {
  const Key* key = find_key(name);
  if (!key && name.rfind("segment[", 0) == 0 && name.find("].") != std::string::npos)
    key = find_key(name.substr(name.find("].") + 2));
  return key && key->kind == Kind::integer;
}
}  // namespace

nlohmann::json tapered_json(const TaperedDesign& d, const Taper& taper) {
  nlohmann::json j = members_json(d.map, {"status", "alpha0", "alphaL", "degree", "roughness"});
  j["law"] = to_string(taper.law);
  if (taper.law == TaperLaw::table) {
    const Taper::Fit f = taper.table_fit();
    j["fit_degree"] = f.degree;
    j["fit_residual"] = f.residual;
  }
  j["travel_time"] = d.map.L;
  j["design_time_s"] = d.wall_time_s;
  return j;
}

nlohmann::json to_json(const std::map<std::string, ConfigValue>& resolved) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : resolved) {
    if (const double* d = std::get_if<double>(&v); d && integer_key(k) && std::abs(*d) < 9.0e15)
      j[k] = static_cast<long long>(*d);
    else if (std::holds_alternative<double>(v))
      j[k] = std::get<double>(v);
    else if (std::holds_alternative<std::string>(v))
      j[k] = std::get<std::string>(v);
    else
      j[k] = std::get<std::vector<double>>(v);
  }
  return j;
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> f(1);
  for (char c : line) {
    if (c == ',')
      f.emplace_back();
    else
      f.back() += c;
  }
  return f;
}

std::string fmt_exact(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void progress_bar(bool show, int done, int total, const std::string& what) {
  if (!show) return;
  static const bool tty = ::isatty(2);
  if (tty) {
    const int width = 30, fill = total ? width * std::clamp(done, 0, total) / total : width;
    std::fprintf(stderr, "\r  [%.*s%*s] %d/%d %-40s", fill, "==============================", width - fill,
                 "", done, total, what.c_str());
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
    return;
  }
  // A log, not a terminal: a line every 10 s or tenth of the work, and at the end.
  using Clock = std::chrono::steady_clock;
  static Clock::time_point last{};
  static int last_tenth = -1, last_done = -1;
  const auto now = Clock::now();
  const int tenth = total > 0 ? 10 * std::clamp(done, 0, total) / total : 10;
  if (done < last_done) last_tenth = -1;  // a new sequence
  last_done = done;
  if (done != total && tenth == last_tenth && now - last < std::chrono::seconds(10)) return;
  last = now;
  last_tenth = tenth;
  std::fprintf(stderr, "  %d/%d %s\n", done, total, what.c_str());
  std::fflush(stderr);
}

// ---- stability maps (robustness.hpp), for `robustness` and the report of `run`

std::string map_csv(const StabilityMap& m) {
  std::ostringstream os;
  os << to_string(m.x) << "_scale," << to_string(m.y) << "_scale,abscissa\n";
  for (std::size_t i = 0; i < m.x_scales.size(); ++i)
    for (std::size_t j = 0; j < m.y_scales.size(); ++j)
      os << fmt_g(m.x_scales[i], 10) << ',' << fmt_g(m.y_scales[j], 10) << ','
         << fmt_g(m.abscissa[i * m.y_scales.size() + j], 10) << "\n";
  return os.str();
}

// The same grid for gnuplot: whitespace-separated, one block per x value (pm3d and contours).
std::string map_dat(const StabilityMap& m) {
  std::ostringstream os;
  for (std::size_t i = 0; i < m.x_scales.size(); ++i) {
    for (std::size_t j = 0; j < m.y_scales.size(); ++j)
      os << fmt_g(m.x_scales[i], 10) << ' ' << fmt_g(m.y_scales[j], 10) << ' '
         << fmt_g(m.abscissa[i * m.y_scales.size() + j], 10) << "\n";
    os << "\n";
  }
  return os.str();
}

bool gnuplot_available() {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string d = dirs.substr(start, end - start);
    const std::string candidate = (d.empty() ? std::string(".") : d) + "/gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

std::vector<std::string> gnuplot_outputs(const std::string& text) {
  std::vector<std::string> out;
  const std::string marker = "set output '";
  for (std::size_t at = text.find(marker); at != std::string::npos; at = text.find(marker, at + 1)) {
    const std::size_t start = at + marker.size(), end = text.find('\'', start);
    if (end == std::string::npos) break;
    const std::string name = text.substr(start, end - start);
    if (name.empty() || name.find('/') != std::string::npos) continue;  // only files of DIR itself
    const std::string_view rest = std::string_view(text).substr(end);
    if (rest.starts_with("'.'.fmt") || rest.starts_with("'.fmt")) {
      const std::string base = name.back() == '.' ? name.substr(0, name.size() - 1) : name;
      out.push_back(base + ".png");
      out.push_back(base + ".svg");
    } else {
      out.push_back(name);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string run_gnuplot(const std::filesystem::path& dir, const std::string& script) {
  namespace fs = std::filesystem;
  {
    std::ifstream in(dir / script);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::error_code gone;
    for (const std::string& f : gnuplot_outputs(text)) fs::remove(dir / f, gone);
  }
  if (!gnuplot_available())
    return "gnuplot was not found: no figures were drawn (install it: scripts/install-deps.sh); the data "
           "files and " +
           script + " are complete.";
  // gnuplot draws in a private directory beside the data (hard links of the data and scripts);
  // the figures reach their final names only when gnuplot succeeded, so that an interrupted or
  // failed run never leaves a truncated figure under its final name.
  const fs::path work = dir / (".gnuplot.tmp." + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(work, ec);
  fs::create_directories(work, ec);
  if (ec) throw ConfigError("cannot create '" + work.string() + "': " + ec.message());
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".dat" || ext == ".csv" || ext == ".gp" || ext == ".json"))
      fs::create_hard_link(e.path(), work / e.path().filename(), ec);
  }
  // gnuplot as a child of ours (not through std::system, which ignores SIGINT in the caller), so
  // that SIGINT or SIGTERM to this process alone stops the drawing too.
  if (g_interrupted) throw Interrupted("interrupted before drawing the figures; no figure was kept");
  g_drawing = 1;
  struct Drawing {
    ~Drawing() { g_drawing = 0; }
  } drawing;
  const std::string log = (work / "gnuplot.log").string(), wd = work.string();
  const pid_t child = ::fork();
  if (child < 0) throw ConfigError("cannot start gnuplot: " + std::string(std::strerror(errno)));
  if (child == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0 || ::chdir(wd.c_str()) != 0) ::_exit(127);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execlp("gnuplot", "gnuplot", script.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  for (;;) {
    const pid_t w = ::waitpid(child, &status, WNOHANG);
    if (w == child) break;
    if (w < 0 && errno != EINTR) throw ConfigError("waiting for gnuplot: " + std::string(std::strerror(errno)));
    if (g_interrupted) {
      ::kill(child, SIGTERM);
      ::waitpid(child, &status, 0);
      break;
    }
    ::usleep(2000);
  }
  g_drawing = 0;  // from here a signal exits at once: each figure is renamed whole or not at all
  if (g_interrupted || WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) > 128)) {
    fs::remove_all(work, ec);
    throw Interrupted("interrupted while drawing the figures; no figure was kept");
  }
  if (status != 0) {
    fs::rename(work / "gnuplot.log", dir / "gnuplot.log", ec);
    fs::remove_all(work, ec);
    return "gnuplot failed; see gnuplot.log (no figure was kept). The data files are complete.";
  }
  for (const auto& e : fs::directory_iterator(work)) {
    const fs::path target = dir / e.path().filename();
    if (fs::exists(target) && fs::equivalent(target, e.path())) continue;  // an input
    fs::rename(e.path(), target, ec);
  }
  fs::remove_all(work, ec);
  return "";
}

}  // namespace hyperarm::cli
