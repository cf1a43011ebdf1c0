// The optimiser core, Minimize(), on objectives whose optimum is known: every algorithm the tune
// file accepts, the start as the first evaluation, the best kept, the budget, the seed, native
// and penalty constraints, and NLopt's exits that are not failures.

#include "studies/tuning/optimizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace uvms::tuning {
namespace optimizer_test {
namespace {

// A bowl with its minimum 0.5 at a point away from the box's centre and faces, so that neither
// DIRECT's first sample nor a bound gives it away.
const std::vector<double> kOptimum = {0.3, 0.7, 0.55};

PointValue Bowl(const std::vector<double>& u) {
  double f = 0.5;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double d = u[i] - kOptimum[i];
    f += (1.0 + static_cast<double>(i)) * d * d;
  }
  return {f, {}};
}

AlgorithmSettings Settings(std::string global, std::string local, int global_evaluations,
                           int local_evaluations) {
  AlgorithmSettings s;
  s.global = std::move(global);
  s.local = std::move(local);
  s.global_evaluations = global_evaluations;
  s.local_evaluations = local_evaluations;
  s.xtol_rel = 1e-7;
  s.ftol_rel = 1e-12;
  return s;
}

class QuadraticTest : public ::testing::TestWithParam<std::tuple<const char*, const char*, int>> {};

TEST_P(QuadraticTest, FindsTheKnownOptimum) {
  const auto [global, local, global_evaluations] = GetParam();
  const std::vector<double> start = {0.9, 0.1, 0.2};
  const OptimizerResult r =
      Minimize(Bowl, 3, start, Settings(global, local, global_evaluations, 400), 0.0);
  const OptimizerPoint& best = r.points[r.best];
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(best.u[i], kOptimum[i], 2e-3) << i;
  EXPECT_NEAR(best.value.cost, 0.5, 1e-5);
  EXPECT_EQ(r.points[0].u, start);
  EXPECT_EQ(r.points[0].phase, "start");
}

INSTANTIATE_TEST_SUITE_P(Algorithms, QuadraticTest,
                         ::testing::Values(std::make_tuple("GN_DIRECT_L", "LN_SBPLX", 60),
                                           std::make_tuple("GN_DIRECT", "LN_BOBYQA", 60),
                                           std::make_tuple("GN_CRS2_LM", "LN_COBYLA", 80),
                                           std::make_tuple("GN_ISRES", "LN_NELDERMEAD", 80),
                                           std::make_tuple("GN_DIRECT_L_RAND", "LN_PRAXIS", 60),
                                           std::make_tuple("GN_ESCH", "LN_SBPLX", 60),
                                           std::make_tuple("none", "LN_BOBYQA", 0)),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param)) + "_" +
                                  std::get<1>(info.param);
                         });

TEST(Minimize, GlobalSearchAloneGetsCloseWithinItsBudget) {
  const OptimizerResult r =
      Minimize(Bowl, 3, {0.9, 0.1, 0.2}, Settings("GN_DIRECT_L", "none", 300, 0), 0.0);
  ASSERT_EQ(r.phases.size(), 1u);
  EXPECT_EQ(r.phases[0].calls, 300);
  EXPECT_LT(r.points[r.best].value.cost, 0.5 + 1e-3);
}

TEST(Minimize, TheStartIsKeptWhenNothingIsStrictlyBetter) {
  // A plateau: every point ties with the start, and ties keep the earlier point.
  const auto flat = [](const std::vector<double>&) { return PointValue{2.0, {}}; };
  const OptimizerResult r =
      Minimize(flat, 2, {0.25, 0.75}, Settings("GN_DIRECT_L", "LN_SBPLX", 20, 20), 0.0);
  EXPECT_EQ(r.best, 0u);
  EXPECT_GT(r.points.size(), 1u);
}

TEST(Minimize, NeverReturnsAPointWorseThanTheStart) {
  // The start is the optimum; the global search samples worse points all over the box.
  const OptimizerResult r =
      Minimize(Bowl, 3, kOptimum, Settings("GN_CRS2_LM", "LN_SBPLX", 50, 30), 0.0);
  EXPECT_EQ(r.best, 0u);
  for (const OptimizerPoint& p : r.points) EXPECT_GE(p.value.cost, r.points[0].value.cost);
}

