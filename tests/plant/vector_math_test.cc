// BlockSinCos (plant/vector_math.h) against glibc's sin and cos.
#include "plant/vector_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace uvms {
namespace vector_math_test {
namespace {

using Block = Eigen::Array<double, 16, 1>;

// The largest |BlockSinCos - glibc| over `blocks` blocks of arguments uniform in [-range, range].
double MaxError(double range, int blocks, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(-range, range);
  double worst = 0.0;
  Block x, s, c;
  for (int b = 0; b < blocks; ++b) {
    for (int i = 0; i < Block::SizeAtCompileTime; ++i) x[i] = uniform(rng);
    BlockSinCos(x, &s, &c);
    for (int i = 0; i < Block::SizeAtCompileTime; ++i) {
      worst = std::max({worst, std::abs(s[i] - std::sin(x[i])), std::abs(c[i] - std::cos(x[i]))});
    }
  }
  return worst;
}

// 10^6 arguments in each of three ranges: the kernel's own (|x| <= pi/4), a few turns, and the
// phases of a long record (omega t up to 1e5 rad). Every value within 2^-52 (one ulp of 1).
TEST(BlockSinCosTest, MatchesGlibcToOneUlpOfOne) {
  std::mt19937_64 rng(1301);
  const double ulp_of_one = std::numeric_limits<double>::epsilon();
  for (const double range : {0.785, 10.0, 1e5}) {
    EXPECT_LE(MaxError(range, 62500, rng), ulp_of_one) << "range " << range;
  }
}

// The quadrant boundaries, where the selection switches kernels: exact at 0, and sin and cos of
// multiples of pi/2 to rounding of the argument.
TEST(BlockSinCosTest, QuadrantsAndSigns) {
  Block x, s, c;
  for (int i = 0; i < 16; ++i) x[i] = (i - 8) * 0.5 * std::numbers::pi;
  BlockSinCos(x, &s, &c);
  for (int i = 0; i < 16; ++i) {
    EXPECT_NEAR(s[i], std::sin(x[i]), 1e-15) << x[i];
    EXPECT_NEAR(c[i], std::cos(x[i]), 1e-15) << x[i];
  }
  x.setZero();
  BlockSinCos(x, &s, &c);
  EXPECT_EQ(s[0], 0.0);
  EXPECT_EQ(c[0], 1.0);
  x.setConstant(-0.3);
  BlockSinCos(x, &s, &c);
  EXPECT_NEAR(s[3], std::sin(-0.3), 1e-16);
  EXPECT_GT(c[3], 0.0);
}

}  // namespace
}  // namespace vector_math_test
}  // namespace uvms
