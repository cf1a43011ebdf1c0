// Test plugin built for another plugin ABI version: both entry points are written by hand, not
// with UVMS_CONTROLLER_PLUGIN, so that the version can be one ahead of the program's. The loader
// must refuse it before calling the registration function, which therefore aborts: a loader
// that called it would die of SIGABRT rather than exit 2.

#include <cstdlib>

#include "controllers/plugin.h"

extern "C" __attribute__((visibility("default"))) int uvms_controller_plugin_abi_version() {
  return uvms::kControllerPluginAbiVersion + 1;
}

extern "C" __attribute__((visibility("default"))) int uvms_register_controllers(
    uvms::ControllerRegistry* /*registry*/) {
  std::abort();
}
