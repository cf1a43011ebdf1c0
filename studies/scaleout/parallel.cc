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

#include "common/input_error.h"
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
// with Interrupted. progress((done_before + done) * ranks, n) on rank 0 estimates the global
// count, `done_before` being this rank's items finished in earlier rounds.
std::vector<std::string> RunLocally(const std::vector<std::int64_t>& mine, std::int64_t n,
                                    int threads,
                                    const std::function<std::string(std::int64_t)>& work,
                                    const std::function<void(std::int64_t, std::int64_t)>& progress,
                                    Checkpoint* checkpoint, std::int64_t map,
                                    std::int64_t done_before = 0) {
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
  std::atomic<std::int64_t> done{done_before +
                                 static_cast<std::int64_t>(mine.size() - todo.size())};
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
// The results of items [begin, end), ordered by item, on every rank (`to_all`: Allgatherv) or
// on rank 0 alone (Gatherv; the other ranks get nothing). Rank r holds the items of the range
// with i % ranks == r (`local`, in that order). Lengths first, then the bytes.
std::vector<std::string> Gather(const std::vector<std::string>& local, std::int64_t begin,
                                std::int64_t end, bool to_all) {
  const int ranks = Ranks();
  const bool receives = to_all || Rank() == 0;
  std::vector<int> counts(ranks, 0), displacements(ranks, 0);
  for (std::int64_t i = begin; i < end; ++i) ++counts[static_cast<int>(i % ranks)];
  for (int r = 1; r < ranks; ++r) displacements[r] = displacements[r - 1] + counts[r - 1];
  std::vector<long long> lengths(local.size());
  std::string bytes;
  for (std::size_t k = 0; k < local.size(); ++k) {
    lengths[k] = static_cast<long long>(local[k].size());
    bytes += local[k];
  }
  const auto gather = [&](const void* send, int count, MPI_Datatype type, void* receive,
                          const int* receive_counts, const int* receive_displacements) {
    if (to_all) {
      MPI_Allgatherv(send, count, type, receive, receive_counts, receive_displacements, type,
                     MPI_COMM_WORLD);
    } else {
      MPI_Gatherv(send, count, type, receive, receive_counts, receive_displacements, type, 0,
                  MPI_COMM_WORLD);
    }
  };
  std::vector<long long> all_lengths(receives ? static_cast<std::size_t>(end - begin) : 0);
  gather(lengths.data(), static_cast<int>(lengths.size()), MPI_LONG_LONG, all_lengths.data(),
         counts.data(), displacements.data());
  std::vector<int> byte_counts(ranks, 0), byte_displacements(ranks, 0);
  if (receives) {
    for (int r = 0; r < ranks; ++r) {
      long long total = 0;
      for (int k = 0; k < counts[r]; ++k) total += all_lengths[displacements[r] + k];
      if (total > static_cast<long long>(std::numeric_limits<int>::max())) {
        throw std::runtime_error("results too large for one MPI gather");
      }
      byte_counts[r] = static_cast<int>(total);
    }
    for (int r = 1; r < ranks; ++r) {
      byte_displacements[r] = byte_displacements[r - 1] + byte_counts[r - 1];
    }
  }
  std::string all_bytes(
      receives ? static_cast<std::size_t>(byte_displacements[ranks - 1] + byte_counts[ranks - 1])
               : 0,
      '\0');
  gather(bytes.data(), static_cast<int>(bytes.size()), MPI_CHAR, all_bytes.data(),
         byte_counts.data(), byte_displacements.data());
  std::vector<std::string> results;
  if (!receives) return results;
  results.resize(static_cast<std::size_t>(end - begin));
  // Item i sits on rank i % ranks, as that rank's next item of the range.
  std::vector<std::size_t> offsets(ranks);
  std::vector<int> taken(ranks, 0);
  for (int r = 0; r < ranks; ++r) offsets[r] = static_cast<std::size_t>(byte_displacements[r]);
  for (std::int64_t i = begin; i < end; ++i) {
    const int r = static_cast<int>(i % ranks);
    const std::size_t len = static_cast<std::size_t>(all_lengths[displacements[r] + taken[r]++]);
    results[static_cast<std::size_t>(i - begin)] = all_bytes.substr(offsets[r], len);
    offsets[r] += len;
  }
  return results;
}
#endif

// RunLocally for the items of the rank, ending every rank at once when it fails under MPI (the
// others would wait for it in the gather forever); a stop request is rethrown.
std::vector<std::string> RunLocallyOrAbort(
    const std::vector<std::int64_t>& mine, std::int64_t n, int threads,
    const std::function<std::string(std::int64_t)>& work,
    const std::function<void(std::int64_t, std::int64_t)>& progress, Checkpoint* checkpoint,
    std::int64_t map, std::int64_t done_before) {
  if (Ranks() == 1) {
    return RunLocally(mine, n, threads, work, progress, checkpoint, map, done_before);
  }
  try {
    return RunLocally(mine, n, threads, work, progress, checkpoint, map, done_before);
  } catch (const Interrupted&) {
    throw;
  } catch (const InputError& e) {
    AbortAllRanks(2, e.what());
  } catch (const std::exception& e) {
    AbortAllRanks(1, e.what());
  }
}

}  // namespace

