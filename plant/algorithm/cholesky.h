#pragma once
// Forward dynamics' linear solve: zeta_dot from M zeta_dot = tau - bias, M symmetric positive
// definite, by the Cholesky factorisation M = L L^T and two triangular solves (Golub & Van Loan
// 2013, Matrix Computations, 4th ed., sec. 4.2; Featherstone 2008, ch. 6).

#include "plant/types.h"

namespace uvms::internal {

/// x solving A x = b for a symmetric positive-definite A (at most kMaxDof square), written out on
/// stack arrays: Eigen's general LLT costs about 1.5 times as much at n = 8. NaN if A is not
/// positive definite, which the integrators report as a non-finite state.
DofVector SolveSymmetricPositiveDefinite(const DofMatrix& A, const DofVector& b);

}  // namespace uvms::internal
