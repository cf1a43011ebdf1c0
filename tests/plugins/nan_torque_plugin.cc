// Test plugin: "fault_nan", whose law returns a NaN torque from fault_from_s on. The trial must
// end at that sample with a failed row naming the non-finite torque, not integrate the NaN.

#include "tests/plugins/fault_controller.h"

namespace {

void RegisterNanTorqueController(uvms::ControllerRegistry& registry) {
  using uvms::fault_plugins::Fault;
  registry.Add(uvms::fault_plugins::MakeFaultEntry<Fault::kNonFiniteTorque>(
      "fault_nan", "test plugin: pd_gravity until fault_from_s, then a NaN torque"));
}

}  // namespace

UVMS_CONTROLLER_PLUGIN(RegisterNanTorqueController)
