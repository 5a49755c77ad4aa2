/// @file
/// hyperarm/parallel.hpp — the thread pool of campaigns (sweeps, sampled plants, multistarts).
///
/// Each index is one independent task; results are stored by index, so any number of threads gives
/// the same results bit for bit (every solver in hyperarm is deterministic and single-threaded).
///
/// Example (examples/headers/parallel.cpp, compiled and run by the tests):
/// @code
///   std::vector<double> out(1000);
///   hyperarm::parallel_for(out.size(), 0, [&](std::size_t i) { out[i] = std::sqrt(double(i)); });
///   // out[i] == sqrt(i) for every i, whatever the number of threads (0 = all cores).
/// @endcode
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace hyperarm {

/// The number of cores this process may use (at least 1).
int hardware_threads();

/// Calls task(i) for every i in [0, n), on `threads` threads (0 = hardware_threads(); never more
/// than n). Indices are handed out in increasing order. When `stop` is given and returns true, no
/// further index is started (those started finish). The first exception a task throws stops the
/// others from starting and is rethrown here after every thread has joined. Returns the number of
/// tasks that ran.
std::size_t parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& task,
                         const std::function<bool()>& stop = {});

/// Threads kept for repeated short parallel regions (a VectorArmEnv's steps, microseconds each):
/// run(task) calls task(0), ..., task(size() - 1) at once, task(0) on the calling thread and the
/// others on the team's threads, which wait between regions (spinning briefly, then asleep) instead
/// of being started and joined each time. The first exception a task throws is rethrown by run()
/// once every task has returned. One run() at a time; the team is not copyable.
class ThreadTeam {
 public:
  explicit ThreadTeam(int size);  ///< size >= 1 threads in all (the caller's and size - 1 more)
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;
  [[nodiscard]] int size() const { return size_; }  ///< the tasks of a region
  void run(const std::function<void(int)>& task);   ///< task(i) for every i < size(), in parallel

 private:
  struct State;
  int size_;
  std::unique_ptr<State> state_;
};

/// A group of cooperating processes (the ranks of an MPI job, set up by the command line: the
/// library never calls MPI). Process `rank` owns the indices i with i % size == rank.
struct ProcessGroup {
  int rank = 0;  ///< this process, in [0, size)
  int size = 1;  ///< the number of processes
  /// Called by every process at the same point with vectors of the same length: on entry the
  /// entries this process owns hold its results (the others are empty); on return every entry
  /// holds its owner's. Called from the thread that called the library.
  std::function<void(std::vector<std::string>&)> share;
  /// More than one process and a `share` to combine their results.
  [[nodiscard]] bool distributed() const { return size > 1 && static_cast<bool>(share); }
};

/// results[i] = task(i) for every i in [0, n), computed once in the whole group (each process its
/// own indices, on `threads` threads) and returned on every process. A task that throws on any
/// process makes every process throw std::runtime_error with the first such message (in index
/// order), so that all of them leave the collective call together.
std::vector<std::string> distributed_map(std::size_t n, int threads, const ProcessGroup& group,
                                         const std::function<std::string(std::size_t)>& task);

///@{
/// A double as its 8 bytes and back (distributed_map's results are bytes; bit for bit).
std::string pack_double(double v);
double unpack_double(const std::string& bytes, std::size_t offset = 0);
///@}

/// Every process's copy of process 0's flag (for decisions that must be the same everywhere,
/// such as a time limit measured on process 0's clock).
bool agree_on_first(const ProcessGroup& group, bool flag);

}  // namespace hyperarm
