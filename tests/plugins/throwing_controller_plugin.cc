// Test plugin: "fault_throw", whose Step() throws std::runtime_error from fault_from_s on (by
// default from the first step, so every trial it runs fails), and "fault_throw_non_std", which
// throws a bare const char* instead. tests/faults/ checks that the campaign goes on and records
// each trial as failed with the reason.

#include "tests/plugins/fault_controller.h"

namespace {

void RegisterThrowingController(uvms::ControllerRegistry& registry) {
  using uvms::fault_plugins::Fault;
  registry.Add(uvms::fault_plugins::MakeFaultEntry<Fault::kThrow>(
      "fault_throw", "test plugin: pd_gravity until fault_from_s, then Step() throws"));
  registry.Add(uvms::fault_plugins::MakeFaultEntry<Fault::kThrowNonStd>(
      "fault_throw_non_std",
      "test plugin: pd_gravity until fault_from_s, then Step() throws a const char*"));
}

}  // namespace

UVMS_CONTROLLER_PLUGIN(RegisterThrowingController)
