#include "controllers/plugin.h"

#include <dlfcn.h>

#include <exception>
#include <stdexcept>

#include "common/input_error.h"
#include "common/json_reader.h"

namespace uvms {
namespace {

std::string DlError() {
  const char* message = dlerror();
  return message ? message : "no message";
}

// What every refusal ends with: the one line "SOURCE: PROBLEM: expected WHAT" that every refused
// input takes (common/input_error.h), the plugin's path as its source.
constexpr const char* kExpectedPlugin =
    ": expected a shared library defined with UVMS_CONTROLLER_PLUGIN (controllers/plugin.h)";

}  // namespace

std::vector<std::string> LoadControllerPlugin(const std::string& path,
                                              ControllerRegistry* registry) {
  const std::string source = "controller plugin '" + path + "'";
  if (registry == nullptr) throw std::invalid_argument(source + ": the registry is null");
  // RTLD_LOCAL: the plugin's own symbols stay out of the global namespace, so two plugins cannot
  // collide; RTLD_NOW: a missing symbol fails here, not at the first Step().
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    throw InputError(source + ": dlopen failed: " + DlError() + kExpectedPlugin);
  }

  dlerror();
  const auto version = reinterpret_cast<UvmsControllerPluginAbiVersionFunction>(
      dlsym(handle, kPluginAbiVersionSymbol));
  if (version == nullptr) {
    throw InputError(source + ": no symbol " + kPluginAbiVersionSymbol + " (" + DlError() + ")" +
                     kExpectedPlugin);
  }
  if (const int built_for = version(); built_for != kControllerPluginAbiVersion) {
    throw InputError(source + ": built for plugin ABI version " + std::to_string(built_for) +
                     ": expected version " + std::to_string(kControllerPluginAbiVersion) +
                     ", this program's (rebuild the plugin against these headers)");
  }
  const auto register_controllers =
      reinterpret_cast<UvmsRegisterControllersFunction>(dlsym(handle, kPluginRegisterSymbol));
  if (register_controllers == nullptr) {
    throw InputError(source + ": no symbol " + kPluginRegisterSymbol + " (" + DlError() + ")" +
                     kExpectedPlugin);
  }

  ControllerRegistry staged;
  int status = 0;
  try {
    status = register_controllers(&staged);
  } catch (const std::exception& e) {
    throw InputError(source + ": registration failed: " + e.what() +
                     ": expected a registration that adds valid controller entries");
  }
  if (status != 0) {
    throw InputError(source + ": registration failed with status " + std::to_string(status) +
                     ": expected status 0");
  }
  std::vector<std::string> names = staged.Names();
  const std::vector<std::string> registered = registry->Names();
  const std::vector<std::string_view> taken(registered.begin(), registered.end());
  for (const std::string& name : names) {
    if (registry->Contains(name)) {
      throw InputError(source + ": controller '" + name +
                       "' is already registered: expected a name not yet taken (taken: " +
                       JoinNames(taken) + ")");
    }
  }
  for (const ControllerEntry& entry : staged.entries()) registry->Add(entry);
  // The handle is never closed: the registry's factories and every controller they build run
  // code that lives in the library.
  return names;
}

}  // namespace uvms
