#include "plant/actuation.h"

// The bounded least-squares allocation (AllocationMethod::kBoundedLeastSquares) solves the
// minimal least-squares problem of Harkegard 2002 (sec. 3) in two stages, each by a primal
// active-set method for a convex quadratic programme over the thrust box (Nocedal & Wright 2006,
// Numerical Optimization, 2nd ed., Algorithm 16.3; Bjorck 1996, Numerical Methods for Least
// Squares Problems, sec. 5.2, for the bounded least-squares form), with A = S B (6 x m):
//
//  Stage 1, the fit:  minimise || A f - b ||^2 over l <= f <= u, b = S tau_v.
//    The working set W holds the thrusters fixed at a bound, F the free ones. Per iteration:
//     - p_F = A_F^+ (b - A f), the minimum-norm least-squares step of the free thrusters
//       (complete orthogonal decomposition of A_F, relative rank threshold kRankThreshold), so
//       that a rank-deficient A_F (more free thrusters than DOFs, as usual) is no obstacle;
//     - if A_F p_F is not negligible, step f_F += alpha p_F with the largest alpha <= 1 that
//       keeps f in the box (the ratio test) and fix the thruster that blocks, if any. A step of
//       alpha > 0 lowers the objective strictly, since A_F p_F is the projection of the
//       residual onto range(A_F);
//     - else f minimises the fit with W fixed: if every fixed thruster's gradient
//       g_i = a_i^T (A f - b) points out of the box (g_i >= 0 at l_i, g_i <= 0 at u_i), f is
//       optimal; otherwise the most violating thruster is freed (its next step then moves it
//       into the box: a_i lies outside range(A_F), so p_i has the sign of -g_i).
//    The optimal fit y* = A f* is unique (the objective is strictly convex in y), so the set of
//    minimisers is F* = { f in the box : A f = y* }.
//
//  Stage 2, the minimum norm:  minimise ||f||^2 over F*, i.e. subject to E f = E f_1 (E an
//    orthonormal basis of the row space of A, so that the equality rows are independent) and
//    the box, from stage 1's f_1 (feasible) with W empty (so the working set starts linearly
//    independent, and stays so: a blocking bound always has e_i^T p != 0 for a p in the null
//    space of the working set). Per iteration, x_F = the minimum-norm solution of
//    E_F x = E f_1 - E_W f_W (QR of E_F^T) and p_F = x_F - f_F; a non-negligible p_F is stepped
//    as above; otherwise the multipliers lambda = argmin || E_F^T lambda + f_F || give the
//    fixed thrusters' reduced gradients g_i = f_i + e_i^T E^T lambda, tested and released as in
//    stage 1. The objective is strictly convex: the answer is unique.
//
//  Both stages: a thruster fixed by a step of length zero is not freed again before the next
//  step of positive length (no cycling between fixing and freeing the same thruster at one
//  point). Every iterate lies in the box and the objective never rises, so when a stage hits
//  kMaxIterations (never seen: the tests count the iterations on thousands of random cases) the
//  last iterate is the best feasible one, and is returned with converged = false.
//  A feasible demand is met to rounding: stage 1 then stops at zero residual (to kFitTolerance)
//  and stage 2 keeps E f fixed.

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>

#include "common/json_reader.h"
#include "plant/dof_vocabulary.h"

