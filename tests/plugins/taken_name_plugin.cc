// Test plugin that registers "smc_eal", a name the built-in registry already holds. The loader
// must refuse the whole plugin rather than shadow or duplicate the built-in law.

#include "tests/plugins/fault_controller.h"

namespace {

void RegisterTakenName(uvms::ControllerRegistry& registry) {
  using uvms::fault_plugins::Fault;
  registry.Add(uvms::fault_plugins::MakeFaultEntry<Fault::kThrow>(
      "smc_eal", "test plugin: a law under a built-in's name"));
}

}  // namespace

UVMS_CONTROLLER_PLUGIN(RegisterTakenName)