TEST(Minimize, AStartOutsideTheBoxIsEvaluatedAsGiven) {
  // The default parameters need not satisfy tighter tune-file bounds: u = 1.4 is evaluated as
  // is, and the search runs inside the box.
  std::vector<std::vector<double>> asked;
  const auto f = [&](const std::vector<double>& u) {
    asked.push_back(u);
    return Bowl(u);
  };
  const OptimizerResult r =
      Minimize(f, 3, {1.4, 0.7, 0.55}, Settings("none", "LN_SBPLX", 0, 200), 0.0);
  EXPECT_EQ(asked.front(), (std::vector<double>{1.4, 0.7, 0.55}));
  for (std::size_t k = 1; k < asked.size(); ++k) {
    for (double x : asked[k]) {
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, 1.0);
    }
  }
  EXPECT_NEAR(r.points[r.best].u[0], 0.3, 2e-3);
}

TEST(Minimize, EachPointIsEvaluatedOnce) {
  std::set<std::vector<double>> seen;
  int calls = 0;
  const auto f = [&](const std::vector<double>& u) {
    ++calls;
    EXPECT_TRUE(seen.insert(u).second) << "evaluated twice";
    return Bowl(u);
  };
  const OptimizerResult r =
      Minimize(f, 3, {0.5, 0.5, 0.5}, Settings("GN_DIRECT_L", "LN_SBPLX", 40, 40), 0.0);
  EXPECT_EQ(calls, static_cast<int>(r.points.size()));
  int new_points = 1;  // the start
  for (const PhaseSummary& p : r.phases) new_points += p.new_points;
  EXPECT_EQ(new_points, calls);
}

TEST(Minimize, TheBudgetIsAPromise) {
  // CRS2 would evaluate its whole initial population even past maxeval.
  for (const char* global : {"GN_CRS2_LM", "GN_ISRES", "GN_ESCH", "GN_DIRECT_L"}) {
    const OptimizerResult r =
        Minimize(Bowl, 3, {0.5, 0.5, 0.5}, Settings(global, "none", 7, 0), 0.0);
    ASSERT_EQ(r.phases.size(), 1u) << global;
    EXPECT_LE(r.phases[0].calls, 7) << global;
    EXPECT_LE(r.points.size(), 8u) << global;
    EXPECT_EQ(r.phases[0].outcome, "MAXEVAL_REACHED") << global;
  }
}

std::vector<std::vector<double>> Points(const OptimizerResult& r) {
  std::vector<std::vector<double>> out;
  for (const OptimizerPoint& p : r.points) out.push_back(p.u);
  return out;
}

TEST(Minimize, TheSameSeedGivesTheSameEvaluations) {
  for (const char* global : {"GN_CRS2_LM", "GN_ISRES", "GN_DIRECT_L_RAND"}) {
    AlgorithmSettings s = Settings(global, "LN_PRAXIS", 40, 30);
    s.seed = 7;
    const OptimizerResult a = Minimize(Bowl, 3, {0.9, 0.1, 0.2}, s, 0.0);
    const OptimizerResult b = Minimize(Bowl, 3, {0.9, 0.1, 0.2}, s, 0.0);
    EXPECT_EQ(Points(a), Points(b)) << global;
    EXPECT_EQ(a.best, b.best) << global;
    s.seed = 8;
    const OptimizerResult c = Minimize(Bowl, 3, {0.9, 0.1, 0.2}, s, 0.0);
    EXPECT_NE(Points(a), Points(c)) << global << ": the seed should matter";
  }
}

// min (u0 - 0.8)^2 + (u1 - 0.8)^2 subject to u0 + u1 <= 1: the optimum is (0.5, 0.5).
PointValue ConstrainedBowl(const std::vector<double>& u) {
  const double f = (u[0] - 0.8) * (u[0] - 0.8) + (u[1] - 0.8) * (u[1] - 0.8);
  return {f, {u[0] + u[1] - 1.0}};
}

