// The engine of campaigns (sweeps): rows computed on a thread pool on every MPI rank, written by
// rank 0 to one file in index order, one write(2) per complete row, so that an interrupted
// campaign leaves a file of whole rows that `--resume` continues from.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace hyperarm::cli {

// SIGINT and SIGTERM set a flag that campaigns read (no new row is started once it is set).
void install_interrupt_handlers();
[[nodiscard]] bool interrupted();

struct CampaignOptions {
  int threads = 0;        // per rank; 0 = all cores
  bool progress = false;  // a progress bar on stderr (rank 0)
  std::string what = "points";
};

struct CampaignOutcome {
  std::size_t rows = 0;      // whole rows in the file (those before `first` included)
  bool interrupted = false;  // stopped by SIGINT/SIGTERM before every row was written
  double wall_time_s = 0.0;
};

// Computes row(i) for i in [first, n), rank r taking the indices with (i - first) % size == r,
// and appends them to `file` (rank 0 only; it exists, holding rows [0, first)) in increasing i.
// row must be safe to call from several threads and end in '\n'.
CampaignOutcome run_campaign(std::size_t n, std::size_t first,
                             const std::function<std::string(std::size_t)>& row,
                             const std::filesystem::path& file, const CampaignOptions& options);

// The files of a campaign in its directory: the manifest (what the run is; --resume must match
// it), the rows with their header and number of fields, and the files a fresh run removes.
struct CampaignFiles {
  std::string manifest_name;
  nlohmann::json manifest;
  std::string rows, header;
  std::size_t fields = 0;
  bool resume = false;
  std::vector<std::string> stale;
};

// Rank 0 prepares DIR: a fresh run writes the manifest and the header; --resume checks the manifest
// (a ConfigError names the first setting that differs) and keeps the whole rows, dropping a torn
// last one. Every rank returns the number of rows already done (or throws the same ConfigError).
std::size_t start_campaign(const std::filesystem::path& dir, const CampaignFiles& files);

}  // namespace hyperarm::cli
