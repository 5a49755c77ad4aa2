#include "hyperarm/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <mutex>
#include <sched.h>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace hyperarm {

int hardware_threads() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

std::size_t parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& task,
                         const std::function<bool()>& stop) {
  if (threads < 0)
    throw std::invalid_argument("threads must be >= 0 (0 = all cores), got " + std::to_string(threads));
  if (!task) throw std::invalid_argument("parallel_for: the task must not be empty");
  const std::size_t T =
      std::min<std::size_t>(threads == 0 ? hardware_threads() : threads, std::max<std::size_t>(n, 1));
  std::atomic<std::size_t> next{0}, ran{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    for (;;) {
      if (failed.load() || (stop && stop())) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        task(i);
        ran.fetch_add(1);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
        return;
      }
    }
  };
  if (T <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(T - 1);
    for (std::size_t t = 1; t < T; ++t) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
  }
  if (error) std::rethrow_exception(error);
  return ran.load();
}

// The team's shared state: a region is published by raising `generation`; each worker runs its
// task and counts itself done in `pending`.
struct ThreadTeam::State {
  std::mutex mutex;
  std::condition_variable wake;
  std::atomic<unsigned long> generation{0};
  std::atomic<int> pending{0};
  std::atomic<bool> quit{false};
  const std::function<void(int)>* task = nullptr;
  std::exception_ptr error;
  std::vector<std::thread> threads;

  void fail() {
    std::lock_guard<std::mutex> lock(mutex);
    if (!error) error = std::current_exception();
  }
  void work(int index) {
    unsigned long seen = 0;
    for (;;) {
      // Spin for a while (the next region usually follows within microseconds), then sleep.
      for (int spin = 0; spin < 2000 && generation.load(std::memory_order_acquire) == seen && !quit; ++spin)
        std::this_thread::yield();
      if (generation.load(std::memory_order_acquire) == seen && !quit) {
        std::unique_lock<std::mutex> lock(mutex);
        wake.wait(lock, [&] { return generation.load() != seen || quit.load(); });
      }
      if (quit) return;
      seen = generation.load(std::memory_order_acquire);
      try {
        (*task)(index);
      } catch (...) {
        fail();
      }
      pending.fetch_sub(1, std::memory_order_acq_rel);
    }
  }
};

ThreadTeam::ThreadTeam(int size) : size_(size), state_(std::make_unique<State>()) {
  if (size < 1) throw std::invalid_argument("ThreadTeam: size must be >= 1, got " + std::to_string(size));
  for (int i = 1; i < size; ++i) state_->threads.emplace_back([this, i] { state_->work(i); });
}

ThreadTeam::~ThreadTeam() {
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->quit = true;
  }
  state_->wake.notify_all();
  for (auto& t : state_->threads) t.join();
}

void ThreadTeam::run(const std::function<void(int)>& task) {
  State& s = *state_;
  s.error = nullptr;
  if (size_ > 1) {
    s.task = &task;
    s.pending.store(size_ - 1, std::memory_order_release);
    {
      std::lock_guard<std::mutex> lock(s.mutex);
      s.generation.fetch_add(1, std::memory_order_acq_rel);
    }
    s.wake.notify_all();
  }
  try {
    task(0);
  } catch (...) {
    s.fail();
  }
  while (s.pending.load(std::memory_order_acquire) > 0) std::this_thread::yield();
  if (s.error) std::rethrow_exception(s.error);
}

std::vector<std::string> distributed_map(std::size_t n, int threads, const ProcessGroup& group,
                                         const std::function<std::string(std::size_t)>& task) {
  if (group.size < 1 || group.rank < 0 || group.rank >= group.size)
    throw std::invalid_argument("distributed_map: rank " + std::to_string(group.rank) + " of " +
                                std::to_string(group.size) + " processes");
  const bool shared = group.distributed();
  const std::size_t step = shared ? static_cast<std::size_t>(group.size) : 1;
  const std::size_t first = shared ? static_cast<std::size_t>(group.rank) : 0;
  std::vector<std::size_t> mine;
  for (std::size_t i = first; i < n; i += step) mine.push_back(i);
  // Each entry: 'v' + the result, or 'e' + the message of what the task threw.
  std::vector<std::string> out(n);
  parallel_for(mine.size(), threads, [&](std::size_t k) {
    try {
      std::string r = task(mine[k]);
      r.insert(r.begin(), 'v');
      out[mine[k]] = std::move(r);
    } catch (const std::exception& e) {
      out[mine[k]] = 'e' + std::string(e.what());
    } catch (...) {
      out[mine[k]] = "eunknown exception";
    }
  });
  if (shared) group.share(out);
  for (std::string& s : out) {
    if (s.empty()) throw std::runtime_error("distributed_map: a process returned no result");
    if (s[0] == 'e') throw std::runtime_error(s.substr(1));
    s.erase(0, 1);
  }
  return out;
}

std::string pack_double(double v) {
  std::string s(sizeof v, '\0');
  std::memcpy(s.data(), &v, sizeof v);
  return s;
}

double unpack_double(const std::string& bytes, std::size_t offset) {
  double v = 0;
  if (bytes.size() < offset + sizeof v) throw std::runtime_error("unpack_double: too few bytes");
  std::memcpy(&v, bytes.data() + offset, sizeof v);
  return v;
}

bool agree_on_first(const ProcessGroup& group, bool flag) {
  if (!group.distributed()) return flag;
  std::vector<std::string> v(static_cast<std::size_t>(group.size));
  if (group.rank == 0) v[0].assign(1, flag ? '1' : '0');
  group.share(v);
  return v[0].size() == 1 && v[0][0] == '1';
}

}  // namespace hyperarm
