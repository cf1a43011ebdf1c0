// A test plugin whose controller cannot be built on MPI rank 1: its constructor throws, which is
// not a trial failure (the trial never starts) but a failed work item. Rank 0 meanwhile finishes
// its own items and waits in the gather; the test proves that every rank still ends, with the
// reason and exit code 1, instead of waiting forever.

#include <cstdlib>
#include <memory>
#include <span>
#include <stdexcept>
#include <string_view>

#include "controllers/plugin.h"

namespace {

struct NoParameters {
  static std::span<const uvms::ParameterField<NoParameters>> Fields() { return {}; }
  bool operator==(const NoParameters&) const = default;
};

class FailsOnRankOne final : public uvms::Controller {
 public:
  FailsOnRankOne(const NoParameters&, std::shared_ptr<const uvms::UvmsModel> nominal)
      : Controller(nominal) {
    const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
    if (rank != nullptr && std::string_view(rank) == "1") {
      throw std::runtime_error("fails_on_rank_one: no hardware on this rank");
    }
  }

 private:
  uvms::DofVector DoStep(double, double, const uvms::PlantState& measured,
                         const uvms::Reference&) override {
    return uvms::DofVector::Zero(measured.zeta.size());
  }
};

void Register(uvms::ControllerRegistry& registry) {
  registry.Add(uvms::MakeControllerEntry<FailsOnRankOne, NoParameters>(
      "fails_on_rank_one", "test plugin: its constructor throws on MPI rank 1"));
}

}  // namespace

UVMS_CONTROLLER_PLUGIN(Register)
