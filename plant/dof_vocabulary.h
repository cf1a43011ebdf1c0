#pragma once
// The one table of DOF names and units: the columns of traces, the suffixes of metric names,
// the rows of `uvmsbench bounds` and the per-DOF tuning groups all read it.
//
//   index  xi      unit  tau    unit
//   0-2    x y z   m     Fx Fy Fz  N
//   3-5    phi theta psi rad  Wx Wy Wz  N_m
//   6-7    q1 q2   rad   tau1 tau2 N_m
//
// Units are spelled as they appear inside identifiers (metric names, CSV headers): "N_m" for
// newton metres; messages and documents write "N m".

#include <array>
#include <string_view>

#include "plant/types.h"

namespace uvms {

/// xi's entries, in order (seed paper eq. 1).
inline constexpr std::array<std::string_view, kNumDof> kDofNames{"x",     "y",   "z",  "phi",
                                                                 "theta", "psi", "q1", "q2"};
/// The unit of xi_i [m | rad].
inline constexpr std::array<std::string_view, kNumDof> kDofUnits{"m",   "m",   "m",   "rad",
                                                                 "rad", "rad", "rad", "rad"};
/// tau's entries, in order: force and moment on V, joint torques.
inline constexpr std::array<std::string_view, kNumDof> kTauNames{"Fx", "Fy", "Fz",   "Wx",
                                                                 "Wy", "Wz", "tau1", "tau2"};
/// The unit of tau_i [N | N_m].
inline constexpr std::array<std::string_view, kNumDof> kTauUnits{"N",   "N",   "N",   "N_m",
                                                                 "N_m", "N_m", "N_m", "N_m"};

/// True for the rotational entries of xi (attitude and joints): errors in degrees in tables.
inline constexpr bool IsAngle(int dof) { return dof >= 3; }

}  // namespace uvms
