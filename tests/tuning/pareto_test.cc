// ParetoFront(): the non-dominated points of (x, y), both minimised, as the tuning's report
// draws its front of tracking error against chattering.

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "common/numbers.h"
#include "studies/tuning/report.h"

namespace uvms::tuning {
namespace pareto_test {
namespace {

using Points = std::vector<std::pair<double, double>>;
using Indices = std::vector<std::size_t>;
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(ParetoFront, DominatedPointsAreRemoved) {
  // (2, 3) is beaten by (2, 2) on y alone, (3, 3) by every point of the front.
  const Points points = {{1, 3}, {2, 3}, {2, 2}, {3, 3}, {3, 1}};
  EXPECT_EQ(ParetoFront(points), (Indices{0, 2, 4}));
}

TEST(ParetoFront, SortedAlongXWhateverTheInputOrder) {
  const Points points = {{3, 1}, {1, 3}, {2, 2}};
  EXPECT_EQ(ParetoFront(points), (Indices{1, 2, 0}));
}

TEST(ParetoFront, OfEqualPointsTheFirstIsKept) {
  EXPECT_EQ(ParetoFront({{1, 1}, {1, 1}, {1, 1}}), (Indices{0}));
  EXPECT_EQ(ParetoFront({{2, 1}, {1, 2}, {2, 1}}), (Indices{1, 0}));
}

TEST(ParetoFront, ATieOnOneAxisIsDecidedByTheOther) {
  // Equal x: the lower y dominates; equal y: the lower x dominates.
  EXPECT_EQ(ParetoFront({{1, 2}, {1, 1}}), (Indices{1}));
  EXPECT_EQ(ParetoFront({{2, 1}, {1, 1}}), (Indices{1}));
}

TEST(ParetoFront, NonFiniteCostsAreNeverOnTheFrontAndDominateNothing) {
  // A failed evaluation's means are NaN: (NaN, 0) would otherwise beat everything on y.
  EXPECT_EQ(ParetoFront({{kNaN, 0}, {1, 1}, {0, kNaN}, {kNaN, kNaN}}), (Indices{1}));
  EXPECT_EQ(ParetoFront({{kInf, 0}, {2, 2}}), (Indices{1}));
  EXPECT_EQ(ParetoFront({{kNaN, kNaN}}), (Indices{}));
  EXPECT_EQ(ParetoFront({}), (Indices{}));
}

TEST(ParetoFront, AKnownFront) {
  // y = 1 / x for x = 1..6 is the front; every point above it, shifted up or right, is not.
  Points points;
  Indices front;
  for (int k = 6; k >= 1; --k) {
    const double x = k;
    points.emplace_back(x + 0.25, 1.0 / x);  // right of the front
    points.emplace_back(x, 1.0 / x + 0.1);   // above it
    points.emplace_back(x, 1.0 / x);         // on it
  }
  for (std::size_t i = points.size(); i-- > 0;) {
    if (i % 3 == 2) front.push_back(i);  // x = 1..6 ascending
  }
  EXPECT_EQ(ParetoFront(points), front);
  const Indices found = ParetoFront(points);
  for (std::size_t k = 1; k < found.size(); ++k) {
    EXPECT_LT(points[found[k - 1]].first, points[found[k]].first);
    EXPECT_GT(points[found[k - 1]].second, points[found[k]].second);
  }
}

}  // namespace
}  // namespace pareto_test
}  // namespace uvms::tuning
