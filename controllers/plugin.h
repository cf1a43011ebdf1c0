#pragma once
// Run-time controller plugins. A plugin is a shared library (a CMake MODULE) that defines one C
// entry point adding entries to a registry, plus the ABI version it was built against:
//
//   #include "controllers/plugin.h"
//   class MyController : public uvms::Controller {  // MyParameters: an aggregate with Fields()
//    public:
//     MyController(const uvms::Checked<MyParameters>& parameters,
//                  std::shared_ptr<const uvms::UvmsModel> nominal);
//     ...
//   };
//   void RegisterMine(uvms::ControllerRegistry& registry) {
//     registry.Add(uvms::MakeControllerEntry<MyController, MyParameters>("mine", "my law"));
//   }
//   UVMS_CONTROLLER_PLUGIN(RegisterMine)
//
// and is loaded with LoadControllerPlugin(path, &registry) (`uvmsbench --plugin lib.so ...`).
// The registry resolves and checks a law's parameters once, when a study is read, and hands the
// constructor a Checked<MyParameters> for the model's DOFs: the constructor need not check them.
// controllers/example_plugin/ is a complete example, built and tested in the tree.
//
// The interface across the boundary is C++ (Controller's vtable, ControllerEntry), so a plugin
// must be built with the same compiler and the same uvmsbench headers as the program loading
// it; kControllerPluginAbiVersion changes whenever those headers change layout, and the loader
// refuses a mismatch rather than crash. Link the plugin against uvms_controllers with hidden
// symbols (see example_plugin/CMakeLists.txt) so that its copy of the library never interposes
// on the program's.

#include <string>
#include <vector>

#include "controllers/registry.h"

namespace uvms {

/// Bump when controller.h, parameters.h or registry.h change layout or virtual functions.
// 2: Controller::QuasiSlidingBand; 3: 6 + n DOFs (fixed-capacity DofVector, per-DOF defaults
// in PerDof() form); 4: factories bind parameters once (ControllerEntry::Factory returns a
// Maker; constructors take Checked<P>).
inline constexpr int kControllerPluginAbiVersion = 4;

/// The symbols a plugin exports.
inline constexpr const char* kPluginAbiVersionSymbol = "uvms_controller_plugin_abi_version";
inline constexpr const char* kPluginRegisterSymbol = "uvms_register_controllers";

extern "C" {
using UvmsControllerPluginAbiVersionFunction = int (*)();
/// Adds the plugin's entries to `registry`; returns 0 on success. May throw.
using UvmsRegisterControllersFunction = int (*)(uvms::ControllerRegistry* registry);
}

/// dlopen()s `path`, checks its ABI version and lets it register its controllers, first into a
/// staging registry and then, if none of its names is taken, into `registry`. Returns the names
/// it added. Throws InputError naming the path and the dlopen/dlsym message, the version
/// mismatch, a failed registration or the name already registered. The library stays loaded
/// for the life of the process: its factories and vtables live in it.
std::vector<std::string> LoadControllerPlugin(const std::string& path,
                                              ControllerRegistry* registry);

}  // namespace uvms

/// Defines the plugin's two exported C symbols around `register_function`, a
/// void(uvms::ControllerRegistry&).
#define UVMS_CONTROLLER_PLUGIN(register_function)                                              \
  extern "C" __attribute__((visibility("default"))) int uvms_controller_plugin_abi_version() { \
    return ::uvms::kControllerPluginAbiVersion;                                                \
  }                                                                                            \
  extern "C" __attribute__((visibility("default"))) int uvms_register_controllers(             \
      ::uvms::ControllerRegistry* registry) {                                                  \
    register_function(*registry);                                                              \
    return 0;                                                                                  \
  }
