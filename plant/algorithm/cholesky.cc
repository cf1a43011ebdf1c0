#include "plant/algorithm/cholesky.h"

#include <cmath>
#include <limits>

namespace uvms::internal {
namespace {

// kN > 0 is n known at compile time, so that the loops unroll; the order of every operation is
// the same for every kN, so are the bits (kN = 0: n = b.size()).
template <int kN>
DofVector SolveSymmetricPositiveDefiniteN(const DofMatrix& A, const DofVector& b) {
  const int n = kN > 0 ? kN : static_cast<int>(b.size());
  double L[kMaxDof][kMaxDof];
  double inverse_diagonal[kMaxDof];
  for (int j = 0; j < n; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
    if (!(d > 0.0)) return DofVector::Constant(n, std::numeric_limits<double>::quiet_NaN());
    L[j][j] = std::sqrt(d);
    inverse_diagonal[j] = 1.0 / L[j][j];
    for (int i = j + 1; i < n; ++i) {
      double v = A(i, j);
      for (int k = 0; k < j; ++k) v -= L[i][k] * L[j][k];
      L[i][j] = v * inverse_diagonal[j];
    }
  }
  double y[kMaxDof];
  for (int i = 0; i < n; ++i) {
    double v = b[i];
    for (int k = 0; k < i; ++k) v -= L[i][k] * y[k];
    y[i] = v * inverse_diagonal[i];
  }
  DofVector x(n);
  for (int i = n - 1; i >= 0; --i) {
    double v = y[i];
    for (int k = i + 1; k < n; ++k) v -= L[k][i] * x[k];
    x[i] = v * inverse_diagonal[i];
  }
  return x;
}

}  // namespace

DofVector SolveSymmetricPositiveDefinite(const DofMatrix& A, const DofVector& b) {
  switch (b.size()) {
    case 7:
      return SolveSymmetricPositiveDefiniteN<7>(A, b);
    case 8:
      return SolveSymmetricPositiveDefiniteN<8>(A, b);
    case 9:
      return SolveSymmetricPositiveDefiniteN<9>(A, b);
    case 10:
      return SolveSymmetricPositiveDefiniteN<10>(A, b);
    default:
      return SolveSymmetricPositiveDefiniteN<0>(A, b);
  }
}

}  // namespace uvms::internal
