#pragma once
// Scale-out: threads within a process, MPI ranks across processes. Work item i always computes
// the same result wherever it runs, and results are assembled by index, so a table does not
// depend on the number of threads or ranks.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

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

/// Computes work(i) for every i in [0, n): rank r takes the items with i % ranks == r and runs
/// them on `threads` threads; the results are then gathered on every rank, ordered by i.
/// `progress(done, total)` is called on rank 0 from its worker threads, serialised.
std::vector<std::string> DistributedMap(
    std::int64_t n, int threads, const std::function<std::string(std::int64_t)>& work,
    const std::function<void(std::int64_t, std::int64_t)>& progress = {});

}  // namespace uvms::parallel