std::vector<std::string> DistributedMap(
    std::int64_t n, int threads, const std::function<std::string(std::int64_t)>& work,
    const std::function<void(std::int64_t, std::int64_t)>& progress, Checkpoint* checkpoint,
    std::string_view tag) {
  const std::int64_t map = checkpoint ? checkpoint->BeginMap(tag) : -1;
  std::vector<std::int64_t> mine;
  for (std::int64_t i = Rank(); i < n; i += Ranks()) mine.push_back(i);
  std::vector<std::string> local =
      RunLocallyOrAbort(mine, n, threads, work, progress, checkpoint, map, 0);
  if (Ranks() == 1) return local;
#ifdef UVMS_WITH_MPI
  return Gather(local, 0, n, /*to_all=*/true);
#else
  throw std::logic_error("more than one rank without MPI");
#endif
}

void DistributedStream(std::int64_t n, int threads,
                       const std::function<std::string(std::int64_t)>& work,
                       const std::function<void(std::int64_t, std::string&&)>& sink,
                       const std::function<void(std::int64_t, std::int64_t)>& progress,
                       Checkpoint* checkpoint, std::string_view tag, std::int64_t round_items) {
  if (const char* text = std::getenv("UVMS_STREAM_ROUND_ITEMS")) {
    char* end = nullptr;
    const long long value = std::strtoll(text, &end, 10);
    if (end == text || *end != '\0' || value < 1) {
      throw InputError(FormatInputError("environment", "UVMS_STREAM_ROUND_ITEMS", text,
                                        "a positive integer (items per gather round)"));
    }
    round_items = value;
  }
  if (round_items < 1) throw std::invalid_argument("DistributedStream: round_items < 1");
  const std::int64_t map = checkpoint ? checkpoint->BeginMap(tag) : -1;
  std::int64_t done_before = 0;
  for (std::int64_t begin = 0; begin < n; begin += round_items) {
    const std::int64_t end = std::min(n, begin + round_items);
    std::vector<std::int64_t> mine;
    for (std::int64_t i = begin; i < end; ++i) {
      if (i % Ranks() == Rank()) mine.push_back(i);
    }
    std::vector<std::string> local =
        RunLocallyOrAbort(mine, n, threads, work, progress, checkpoint, map, done_before);
    done_before += static_cast<std::int64_t>(mine.size());
    if (Ranks() == 1) {
      for (std::size_t k = 0; k < local.size(); ++k) sink(mine[k], std::move(local[k]));
      continue;
    }
#ifdef UVMS_WITH_MPI
    std::vector<std::string> round = Gather(local, begin, end, /*to_all=*/false);
    local.clear();
    for (std::size_t j = 0; j < round.size(); ++j) {
      sink(begin + static_cast<std::int64_t>(j), std::move(round[j]));
    }
#else
    throw std::logic_error("more than one rank without MPI");
#endif
  }
}

}  // namespace uvms::parallel
