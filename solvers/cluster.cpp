#include "cluster.hpp"

#include <algorithm>
#include <cstdlib>
#include <vector>

#ifdef HYPERARM_WITH_MPI
#include <mpi.h>
#endif

namespace hyperarm::cli {
namespace {
int g_rank = 0, g_size = 1;
bool g_mpi = false;
constexpr int kRowTag = 17;

// The launchers' environment: Open MPI, PMIx, Slurm's and MPICH's process managers.
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}
}  // namespace

void Cluster::init(int& argc, char**& argv) {
#ifdef HYPERARM_WITH_MPI
  if (!launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  g_mpi = true;
#else
  (void)argc;
  (void)argv;
#endif
}

void Cluster::finalize() {
#ifdef HYPERARM_WITH_MPI
  if (g_mpi) MPI_Finalize();
  g_mpi = false;
#endif
}

int Cluster::rank() { return g_rank; }
int Cluster::size() { return g_size; }

void Cluster::send_row(long long index, const std::string& text) {
#ifdef HYPERARM_WITH_MPI
  if (!g_mpi) return;
  std::vector<char> buf(sizeof index + text.size());
  std::copy_n(reinterpret_cast<const char*>(&index), sizeof index, buf.data());
  std::copy(text.begin(), text.end(), buf.begin() + sizeof index);
  MPI_Send(buf.data(), static_cast<int>(buf.size()), MPI_CHAR, 0, kRowTag, MPI_COMM_WORLD);
#else
  (void)index;
  (void)text;
#endif
}

bool Cluster::poll_row(long long& index, std::string& text) {
#ifdef HYPERARM_WITH_MPI
  if (!g_mpi) return false;
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(MPI_ANY_SOURCE, kRowTag, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return false;
  int count = 0;
  MPI_Get_count(&st, MPI_CHAR, &count);
  std::vector<char> buf(static_cast<std::size_t>(count));
  MPI_Recv(buf.data(), count, MPI_CHAR, st.MPI_SOURCE, kRowTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  std::copy_n(buf.data(), sizeof index, reinterpret_cast<char*>(&index));
  text.assign(buf.begin() + sizeof index, buf.end());
  return true;
#else
  (void)index;
  (void)text;
  return false;
#endif
}

void Cluster::broadcast(std::string& text) {
#ifdef HYPERARM_WITH_MPI
  if (!g_mpi) return;
  long long n = static_cast<long long>(text.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  text.resize(static_cast<std::size_t>(n));
  MPI_Bcast(text.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
#else
  (void)text;
#endif
}

ProcessGroup Cluster::group() {
  ProcessGroup g{.rank = g_rank, .size = g_size, .share = {}};
#ifdef HYPERARM_WITH_MPI
  if (!g_mpi || g_size < 2) return g;
  g.share = [](std::vector<std::string>& entries) {
    const std::size_t n = entries.size(), P = static_cast<std::size_t>(g_size);
    // Every rank's entries (i % P == rank), their lengths first and then their bytes.
    std::vector<long long> my_lengths;
    std::string my_bytes;
    for (std::size_t i = static_cast<std::size_t>(g_rank); i < n; i += P) {
      my_lengths.push_back(static_cast<long long>(entries[i].size()));
      my_bytes += entries[i];
    }
    std::vector<int> count(P), offset(P);
    for (std::size_t r = 0; r < P; ++r) {
      count[r] = static_cast<int>(r < n ? (n - r + P - 1) / P : 0);
      offset[r] = r == 0 ? 0 : offset[r - 1] + count[r - 1];
    }
    std::vector<long long> lengths(n);
    MPI_Allgatherv(my_lengths.data(), count[g_rank], MPI_LONG_LONG, lengths.data(), count.data(),
                   offset.data(), MPI_LONG_LONG, MPI_COMM_WORLD);
    std::vector<int> bytes(P, 0), byte_offset(P, 0);
    for (std::size_t r = 0, k = 0; r < P; ++r)
      for (int c = 0; c < count[r]; ++c) bytes[r] += static_cast<int>(lengths[k++]);
    for (std::size_t r = 1; r < P; ++r) byte_offset[r] = byte_offset[r - 1] + bytes[r - 1];
    std::string all(static_cast<std::size_t>(byte_offset[P - 1] + bytes[P - 1]), '\0');
    MPI_Allgatherv(my_bytes.data(), bytes[g_rank], MPI_CHAR, all.data(), bytes.data(), byte_offset.data(),
                   MPI_CHAR, MPI_COMM_WORLD);
    // Rank r's k-th entry is index r + k P; its bytes are the k-th piece of rank r's block.
    for (std::size_t r = 0, k = 0; r < P; ++r) {
      std::size_t at = static_cast<std::size_t>(byte_offset[r]);
      for (int c = 0; c < count[r]; ++c, ++k) {
        const std::size_t len = static_cast<std::size_t>(lengths[k]);
        entries[r + static_cast<std::size_t>(c) * P] = all.substr(at, len);
        at += len;
      }
    }
  };
#endif
  return g;
}

}  // namespace hyperarm::cli