TEST(Minimize, CobylaTakesTheConstraintNatively) {
  const OptimizerResult r =
      Minimize(ConstrainedBowl, 2, {0.1, 0.2}, Settings("none", "LN_COBYLA", 0, 300), 1e2);
  ASSERT_EQ(r.phases.size(), 1u);
  EXPECT_TRUE(r.phases[0].native_constraints);
  const OptimizerPoint& best = r.points[r.best];
  EXPECT_TRUE(best.value.Feasible());
  EXPECT_NEAR(best.u[0], 0.5, 2e-3);
  EXPECT_NEAR(best.u[1], 0.5, 2e-3);
}

TEST(Minimize, OtherAlgorithmsSeeThePenalty) {
  // The penalty is exact (l1) once it exceeds the Lagrange multiplier, 0.6 here.
  const OptimizerResult r =
      Minimize(ConstrainedBowl, 2, {0.1, 0.2}, Settings("GN_DIRECT_L", "LN_SBPLX", 100, 300), 1e2);
  for (const PhaseSummary& p : r.phases) EXPECT_FALSE(p.native_constraints);
  const OptimizerPoint& best = r.points[r.best];
  EXPECT_TRUE(best.value.Feasible());
  EXPECT_NEAR(best.u[0] + best.u[1], 1.0, 1e-2);
  EXPECT_NEAR(best.u[0], 0.5, 3e-2);
}

TEST(Minimize, AFeasiblePointBeatsAnInfeasibleOneOfLowerCost) {
  EXPECT_TRUE(Better({5.0, {-0.1}}, {1.0, {0.01}}));
  EXPECT_FALSE(Better({1.0, {0.01}}, {5.0, {-0.1}}));
  EXPECT_TRUE(Better({5.0, {0.1}}, {1.0, {0.2}}));  // the smaller violation
  EXPECT_FALSE(Better({1.0, {}}, {1.0, {}}));       // ties keep the earlier point
}

TEST(Minimize, RethrowsWhatTheObjectiveThrows) {
  int calls = 0;
  const auto f = [&](const std::vector<double>& u) {
    if (++calls == 5) throw std::out_of_range("simulated failure of the evaluator");
    return Bowl(u);
  };
  EXPECT_THROW(Minimize(f, 3, {0.5, 0.5, 0.5}, Settings("GN_DIRECT_L", "LN_SBPLX", 20, 20), 0.0),
               std::out_of_range);
}

TEST(Minimize, RefusesBadArguments) {
  const AlgorithmSettings ok = Settings("GN_DIRECT_L", "LN_SBPLX", 5, 5);
  EXPECT_THROW(Minimize(Bowl, 3, {0.5, 0.5, 0.5}, Settings("GN_NOPE", "LN_SBPLX", 5, 5), 0.0),
               std::invalid_argument);
  EXPECT_THROW(Minimize(Bowl, 3, {0.5, 0.5, 0.5}, Settings("LN_SBPLX", "LN_SBPLX", 5, 5), 0.0),
               std::invalid_argument);
  EXPECT_THROW(Minimize(Bowl, 3, {0.5, 0.5}, ok, 0.0), std::invalid_argument);
  EXPECT_THROW(Minimize(Bowl, 0, {}, ok, 0.0), std::invalid_argument);
  const auto nan = [](const std::vector<double>&) { return PointValue{std::nan(""), {}}; };
  EXPECT_THROW(Minimize(nan, 1, {0.5}, ok, 0.0), std::invalid_argument);
}

TEST(Minimize, NamesEveryAlgorithmTheDesignAsksFor) {
  for (const char* name : {"GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES"}) {
    EXPECT_NE(std::find(GlobalAlgorithms().begin(), GlobalAlgorithms().end(), name),
              GlobalAlgorithms().end())
        << name;
  }
  for (const char* name : {"LN_SBPLX", "LN_BOBYQA", "LN_COBYLA", "LN_NELDERMEAD"}) {
    EXPECT_NE(std::find(LocalAlgorithms().begin(), LocalAlgorithms().end(), name),
              LocalAlgorithms().end())
        << name;
  }
  EXPECT_TRUE(HandlesConstraints("LN_COBYLA"));
  EXPECT_TRUE(HandlesConstraints("GN_ISRES"));
  EXPECT_FALSE(HandlesConstraints("LN_SBPLX"));
}

}  // namespace
}  // namespace optimizer_test
}  // namespace uvms::tuning
