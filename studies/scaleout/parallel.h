#pragma once
// Scale-out: threads within a process, MPI ranks across processes. Work item i always computes
// the same result wherever it runs, and results are assembled by index, so a table does not
// depend on the number of threads or ranks.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace uvms {
class Checkpoint;
}

namespace uvms::parallel {

/// MPI_Init / MPI_Finalize around main() when the program was started by mpirun (and built
/// with MPI); otherwise a single rank.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  bool initialized_ = false;
  int rank_ = 0;
  int size_ = 1;
};

/// This process's rank and the number of ranks (0 and 1 without MPI).
int Rank();
int Ranks();
/// std::thread::hardware_concurrency(), at least 1.
int DefaultThreads();

/// Waits for every rank (nothing without MPI).
void Barrier();
/// Ends every rank now, the reason printed by this one: MPI_Abort under MPI, exit otherwise.
[[noreturn]] void AbortAllRanks(int exit_code, const std::string& reason);

/// Computes work(i) for every i in [0, n): rank r takes the items with i % ranks == r and runs
/// them on `threads` threads; the results are then gathered on every rank, ordered by i.
/// `progress(done, total)` is called on rank 0 from its worker threads, serialised.
///
/// With a checkpoint, the call is its next map (`tag` names what it computes): items found there
/// are taken back instead of computed, and every computed item is recorded as it finishes.
/// A stop request (studies/simulation/interrupt.h) ends the call with Interrupted once the items
/// in progress are abandoned; the finished ones are in the checkpoint. A work item that throws
/// anything else ends the call with that exception on one rank, and ends every rank at once
/// (AbortAllRanks, the reason on stderr) under MPI, where the others would wait for it forever.
std::vector<std::string> DistributedMap(
    std::int64_t n, int threads, const std::function<std::string(std::int64_t)>& work,
    const std::function<void(std::int64_t, std::int64_t)>& progress = {},
    Checkpoint* checkpoint = nullptr, std::string_view tag = "");

/// Items per round of DistributedStream: enough that the threads' idle tail at a round's end is
/// a small share (a few trials in a thousand per thread), few enough that a round of trial
/// results is a few MB.
inline constexpr std::int64_t kStreamRoundItems = 1024;

/// Computes work(i) for every i in [0, n) as DistributedMap does (the same ranks, threads,
/// checkpoint, stop request and failures), but for a writer: the results reach rank 0 alone,
/// handed to `sink(i, bytes)` in order of i, and no rank holds more than one round of them. The
/// items go in rounds of `round_items` consecutive indices; each round is computed (rank r
/// taking its i % ranks == r) and then gathered to rank 0, whose sink sees it before the next
/// round starts. Every rank returns once the last round is gathered; `sink` is called on rank 0
/// only. The memory of a rank is thus one round's results, whatever n is. The environment
/// variable UVMS_STREAM_ROUND_ITEMS, a positive integer, replaces `round_items` (for tests of
/// several rounds on small campaigns; the results never depend on it).
void DistributedStream(std::int64_t n, int threads,
                       const std::function<std::string(std::int64_t)>& work,
                       const std::function<void(std::int64_t, std::string&&)>& sink,
                       const std::function<void(std::int64_t, std::int64_t)>& progress = {},
                       Checkpoint* checkpoint = nullptr, std::string_view tag = "",
                       std::int64_t round_items = kStreamRoundItems);

}  // namespace uvms::parallel
