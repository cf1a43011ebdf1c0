// Test plugin whose registration function throws: the loader must turn the exception into one
// line of refused input (exit 2) naming the plugin, and must not let it escape as a crash.

#include <stdexcept>

#include "controllers/plugin.h"

namespace {

void RegisterNothing(uvms::ControllerRegistry& /*registry*/) {
  throw std::runtime_error("fault_registration: registration throws on purpose");
}

}  // namespace

UVMS_CONTROLLER_PLUGIN(RegisterNothing)