namespace uvms {
namespace {

using nlohmann::json;

constexpr std::array<std::string_view, 2> kMethodNames{"pseudo_inverse", "bounded_least_squares"};
constexpr std::array<AllocationMethod, 2> kMethods{AllocationMethod::kPseudoInverse,
                                                   AllocationMethod::kBoundedLeastSquares};
constexpr KeyTable<2> kAllocation{
    "study.actuation.allocation",
    "the thruster allocation",
    {{
        input::Enum("method", kMethodNames, "bounded_least_squares", "the allocation method"),
        input::Numbers("dof_weights", 6, Range::NonNegative("-"), "[1, 1, 1, 1, 1, 1]",
                       "priority of each DOF Fx Fy Fz Wx Wy Wz when the demand is infeasible, "
                       "0 = not controlled, not all 0"),
    }}};

/// A singular value below kAllocationRankTolerance * sigma_max counts as zero in the rank of the
/// allocation matrix on the controlled rows [-].
constexpr double kAllocationRankTolerance = 1e-9;
/// Relative rank threshold of the decompositions inside the active-set solver [-].
constexpr double kRankThreshold = 1e-13;
/// Iteration cap of each stage: 10 (m + 6) = 180 with m = kMaxThrusters. An iteration fixes or
/// frees one thruster; the tests' 5000 random solves (6 to 12 thrusters) need at most 32 [-].
constexpr int kMaxIterations = 10 * (kMaxThrusters + kVehicleDof);
/// Stage 1 treats a change of fit below kFitTolerance * (wrench scale) as none, and a gradient
/// below kFitTolerance * (column scale) * (wrench scale) as zero [-].
constexpr double kFitTolerance = 1e-14;
/// Stage 2 treats a step or a reduced gradient below kNormTolerance * (thrust scale) as none [-].
constexpr double kNormTolerance = 1e-12;
/// A step component below kStepNoise times the step's largest is rounding noise [-].
constexpr double kStepNoise = 1e-12;
/// |G(0) - 1| allowed of a transfer function [-].
constexpr double kDcGainTolerance = 1e-9;

using FreeMatrix =
    Eigen::Matrix<double, kVehicleDof, Eigen::Dynamic, 0, kVehicleDof, kMaxThrusters>;
using FreeTransposed =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxThrusters, kVehicleDof>;
using RowVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kVehicleDof, 1>;

enum class Bound : unsigned char { kFree, kLower, kUpper };

// The thrusters' state in one active-set solve, on the stack.
struct ActiveSet {
  std::array<Bound, kMaxThrusters> bound{};
  // Fixed by a step of length zero since the last step of positive length.
  std::array<bool, kMaxThrusters> pinned{};
  std::array<int, kMaxThrusters> free{};
  int num_free = 0;

