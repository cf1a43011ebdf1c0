// A test plugin whose controller cannot be built on MPI rank 1: its constructor throws there.
// That fails the trials rank 1 runs, each recorded with the reason, as on threads, and both
// ranks finish the campaign (tests/cli/resume_test.py, mpi_failed_item).

#include <cstdlib>
#include <memory>
#include <span>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "controllers/plugin.h"

namespace {

struct NoParameters {
  static std::span<const uvms::ParameterField<NoParameters>> Fields() { return {}; }
  bool operator==(const NoParameters&) const = default;
};

class FailsOnRankOne final : public uvms::Controller {
 public:
  FailsOnRankOne(const uvms::Checked<NoParameters>&, std::shared_ptr<const uvms::UvmsModel> nominal)
      : Controller(std::move(nominal)) {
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
