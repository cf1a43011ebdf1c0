#pragma once
// What the tuning suites share: the built-in registry, built once, and the tune file name their
// refusals are reported against (in studies/, so that its relative study paths resolve).

#include <string>

#include "controllers/registry.h"

namespace uvms::tuning::test_support {

inline const ControllerRegistry& Registry() {
  static const ControllerRegistry registry = ControllerRegistry::BuiltIn();
  return registry;
}

inline const std::string kTuneSource =
    std::string(UVMS_SOURCE_DIR) + "/studies/tune_under_test.json";

}  // namespace uvms::tuning::test_support
