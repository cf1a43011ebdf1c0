// Test plugin: "fault_throw", whose Step() throws std::runtime_error from fault_from_s on (by
// default from the first step, so every trial it runs fails), "fault_throw_non_std", which
// throws a bare const char* instead, and "fault_throw_construct", whose constructor throws.
// tests/faults/ checks that the campaign goes on and records each trial as failed with the
// reason.

#include "tests/plugins/fault_controller.h"

namespace {

void RegisterThrowingController(uvms::ControllerRegistry& registry) {
  using uvms::fault_plugins::Fault;
  registry.Add(uvms::fault_plugins::MakeFaultEntry<Fault::kThrow>(
      "fault_throw", "test plugin: pd_gravity until fault_from_s, then Step() throws"));
  registry.Add(uvms::fault_plugins::MakeFaultEntry<Fault::kThrowNonStd>(
      "fault_throw_non_std",
      "test plugin: pd_gravity until fault_from_s, then Step() throws a const char*"));
  registry.Add(uvms::fault_plugins::MakeFaultEntry<Fault::kThrowInConstructor>(
      "fault_throw_construct", "test plugin: the constructor throws, so no trial can start"));
}

}  // namespace

UVMS_CONTROLLER_PLUGIN(RegisterThrowingController)
