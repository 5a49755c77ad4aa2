#include "campaign.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <unistd.h>
#include <utility>
#include <vector>

#include "cluster.hpp"
#include "hyperarm/parallel.hpp"
#include "config.hpp"
#include "output.hpp"

namespace hyperarm::cli {
namespace {

// Rank 0's file: rows appended in index order as they become contiguous.
class OrderedWriter {
 public:
  OrderedWriter(const std::filesystem::path& file, std::size_t first) : next_(first) {
    fd_ = ::open(file.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error("cannot open " + file.string() + ": " + std::strerror(errno));
  }
  ~OrderedWriter() { ::close(fd_); }
  OrderedWriter(const OrderedWriter&) = delete;
  OrderedWriter& operator=(const OrderedWriter&) = delete;
  void add(std::size_t i, std::string row) {
    pending_.emplace(i, std::move(row));
    for (auto it = pending_.find(next_); it != pending_.end(); it = pending_.find(next_)) {
      write_all(it->second);
      pending_.erase(it);
      ++next_;
    }
  }
  [[nodiscard]] std::size_t next() const { return next_; }

 private:
  void write_all(const std::string& s) const {  // one row, whole: the file never ends inside a row
    std::size_t off = 0;
    while (off < s.size()) {
      const ssize_t w = ::write(fd_, s.data() + off, s.size() - off);
      if (w < 0 && errno == EINTR) continue;
      if (w < 0) throw std::runtime_error(std::string("writing a row: ") + std::strerror(errno));
      off += static_cast<std::size_t>(w);
    }
  }
  int fd_ = -1;
  std::size_t next_;
  std::map<std::size_t, std::string> pending_;
};

// The first setting in which two manifests differ, as "name: A there, B here".
std::string difference(const nlohmann::json& there, const nlohmann::json& here) {
  for (const auto& [k, v] : here.items()) {
    if (k == "config") continue;
    if (!there.contains(k) || there[k] != v)
      return k + " is " + (there.contains(k) ? there[k].dump() : "absent") + " there, " + v.dump() + " here";
  }
  // Settings that do not change results (thread counts) may differ.
  auto results_only = [](nlohmann::json c) {
    for (const char* k : {"tuning.threads", "robustness.threads"}) c.erase(k);
    return c;
  };
  const nlohmann::json a =
      results_only(there.contains("config") ? there["config"] : nlohmann::json::object());
  const nlohmann::json b = results_only(here["config"]);
  for (const auto& [k, v] : b.items())
    if (!a.contains(k) || a[k] != v)
      return k + " is " + (a.contains(k) ? a[k].dump() : "absent") + " there, " + v.dump() + " here";
  for (const auto& [k, v] : a.items())
    if (!b.contains(k)) return k + " is " + v.dump() + " there, absent here";
  return {};
}

// Rank 0: prepares DIR (fresh, or checked and trimmed to its whole rows for --resume); returns the
// number of rows already done.
std::size_t prepare(const std::filesystem::path& dir, const CampaignFiles& f) {
  const auto csv = dir / f.rows;
  const auto manifest_path = dir / f.manifest_name;
  if (!f.resume) {
    std::error_code ec;
    for (const auto& name : f.stale) std::filesystem::remove(dir / name, ec);
    write_atomic(dir, f.manifest_name, f.manifest.dump(2) + "\n");
    write_atomic(dir, f.rows, f.header);
    return 0;
  }
  std::ifstream mf(manifest_path);
  if (!mf) throw ConfigError("--resume: " + manifest_path.string() + " not found (nothing to resume)");
  nlohmann::json there;
  try {
    there = nlohmann::json::parse(mf);
  } catch (const std::exception&) {
    throw ConfigError("--resume: " + manifest_path.string() + " is not a manifest of hyperarm");
  }
  const std::string diff = difference(there, f.manifest);
  if (!diff.empty()) throw ConfigError("--resume: " + dir.string() + " holds a different run: " + diff);
  std::ifstream in(csv, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.rfind(f.header, 0) != 0)
    throw ConfigError("--resume: " + csv.string() + " does not start with the header");
  std::size_t pos = f.header.size(), rows = 0;
  for (;;) {  // whole rows with the right number of fields and the right index
    const auto nl = text.find('\n', pos);
    if (nl == std::string::npos) break;
    const std::string line = text.substr(pos, nl - pos);
    if (static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1 != f.fields ||
        line.rfind(std::to_string(rows) + ",", 0) != 0)
      break;
    pos = nl + 1;
    ++rows;
  }
  std::filesystem::resize_file(csv, pos);  // drop a torn last row
  return rows;
}

// The progress line of rank 0: `done` of `total` rows, the rate and the time left.
void show_progress(const std::string& what, std::size_t done, std::size_t total, double elapsed) {
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  progress_bar(true, static_cast<int>(done), static_cast<int>(total),
               what + ", " + fmt_g(rate, 3) + "/s, " +
                   (rate > 0 ? fmt_g((total - done) / rate, 3) + " s left" : std::string("...")));
}

}  // namespace

void install_interrupt_handlers() { defer_interrupts(); }

bool interrupted() { return interrupt_requested(); }

namespace {
// What the pool touches lives on the heap, owned with it: a pool abandoned after a signal (its
// points did not finish within the grace period) may outlive run_campaign.
struct PoolState {
  std::mutex mu;
  std::vector<std::pair<std::size_t, std::string>> ready;
  std::atomic<bool> finished{false};
  std::exception_ptr error;
  std::vector<std::size_t> mine;
  std::function<std::string(std::size_t)> row;
  int threads = 0;
};
struct Pool {
  std::shared_ptr<PoolState> state;
  std::thread thread;
};

// The rows `mine` computed on `threads` threads, each pushed to state->ready as it finishes.
Pool start_pool(std::vector<std::size_t> mine, const std::function<std::string(std::size_t)>& row,
                int threads) {
  auto shared = std::make_shared<PoolState>();
  shared->mine = std::move(mine);
  shared->row = row;
  shared->threads = threads;
  std::thread pool([shared] {
    try {
      parallel_for(
          shared->mine.size(), shared->threads,
          [&shared](std::size_t k) {
            std::string r = shared->row(shared->mine[k]);
            std::lock_guard<std::mutex> lock(shared->mu);
            shared->ready.emplace_back(shared->mine[k], std::move(r));
          },
          [] { return interrupted(); });
    } catch (...) {
      shared->error = std::current_exception();
    }
    shared->finished = true;
  });
  return {shared, std::move(pool)};
}

// After a signal the points being computed get this long to finish; then they are abandoned (the
// process ends once the outputs are written, main.cpp) and computed again on --resume.
bool past_grace(std::optional<std::chrono::steady_clock::time_point>& signalled) {
  constexpr double kGraceSeconds = 0.5;
  const auto now = std::chrono::steady_clock::now();
  if (!signalled) signalled = now;
  return std::chrono::duration<double>(now - *signalled).count() > kGraceSeconds;
}

// Joins the pool, or leaves it running when it was abandoned (main ends the process); rethrows
// the first exception a row threw.
void finish_pool(Pool& pool, bool abandoned) {
  if (abandoned) {
    pool.thread.detach();
    abandon_work();
  } else {
    pool.thread.join();
  }
  if (pool.state->error) std::rethrow_exception(pool.state->error);
}

}  // namespace

CampaignOutcome run_campaign(std::size_t n, std::size_t first,
                             const std::function<std::string(std::size_t)>& row,
                             const std::filesystem::path& file, const CampaignOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const int rank = Cluster::rank(), size = Cluster::size();
  std::vector<std::size_t> mine;
  for (std::size_t i = first; i < n; ++i)
    if (static_cast<int>((i - first) % size) == rank) mine.push_back(i);

  // The pool computes; this thread alone writes (rank 0) or sends (the others), and talks MPI.
  Pool pool = start_pool(std::move(mine), row, o.threads);
  std::mutex& mu = pool.state->mu;
  auto& ready = pool.state->ready;
  std::atomic<bool>& finished = pool.state->finished;
  std::optional<std::chrono::steady_clock::time_point> signalled;
  bool abandoned = false;
  std::unique_ptr<OrderedWriter> writer;
  if (rank == 0) writer = std::make_unique<OrderedWriter>(file, first);
  int ranks_done = 1;  // this one, counted when its pool has finished and its rows are out
  bool mine_done = false;
  std::size_t shown = 0;
  for (;;) {
    std::vector<std::pair<std::size_t, std::string>> batch;
    const bool pool_done = finished.load();
    {
      std::lock_guard<std::mutex> lock(mu);
      batch.swap(ready);
    }
    for (auto& [i, r] : batch) {
      if (rank == 0)
        writer->add(i, std::move(r));
      else
        Cluster::send_row(static_cast<long long>(i), r);
    }
    if (pool_done && !mine_done) {
      mine_done = true;
      if (rank != 0) Cluster::send_row(-1, "");
    }
    if (rank != 0) {
      if (mine_done) break;
    } else {
      long long idx = 0;
      std::string text;
      while (Cluster::poll_row(idx, text)) {
        if (idx < 0)
          ++ranks_done;
        else
          writer->add(static_cast<std::size_t>(idx), std::move(text));
      }
      if (o.progress && writer->next() != shown) {
        shown = writer->next();
        show_progress(o.what, shown - first, n - first,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      if (mine_done && ranks_done == size) break;
    }
    if (interrupted() && !finished.load() && past_grace(signalled)) {
      abandoned = true;
      break;
    }
    if (batch.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (abandoned) {
    std::lock_guard<std::mutex> lock(mu);  // the rows that finished in the meantime
    if (rank == 0)
      for (auto& [i, r] : ready) writer->add(i, std::move(r));
    ready.clear();
  }
  finish_pool(pool, abandoned);
  CampaignOutcome out;
  out.rows = rank == 0 ? writer->next() : n;
  out.interrupted = interrupted() && out.rows < n;
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::size_t start_campaign(const std::filesystem::path& dir, const CampaignFiles& files) {
  std::string start;
  if (Cluster::rank() == 0) {
    try {
      start = std::to_string(prepare(dir, files));
    } catch (const ConfigError& e) {
      start = std::string("!") + e.what();
    }
  }
  Cluster::broadcast(start);
  if (start.rfind('!', 0) == 0) throw ConfigError(start.substr(1));
  return std::stoull(start);
}

}  // namespace hyperarm::cli
