#pragma once
// The disturbance bounds of a study (studies/simulation/bounds.h, `uvmsbench bounds`;
// docs/bounds.md) over its trials, spread on threads and MPI ranks.

#include <cstdint>

#include "controllers/registry.h"
#include "studies/simulation/bounds.h"
#include "studies/simulation/study.h"

namespace uvms {

/// Trials 0..trials-1 of the study, each with its ocean current (as TrialRunner::Run draws it)
/// and its nominal model (TrialRunner::NominalParameters), on `threads` threads (and the MPI
/// ranks, when started by mpirun). The result does not depend on `threads`. Throws
/// std::invalid_argument for trials < 1 or threads < 1, std::domain_error if the reference meets
/// the Euler singularity.
DisturbanceBounds ComputeDisturbanceBounds(const Study& study, const ControllerRegistry& registry,
                                           std::int64_t trials, int threads = 1);

}  // namespace uvms
