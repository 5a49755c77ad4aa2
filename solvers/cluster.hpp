// The MPI world of the command line: every rank runs the same command on the same configuration;
// campaigns (campaign.hpp) share their points out over the ranks and rank 0 writes the outputs.
// Without MPI (not built, or not launched by an MPI launcher) there is one rank and nothing here
// talks to anyone.
#pragma once

#include <string>

#include "hyperarm/parallel.hpp"

namespace hyperarm::cli {

class Cluster {
 public:
  // Initialises MPI when the process was started by an MPI launcher (mpirun, srun, ...) and MPI
  // was built in; otherwise one rank. Call once, first thing in main.
  static void init(int& argc, char**& argv);
  static void finalize();
  [[nodiscard]] static int rank();
  [[nodiscard]] static int size();

  // A row of a campaign from this rank to rank 0 (index < 0: this rank has finished).
  static void send_row(long long index, const std::string& text);
  // Rank 0: a row from another rank if one is waiting (non-blocking).
  static bool poll_row(long long& index, std::string& text);
  // Rank 0's text on every rank.
  static void broadcast(std::string& text);
  // The ranks as a process group for the library's collective work (robustness corners and map,
  // a robust cost's plants); one process when MPI is not running.
  [[nodiscard]] static ProcessGroup group();
};

}  // namespace hyperarm::cli
