#pragma once
// Interleaved timing of ours against a peer, for benchmarks whose unit of work is large (a whole
// trial): one untimed warm-up of each, then `rounds` rounds that each time one block of ours and
// one of the peer's, ours first on even rounds and the peer's first on odd ones, on the thread's
// CPU clock. The same method as peer_benchmark.cc's per-call blocks (whose helpers are private to
// that file), with the same counters, so that scripts/benchmark_ratios.py reads both:
//
//   ratio, ratio_q1, ratio_q3, ratio_min, ratio_max   ours / theirs per round: median, quartiles,
//                                                     extremes [-]
//   ours_ns, theirs_ns                                median time per call [ns]
//   ours_min_ns, theirs_min_ns                        the fastest round's time per call [ns]
//   rounds, calls_per_block, target (when given)

#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

namespace uvms::bench {

inline std::int64_t ThreadCpuNanoseconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

/// The value at fraction p in [0, 1] of sorted, non-empty values, interpolated linearly between
/// ranks.
inline double Quantile(const std::vector<double>& sorted, double p) {
  const double rank = p * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(rank);
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (rank - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

/// The per-round times of an interleaved measurement [ns], in round order.
struct InterleavedTimes {
  std::vector<double> ours_ns;
  std::vector<double> theirs_ns;
};

/// Runs `ours` and `theirs` once each untimed, then `rounds` interleaved rounds.
template <typename Ours, typename Theirs>
InterleavedTimes Interleave(int rounds, Ours&& ours, Theirs&& theirs) {
  InterleavedTimes times;
  times.ours_ns.reserve(rounds);
  times.theirs_ns.reserve(rounds);
  const auto time = [](auto& block) {
    const std::int64_t start = ThreadCpuNanoseconds();
    block();
    return static_cast<double>(ThreadCpuNanoseconds() - start);
  };
  ours();
  theirs();
  for (int round = 0; round < rounds; ++round) {
    if (round % 2 == 0) {
      times.ours_ns.push_back(time(ours));
      times.theirs_ns.push_back(time(theirs));
    } else {
      times.theirs_ns.push_back(time(theirs));
      times.ours_ns.push_back(time(ours));
    }
  }
  return times;
}

/// Writes the counters above for blocks of `calls_per_block` calls.
inline void WriteInterleavedCounters(benchmark::State& state, const InterleavedTimes& times,
                                     int calls_per_block, std::optional<double> target) {
  std::vector<double> ratios(times.ours_ns.size());
  for (std::size_t i = 0; i < ratios.size(); ++i) {
    ratios[i] = times.ours_ns[i] / times.theirs_ns[i];
  }
  std::vector<double> ours = times.ours_ns, theirs = times.theirs_ns;
  for (std::vector<double>* v : {&ratios, &ours, &theirs}) std::sort(v->begin(), v->end());
  state.counters["ratio"] = Quantile(ratios, 0.5);
  state.counters["ratio_q1"] = Quantile(ratios, 0.25);
  state.counters["ratio_q3"] = Quantile(ratios, 0.75);
  state.counters["ratio_min"] = ratios.front();
  state.counters["ratio_max"] = ratios.back();
  state.counters["ours_ns"] = Quantile(ours, 0.5) / calls_per_block;
  state.counters["theirs_ns"] = Quantile(theirs, 0.5) / calls_per_block;
  state.counters["ours_min_ns"] = ours.front() / calls_per_block;
  state.counters["theirs_min_ns"] = theirs.front() / calls_per_block;
  state.counters["rounds"] = static_cast<double>(ratios.size());
  state.counters["calls_per_block"] = calls_per_block;
  if (target) state.counters["target"] = *target;
}

}  // namespace uvms::bench