  void Gather(int m) {
    num_free = 0;
    for (int i = 0; i < m; ++i)
      if (bound[i] == Bound::kFree) free[num_free++] = i;
  }
};

// The ratio test: the largest alpha <= 1 with f_F + alpha p_F inside the box; steps f, fixes the
// blocking thruster at its bound and returns whether the full step was taken.
bool StepInBox(const ThrustVector& p, const ThrustVector& lower, const ThrustVector& upper,
               ThrustVector& f, ActiveSet& set) {
  double alpha = 1.0;
  int blocking = -1;
  Bound side = Bound::kFree;
  // A component that is rounding noise of the others (where the exact step has a zero) must not
  // block: fixing its thruster would make the working set dependent. The clamp below keeps f in
  // the box all the same.
  const double noise = kStepNoise * p.cwiseAbs().maxCoeff();
  for (int k = 0; k < set.num_free; ++k) {
    const int i = set.free[k];
    if (std::abs(p[k]) <= noise) continue;
    const Bound toward = p[k] < 0.0 ? Bound::kLower : Bound::kUpper;
    const double room = (toward == Bound::kLower ? lower[i] : upper[i]) - f[i];
    const double t = std::max(0.0, room / p[k]);
    if (t < alpha) {
      alpha = t;
      blocking = i;
      side = toward;
    }
  }
  if (alpha > 0.0) set.pinned.fill(false);
  for (int k = 0; k < set.num_free; ++k) {
    const int i = set.free[k];
    f[i] = std::clamp(f[i] + alpha * p[k], lower[i], upper[i]);
  }
  if (blocking < 0) return true;
  f[blocking] = side == Bound::kLower ? lower[blocking] : upper[blocking];
  set.bound[blocking] = side;
  if (alpha == 0.0) set.pinned[blocking] = true;
  return false;
}

// The fixed thruster whose gradient g_i (the derivative of the objective in f_i) points most
// into the box by more than `tolerance`, or -1.
int MostViolating(const ThrustVector& gradient, const ActiveSet& set, double tolerance) {
  int release = -1;
  double worst = tolerance;
  for (int i = 0; i < gradient.size(); ++i) {
    if (set.bound[i] == Bound::kFree || set.pinned[i]) continue;
    const double into_box = set.bound[i] == Bound::kLower ? -gradient[i] : gradient[i];
    if (into_box > worst) {
      worst = into_box;
      release = i;
    }
  }
  return release;
}

// Stage 1: f (in the box on entry) becomes argmin ||A f - b|| over the box. Returns the
// iterations; *converged false when the cap was hit.
int SolveFit(const AllocationMatrix& A, const Vector6& b, const ThrustVector& lower,
             const ThrustVector& upper, ThrustVector& f, bool* converged) {
  const int m = static_cast<int>(A.cols());
  const double thrust_scale = std::max(lower.cwiseAbs().maxCoeff(), upper.cwiseAbs().maxCoeff());
  const double column_scale = A.colwise().norm().maxCoeff();
  const double wrench_scale = b.norm() + column_scale * thrust_scale;
  const double fit_tolerance = kFitTolerance * wrench_scale;
  const double gradient_tolerance = kFitTolerance * column_scale * wrench_scale;

  ActiveSet set;
  for (int i = 0; i < m; ++i) {
    set.bound[i] = f[i] <= lower[i]   ? Bound::kLower
                   : f[i] >= upper[i] ? Bound::kUpper
                                      : Bound::kFree;
  }
  Eigen::CompleteOrthogonalDecomposition<FreeMatrix> cod(kVehicleDof, kMaxThrusters);
  cod.setThreshold(kRankThreshold);
  FreeMatrix A_F(kVehicleDof, m);
  ThrustVector p(m);
  bool at_subspace_minimum = false;
  *converged = false;
  int iteration = 0;
  while (iteration < kMaxIterations) {
    ++iteration;
    const Vector6 residual = b - A * f;
    if (!at_subspace_minimum) {
      set.Gather(m);
      if (set.num_free > 0) {
        A_F.resize(kVehicleDof, set.num_free);
        for (int k = 0; k < set.num_free; ++k) A_F.col(k) = A.col(set.free[k]);
        cod.compute(A_F);
        p.resize(set.num_free);
        p = cod.solve(residual);
        if ((A_F * p).norm() > fit_tolerance) {
          at_subspace_minimum = StepInBox(p, lower, upper, f, set);
          continue;
        }
      }
    }
    const ThrustVector gradient = -(A.transpose() * residual);
    const int release = MostViolating(gradient, set, gradient_tolerance);
    if (release < 0) {
      *converged = true;
      break;
    }
    set.bound[release] = Bound::kFree;
    at_subspace_minimum = false;
  }
  return iteration;
}

// Stage 2: f (stage 1's answer on entry) becomes argmin ||f|| over the box with E f fixed.
int SolveMinimumNorm(
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, kMaxThrusters>& E,
    const ThrustVector& lower, const ThrustVector& upper, ThrustVector& f, bool* converged) {
  const int m = static_cast<int>(E.cols());
  const int r = static_cast<int>(E.rows());
  const double thrust_scale = std::max(lower.cwiseAbs().maxCoeff(), upper.cwiseAbs().maxCoeff());
  const double tolerance = kNormTolerance * thrust_scale;
  const RowVector target = E * f;

  ActiveSet set;  // every thruster free: an independent working set
  Eigen::HouseholderQR<FreeTransposed> qr(kMaxThrusters, kVehicleDof);
  FreeTransposed E_F_T(m, r);
  ThrustVector p(m), x(m), f_F(m), z(m);
  RowVector c(r), lambda(r);
  *converged = false;
  int iteration = 0;
  while (iteration < kMaxIterations) {
    ++iteration;
    set.Gather(m);
    if (set.num_free < r) break;  // cannot happen with an independent working set
    const int nf = set.num_free;
    E_F_T.resize(nf, r);
    f_F.resize(nf);
    c = target;
    for (int i = 0, k = 0; i < m; ++i) {
      if (set.bound[i] == Bound::kFree) {
        E_F_T.row(k) = E.col(i).transpose();
        f_F[k++] = f[i];
      } else {
        c -= E.col(i) * f[i];
      }
    }
    qr.compute(E_F_T);
    // With as many free thrusters as equality rows, E_F is square and (the working set being
    // independent) nonsingular: f is the subspace's only point, and the step is zero. Solving for
    // it anyway returns rounding of the order of cond(E_F) * eps, which may exceed the tolerance
    // and would fix one thruster too many.
    if (nf > r) {
      // E_F = R^T Q^T, so the minimum-norm solution of E_F x = c is x = Q [R^-T c; 0].
      z.setZero(nf);
      z.head(r) =
          qr.matrixQR().topLeftCorner(r, r).triangularView<Eigen::Upper>().transpose().solve(c);
      x.resize(nf);
      x = qr.householderQ() * z;
      p.resize(nf);
      p = x - f_F;
      if (p.norm() > tolerance) {
        StepInBox(p, lower, upper, f, set);
        continue;
      }
    }
    f_F = -f_F;
    lambda = qr.solve(f_F);
    const ThrustVector gradient = f + E.transpose() * lambda;
    const int release = MostViolating(gradient, set, tolerance);
    if (release < 0) {
      *converged = true;
      break;
    }
    set.bound[release] = Bound::kFree;
  }
  return iteration;
}

// The problem of the allocation as "VALUE", "WHAT" of an input error, or empty strings.
struct Problem {
  std::string value;
  std::string expected;
  bool ok() const { return value.empty(); }
};

Problem AllocationProblem(const std::vector<ThrusterParameters>& thrusters,
                          const AllocationOptions& options) {
  if (thrusters.empty()) return {"no thrusters", "a model with thrusters to allocate to"};
  if (thrusters.size() > static_cast<std::size_t>(kMaxThrusters)) {
    return {std::to_string(thrusters.size()) + " thrusters",
            "at most " + std::to_string(kMaxThrusters) + " thrusters"};
  }
  const Vector6& s = options.dof_weights;
  if (!s.allFinite() || (s.array() < 0.0).any() || !(s.array() > 0.0).any()) {
    return {"dof_weights [" + FormatNumber(s[0]) + ", " + FormatNumber(s[1]) + ", " +
                FormatNumber(s[2]) + ", " + FormatNumber(s[3]) + ", " + FormatNumber(s[4]) + ", " +
                FormatNumber(s[5]) + "]",
            "6 finite numbers >= 0 [-], not all 0"};
  }
  const AllocationMatrix B = MakeAllocationMatrix(thrusters);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, kMaxThrusters> B_c(0, B.cols());
  std::string names;
  for (int row = 0; row < kVehicleDof; ++row) {
    if (!(s[row] > 0.0)) continue;
    B_c.conservativeResize(B_c.rows() + 1, Eigen::NoChange);
    B_c.row(B_c.rows() - 1) = B.row(row);
    if (!names.empty()) names += ' ';
    names += kVehicleTauNames[row];
  }
  if (!B_c.allFinite()) {
    return {"a thruster position or direction that is not finite",
            "finite thruster positions [m] and directions [-]"};
  }
  const Eigen::JacobiSVD<decltype(B_c)> svd(B_c);
  const auto& sigma = svd.singularValues();
  int rank = 0;
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    if (sigma[i] > kAllocationRankTolerance * sigma[0]) ++rank;
  }
  if (rank < B_c.rows()) {
    return {"rank " + std::to_string(rank) + " on " + names,
            "thrusters whose allocation matrix has full rank on the controlled DOFs (rank " +
                std::to_string(B_c.rows()) + ", singular values above " +
                FormatNumber(kAllocationRankTolerance) + " of the largest)"};
  }
  return {};
}

[[noreturn]] void Refuse(const std::string& what) { throw std::invalid_argument(what); }

std::string ThrusterName(const ThrusterParameters& t, std::size_t i) {
  return "thruster " + std::to_string(i) + (t.name.empty() ? "" : " (" + t.name + ")");
}

// A linear interpolation in a curve sorted by thrust, clamped to its ends.
template <typename Value>
double Interpolate(const std::vector<ThrustCurvePoint>& curve, double thrust_N, Value value) {
  if (curve.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (thrust_N <= curve.front().thrust_N) return value(curve.front());
  if (thrust_N >= curve.back().thrust_N) return value(curve.back());
  const auto upper =
      std::upper_bound(curve.begin(), curve.end(), thrust_N,
                       [](double f, const ThrustCurvePoint& point) { return f < point.thrust_N; });
  const ThrustCurvePoint& a = *(upper - 1);
  const ThrustCurvePoint& b = *upper;
  const double t = (thrust_N - a.thrust_N) / (b.thrust_N - a.thrust_N);
  return value(a) + t * (value(b) - value(a));
}

}  // namespace

AllocationOptions ParseAllocationOptions(const nlohmann::json& j, const std::string& source,
                                         const std::string& json_path) {
  const JsonReader in(j, source, json_path, kAllocation);
  AllocationOptions o;
  const std::string method = ReadEnum(in, kAllocation["method"]);
  o.method =
      kMethods[std::find(kMethodNames.begin(), kMethodNames.end(), method) - kMethodNames.begin()];
  o.dof_weights = in.Vector<6>("dof_weights", o.dof_weights, kAllocation["dof_weights"].range);
  if (!(o.dof_weights.array() > 0.0).any()) {
    in.Refuse("dof_weights",
              "6 numbers >= 0 [-] per DOF [Fx Fy Fz Wx Wy Wz], not all 0 (a weight of 0 leaves "
              "its DOF uncontrolled)");
  }
  return o;
}

InputObject AllocationInputObject() { return kAllocation.Object(); }

void to_json(nlohmann::json& j, const AllocationOptions& options) {
  const auto method = std::find(kMethods.begin(), kMethods.end(), options.method);
  j = json{{"method", kMethodNames[method - kMethods.begin()]},
           {"dof_weights", std::vector<double>(options.dof_weights.data(),
                                               options.dof_weights.data() + kVehicleDof)}};
}

AllocationMatrix MakeAllocationMatrix(const std::vector<ThrusterParameters>& thrusters) {
  if (thrusters.size() > static_cast<std::size_t>(kMaxThrusters)) {
    throw std::invalid_argument(std::to_string(thrusters.size()) + " thrusters: expected at most " +
                                std::to_string(kMaxThrusters));
  }
  AllocationMatrix B(kVehicleDof, static_cast<Eigen::Index>(thrusters.size()));
  for (std::size_t i = 0; i < thrusters.size(); ++i) {
    const Vector3& d = thrusters[i].direction;
    B.col(static_cast<Eigen::Index>(i)) << d, thrusters[i].position_m.cross(d);
  }
  return B;
}

void ValidateAllocation(const std::vector<ThrusterParameters>& thrusters,
                        const AllocationOptions& options, const std::string& source,
                        const std::string& json_path) {
  const Problem problem = AllocationProblem(thrusters, options);
  if (!problem.ok()) {
    throw InputError(FormatInputError(source, json_path, problem.value, problem.expected));
  }
}

std::string ActuatorDynamicsProblem(const ActuatorDynamics& dynamics) {
  switch (dynamics.kind) {
    case ActuatorDynamics::Kind::kNone:
      return "";
    case ActuatorDynamics::Kind::kFirstOrder:
      if (std::isfinite(dynamics.time_constant_s) && dynamics.time_constant_s > 0.0) return "";
      return "a finite time constant > 0 [s]";
    case ActuatorDynamics::Kind::kTransferFunction:
      break;
  }
  const std::vector<double>& num = dynamics.numerator;
  const std::vector<double>& den = dynamics.denominator;
  const int k = static_cast<int>(den.size()) - 1;
  if (k < 1 || k > kMaxActuatorOrder) {
    return "a denominator of 2 to " + std::to_string(kMaxActuatorOrder + 1) +
           " coefficients (order 1 to " + std::to_string(kMaxActuatorOrder) + ")";
  }
  if (num.empty() || num.size() > den.size()) {
    return "a numerator of 1 to " + std::to_string(den.size()) +
           " coefficients (no more than the denominator: a proper transfer function)";
  }
  const auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  if (!finite(num) || !finite(den)) return "finite coefficients";
  if (den[0] == 0.0) return "a leading denominator coefficient a_0 != 0";
  std::array<double, kMaxActuatorOrder + 1> a{};
  for (int i = 0; i <= k; ++i) a[i] = den[i] / den[0];
  bool stable = std::all_of(a.begin() + 1, a.begin() + k + 1, [](double x) { return x > 0.0; });
  if (k == 3) stable = stable && a[1] * a[2] > a[3];
  if (!stable) {
    return "a denominator with every root in the open left half-plane (Routh-Hurwitz: every "
           "a_i / a_0 > 0" +
           std::string(k == 3 ? ", and a_1 a_2 > a_0 a_3" : "") + ")";
  }
  const double gain = num.back() / den.back();
  if (!(std::abs(gain - 1.0) <= kDcGainTolerance)) {
    return "unit DC gain b_m / a_k = 1 (to " + FormatNumber(kDcGainTolerance) + "), not " +
           FormatNumber(gain);
  }
  return "";
}

Actuators::Actuators(const ModelParameters& model, const AllocationOptions& options)
    : num_thrusters_(static_cast<int>(model.thrusters.size())),
      num_joints_(model.num_joints()),
      options_(options) {
  const Problem problem = AllocationProblem(model.thrusters, options);
  if (!problem.ok()) Refuse("Actuators: " + problem.value + ": expected " + problem.expected);
  if (num_joints_ > kMaxJoints) {
    Refuse("Actuators: " + std::to_string(num_joints_) + " joints: expected at most " +
           std::to_string(kMaxJoints));
  }
  if (!model.joint_actuators.empty() &&
      static_cast<int>(model.joint_actuators.size()) != num_joints_) {
    Refuse("Actuators: " + std::to_string(model.joint_actuators.size()) +
           " joint actuators: expected none or one per joint (" + std::to_string(num_joints_) +
           ")");
  }
  const int m = num_thrusters_;
  matrix_ = MakeAllocationMatrix(model.thrusters);
  lower_.resize(m);
  upper_.resize(m);
  realisations_.reserve(m + num_joints_);
  curves_.reserve(m);
  for (int i = 0; i < m; ++i) AddThruster(model.thrusters[i], i);
  joint_limit_.setConstant(std::numeric_limits<double>::infinity());
  for (int j = 0; j < num_joints_; ++j) {
    if (model.joint_actuators.empty()) {
      AddRealisation(ActuatorDynamics{}, "");
    } else {
      AddJointActuator(model.joint_actuators[j], j);
    }
  }
  FactorAllocation();
}

void Actuators::AddRealisation(const ActuatorDynamics& dynamics, const std::string& who) {
  if (const std::string why = ActuatorDynamicsProblem(dynamics); !why.empty()) {
    Refuse("Actuators: " + who + ": dynamics: expected " + why);
  }
  Realisation r;
  r.first_state = num_states_;
  r.a.setZero();
  r.c.setZero();
  switch (dynamics.kind) {
    case ActuatorDynamics::Kind::kNone:
      break;
    case ActuatorDynamics::Kind::kFirstOrder:
      r.order = 1;
      r.a[0] = 1.0 / dynamics.time_constant_s;
      r.input_gain = 1.0 / dynamics.time_constant_s;
      r.c[0] = 1.0;
      r.d = 0.0;
      break;
    case ActuatorDynamics::Kind::kTransferFunction: {
      const std::vector<double>& den = dynamics.denominator;
      const std::vector<double>& num = dynamics.numerator;
      const int k = static_cast<int>(den.size()) - 1;
      // beta_0 .. beta_k: the numerator over a_0, padded to degree k.
      std::array<double, kMaxActuatorOrder + 1> beta{};
      const int offset = k + 1 - static_cast<int>(num.size());
      for (std::size_t i = 0; i < num.size(); ++i) beta[offset + i] = num[i] / den[0];
      r.order = k;
      r.d = beta[0];
      for (int i = 1; i <= k; ++i) {
        r.a[i - 1] = den[i] / den[0];
        r.c[i - 1] = beta[i] - r.d * r.a[i - 1];
      }
      break;
    }
  }
  num_states_ += r.order;
  realisations_.push_back(r);
}

void Actuators::AddThruster(const ThrusterParameters& t, int i) {
  const std::string who = ThrusterName(t, i);
  if (!t.position_m.allFinite() || !t.direction.allFinite() ||
      !(std::abs(t.direction.norm() - 1.0) <= 1e-9)) {
    Refuse("Actuators: " + who +
           ": expected a finite position [m] and a unit direction (|d| = 1 to 1e-9) [-]");
  }
  if (!(std::isfinite(t.min_thrust_N) && std::isfinite(t.max_thrust_N) && t.min_thrust_N <= 0.0 &&
        t.max_thrust_N > 0.0)) {
    Refuse("Actuators: " + who + ": thrust limits [" + FormatNumber(t.min_thrust_N) + ", " +
           FormatNumber(t.max_thrust_N) + "]: expected finite min_thrust_N <= 0 < max_thrust_N");
  }
  lower_[i] = t.min_thrust_N;
  upper_[i] = t.max_thrust_N;
  if (!t.curve.empty()) {
    bool increasing = t.curve.size() >= 2;
    for (std::size_t k = 0; k < t.curve.size(); ++k) {
      const ThrustCurvePoint& q = t.curve[k];
      increasing = increasing && std::isfinite(q.thrust_N) && std::isfinite(q.command_V) &&
                   std::isfinite(q.power_W) && (k == 0 || q.thrust_N > t.curve[k - 1].thrust_N);
    }
    if (!increasing) {
      Refuse("Actuators: " + who +
             ": curve: expected >= 2 finite points with strictly increasing thrust");
    }
  }
  curves_.push_back(t.curve);
  AddRealisation(t.dynamics, who);
}

void Actuators::AddJointActuator(const JointActuatorParameters& joint, int j) {
  const std::string who = "joint actuator " + std::to_string(j);
  if (!(std::isfinite(joint.max_torque_Nm) && joint.max_torque_Nm > 0.0)) {
    Refuse("Actuators: " + who + ": max_torque_Nm " + FormatNumber(joint.max_torque_Nm) +
           ": expected a finite number > 0 [N m]");
  }
  if (joint.dynamics.kind == ActuatorDynamics::Kind::kTransferFunction) {
    Refuse("Actuators: " + who + ": dynamics: expected none or a first-order lag");
  }
  joint_limit_[j] = joint.max_torque_Nm;
  AddRealisation(joint.dynamics, who);
}

void Actuators::FactorAllocation() {
  // The pseudo-inverse on the controlled rows, and the row basis of S B (stage 2).
  const int m = num_thrusters_;
  weighted_ = options_.dof_weights.asDiagonal() * matrix_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, kMaxThrusters> B_c(0, m);
  std::array<int, kVehicleDof> rows{};
  int num_rows = 0;
  for (int row = 0; row < kVehicleDof; ++row) {
    if (options_.dof_weights[row] > 0.0) rows[num_rows++] = row;
  }
  B_c.resize(num_rows, m);
  for (int k = 0; k < num_rows; ++k) B_c.row(k) = matrix_.row(rows[k]);
  const Eigen::CompleteOrthogonalDecomposition<decltype(B_c)> cod(B_c);
  const auto P_c = cod.pseudoInverse();
  pseudo_inverse_.setZero(m, kVehicleDof);
  for (int k = 0; k < num_rows; ++k) pseudo_inverse_.col(rows[k]) = P_c.col(k);
  const Eigen::JacobiSVD<AllocationMatrix> svd(weighted_, Eigen::ComputeThinV);
  row_basis_ = svd.matrixV().leftCols(num_rows).transpose();
}

ActuatorVector Actuators::Command(const DofVector& tau_cmd) const {
  ActuatorVector u(num_inputs());
  u.head(num_thrusters_) = Allocate(tau_cmd.head<kVehicleDof>());
  for (int j = 0; j < num_joints_; ++j) {
    u[num_thrusters_ + j] = std::clamp(tau_cmd[kVehicleDof + j], -joint_limit_[j], joint_limit_[j]);
  }
  return u;
}

ThrustVector Actuators::Allocate(const Vector6& wrench) const {
  if (options_.method == AllocationMethod::kBoundedLeastSquares) {
    return AllocateBounded(wrench).thrust;
  }
  ThrustVector f = pseudo_inverse_ * wrench;
  return f.cwiseMax(lower_).cwiseMin(upper_);
}

BoundedAllocation Actuators::AllocateBounded(const Vector6& wrench) const {
  BoundedAllocation out;
  // The clamped pseudo-inverse solution is a start inside the box, often near the answer.
  out.thrust = pseudo_inverse_ * wrench;
  out.thrust = out.thrust.cwiseMax(lower_).cwiseMin(upper_);
  const Vector6 b = options_.dof_weights.cwiseProduct(wrench);
  bool fit_converged = false, norm_converged = false;
  out.stage1_iterations = SolveFit(weighted_, b, lower_, upper_, out.thrust, &fit_converged);
  out.stage2_iterations = SolveMinimumNorm(row_basis_, lower_, upper_, out.thrust, &norm_converged);
  out.converged = fit_converged && norm_converged;
  return out;
}

ActuatorStateVector Actuators::StateDerivative(const ActuatorStateVector& w,
                                               const ActuatorVector& command) const {
  ActuatorStateVector w_dot(num_states_);
  for (int i = 0; i < num_inputs(); ++i) {
    const Realisation& r = realisations_[i];
    if (r.order == 0) continue;
    const auto x = w.segment(r.first_state, r.order);
    // Controllable canonical form: x_1' = -a . x + g u, x_j' = x_{j-1}.
    w_dot[r.first_state] = r.input_gain * command[i] - r.a.head(r.order).dot(x);
    for (int j = 1; j < r.order; ++j) w_dot[r.first_state + j] = x[j - 1];
  }
  return w_dot;
}

ActuatorVector Actuators::Output(const ActuatorStateVector& w,
                                 const ActuatorVector& command) const {
  ActuatorVector u(num_inputs());
  for (int i = 0; i < num_inputs(); ++i) {
    const Realisation& r = realisations_[i];
    double y = r.d * command[i];
    if (r.order > 0) y += r.c.head(r.order).dot(w.segment(r.first_state, r.order));
    if (i < num_thrusters_) {
      u[i] = std::clamp(y, lower_[i], upper_[i]);
    } else {
      const double limit = joint_limit_[i - num_thrusters_];
      u[i] = std::clamp(y, -limit, limit);
    }
  }
  return u;
}

DofVector Actuators::GeneralizedForce(const ActuatorVector& output) const {
  DofVector tau(kVehicleDof + num_joints_);
  tau.head<kVehicleDof>() = matrix_ * output.head(num_thrusters_);
  tau.tail(num_joints_) = output.tail(num_joints_);
  return tau;
}

bool Actuators::has_curve(int i) const { return !curves_[i].empty(); }

double Actuators::Power(int i, double thrust_N) const {
  return Interpolate(curves_[i], thrust_N, [](const ThrustCurvePoint& p) { return p.power_W; });
}

double Actuators::CommandVoltage(int i, double thrust_N) const {
  return Interpolate(curves_[i], thrust_N, [](const ThrustCurvePoint& p) { return p.command_V; });
}

}  // namespace uvms
