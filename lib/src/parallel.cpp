#include "hyperarm/parallel.hpp"

#include <algorithm>
#include <atomic>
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

}  // namespace hyperarm
