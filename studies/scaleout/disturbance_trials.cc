#include "studies/scaleout/disturbance_trials.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "studies/scaleout/parallel.h"
#include "studies/simulation/trial.h"

namespace uvms {

DisturbanceBounds ComputeDisturbanceBounds(const Study& study, const ControllerRegistry& registry,
                                           std::int64_t trials, int threads) {
  if (trials < 1) throw std::invalid_argument("trials must be >= 1: " + std::to_string(trials));
  if (threads < 1) throw std::invalid_argument("threads must be >= 1: " + std::to_string(threads));
  const TrialRunner runner(study, registry);
  const std::vector<std::string> per_trial =
      parallel::DistributedMap(trials, threads, [&](std::int64_t trial) {
        return TrialDisturbanceBytes(study, runner, trial);
      });
  return PoolDisturbanceBounds(study, per_trial);
}

}  // namespace uvms
