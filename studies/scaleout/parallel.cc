#include "studies/scaleout/parallel.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "plant/input_error.h"
#include "studies/scaleout/checkpoint.h"
#include "studies/simulation/interrupt.h"

#ifdef UVMS_WITH_MPI
// The C API only: Open MPI's deprecated C++ bindings would need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace uvms::parallel {
namespace {

int g_rank = 0;
int g_ranks = 1;

#ifdef UVMS_WITH_MPI
bool LaunchedByMpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr ||
         std::getenv("PMI_RANK") != nullptr;
}
#endif

}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
#ifdef UVMS_WITH_MPI
  if (LaunchedByMpirun()) {
    MPI_Init(argc, argv);
    initialized_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
#else
  (void)argc;
  (void)argv;
#endif
  g_rank = rank_;
  g_ranks = size_;
}

MpiSession::~MpiSession() {
#ifdef UVMS_WITH_MPI
  if (initialized_) MPI_Finalize();
#endif
}

void Barrier() {
#ifdef UVMS_WITH_MPI
  if (g_ranks > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

void AbortAllRanks(int exit_code, const std::string& reason) {
  // One write: mpirun forwards each write of a rank as it comes, and its own MPI_Abort notice
  // landed between the pieces of a line written with several (cli.resume.mpi_failed_item).
  const std::string line = std::string("uvmsbench: ") + (exit_code == 1 ? "error: " : "") +
                           "rank " + std::to_string(g_rank) + ": " + reason + "\n";
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fflush(stderr);
#ifdef UVMS_WITH_MPI
  if (g_ranks > 1) MPI_Abort(MPI_COMM_WORLD, exit_code);
#endif
  std::_Exit(exit_code);
}

int Rank() { return g_rank; }
int Ranks() { return g_ranks; }

int DefaultThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

namespace {

// Runs work(mine[k]) for every k on `threads` threads, except the items `checkpoint` already
// holds; the first exception stops the others and is rethrown, and a stop request ends the call
// with Interrupted. progress(done * ranks, n) on rank 0 estimates the global count.
std::vector<std::string> RunLocally(const std::vector<std::int64_t>& mine, std::int64_t n,
                                    int threads,
                                    const std::function<std::string(std::int64_t)>& work,
                                    const std::function<void(std::int64_t, std::int64_t)>& progress,
                                    Checkpoint* checkpoint, std::int64_t map) {
  const int rank = Rank(), ranks = Ranks();
  std::vector<std::string> local(mine.size());
  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const std::string* recorded = checkpoint ? checkpoint->Find(map, mine[k]) : nullptr;
    if (recorded != nullptr) {
      local[k] = *recorded;
    } else {
      todo.push_back(k);
    }
  }
  std::atomic<std::size_t> next{0};
  std::atomic<std::int64_t> done{static_cast<std::int64_t>(mine.size() - todo.size())};
  std::mutex progress_mutex;
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto worker = [&]() {
    while (!InterruptRequested()) {
      const std::size_t j = next.fetch_add(1);
      if (j >= todo.size()) return;
      const std::size_t k = todo[j];
      try {
        local[k] = work(mine[k]);
        if (checkpoint) checkpoint->Record(map, mine[k], local[k]);
      } catch (const Interrupted&) {
        return;
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next.store(todo.size());
        return;
      }
      const std::int64_t finished = done.fetch_add(1) + 1;
      if (progress && rank == 0) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        progress(finished * ranks, n);
      }
    }
  };
  const int count = std::max(1, std::min<int>(threads, static_cast<int>(todo.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < count; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  ThrowIfInterrupted();
  return local;
}

#ifdef UVMS_WITH_MPI
// Every rank gets every result, ordered by item: lengths first, then the bytes, both with
// Allgatherv. Rank r holds items r, r + ranks, ... (`local`, in that order).
std::vector<std::string> GatherAll(const std::vector<std::string>& local, std::int64_t n) {
  const int ranks = Ranks();
  std::vector<long long> lengths(local.size());
  std::string bytes;
  for (std::size_t k = 0; k < local.size(); ++k) {
    lengths[k] = static_cast<long long>(local[k].size());
    bytes += local[k];
  }
  std::vector<int> counts(ranks), displacements(ranks);
  for (int r = 0; r < ranks; ++r) {
    counts[r] = static_cast<int>(n > r ? (n - r + ranks - 1) / ranks : 0);
  }
  for (int r = 1; r < ranks; ++r) displacements[r] = displacements[r - 1] + counts[r - 1];
  std::vector<long long> all_lengths(static_cast<std::size_t>(n));
  MPI_Allgatherv(lengths.data(), static_cast<int>(lengths.size()), MPI_LONG_LONG,
                 all_lengths.data(), counts.data(), displacements.data(), MPI_LONG_LONG,
                 MPI_COMM_WORLD);
  std::vector<int> byte_counts(ranks, 0), byte_displacements(ranks, 0);
  for (int r = 0; r < ranks; ++r) {
    long long total = 0;
    for (int k = 0; k < counts[r]; ++k) total += all_lengths[displacements[r] + k];
    if (total > static_cast<long long>(std::numeric_limits<int>::max())) {
      throw std::runtime_error("result too large for one MPI gather");
    }
    byte_counts[r] = static_cast<int>(total);
  }
  for (int r = 1; r < ranks; ++r) {
    byte_displacements[r] = byte_displacements[r - 1] + byte_counts[r - 1];
  }
  std::string all_bytes(
      static_cast<std::size_t>(byte_displacements[ranks - 1] + byte_counts[ranks - 1]), '\0');
  MPI_Allgatherv(bytes.data(), static_cast<int>(bytes.size()), MPI_CHAR, all_bytes.data(),
                 byte_counts.data(), byte_displacements.data(), MPI_CHAR, MPI_COMM_WORLD);
  std::vector<std::string> results(static_cast<std::size_t>(n));
  for (int r = 0; r < ranks; ++r) {
    std::size_t offset = static_cast<std::size_t>(byte_displacements[r]);
    for (int k = 0; k < counts[r]; ++k) {
      const std::size_t len = static_cast<std::size_t>(all_lengths[displacements[r] + k]);
      results[static_cast<std::size_t>(r + static_cast<std::int64_t>(k) * ranks)] =
          all_bytes.substr(offset, len);
      offset += len;
    }
  }
  return results;
}
#endif

}  // namespace

std::vector<std::string> DistributedMap(
    std::int64_t n, int threads, const std::function<std::string(std::int64_t)>& work,
    const std::function<void(std::int64_t, std::int64_t)>& progress, Checkpoint* checkpoint,
    std::string_view tag) {
  const std::int64_t map = checkpoint ? checkpoint->BeginMap(tag) : -1;
  std::vector<std::int64_t> mine;
  for (std::int64_t i = Rank(); i < n; i += Ranks()) mine.push_back(i);
  if (Ranks() == 1) return RunLocally(mine, n, threads, work, progress, checkpoint, map);
  std::vector<std::string> local;
  try {
    local = RunLocally(mine, n, threads, work, progress, checkpoint, map);
  } catch (const Interrupted&) {
    throw;
  } catch (const InputError& e) {
    AbortAllRanks(2, e.what());
  } catch (const std::exception& e) {
    AbortAllRanks(1, e.what());
  }
#ifdef UVMS_WITH_MPI
  return GatherAll(local, n);
#else
  throw std::logic_error("more than one rank without MPI");
#endif
}

}  // namespace uvms::parallel
