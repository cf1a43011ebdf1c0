#pragma once
#include <nlohmann/json.hpp>

namespace uvms {

/// Where a result came from: git commit, compiler, flags, build type, date and host. Written in
/// the `provenance` part of every result table, which determinism checks leave out.
nlohmann::json BuildProvenance();

}  // namespace uvms
