#pragma once
// Sine and cosine of a fixed-size block of doubles in arithmetic only (no branch, no table, no
// call), so that Eigen evaluates them in SIMD packets: the wave field sums hundreds of sinusoids
// per call, where glibc's scalar sincos was 60 % of a trial's time.
//
// Range reduction (Cody and Waite 1980, Software Manual for the Elementary Functions; the split
// of pi/2 as in fdlibm's e_rem_pio2.c):
//   q = round(x 2/pi),   r = ((x - q P1) - q P2) - q P3,   |r| <= pi/4,
// with P1 + P2 + P3 = pi/2 to 1e-37, P1 and P2 of 33 significant bits, so that q P1 and q P2 are
// exact for |q| < 2^20, i.e. |x| < 1.6e6 rad. round() is the add-and-subtract of 1.5 2^52,
// exact for |y| < 2^51 in round-to-nearest (no -ffast-math: the compiler may not reassociate).
// Kernels on |r| <= pi/4 (Moshier 1989, Methods and Programs for Mathematical Functions; Cephes
// sin.c coefficients), z = r^2:
//   sin r = r + r z S(z),   cos r = 1 - z/2 + z^2 C(z),   S, C polynomials of degree 5.
// Quadrant j = q mod 4 = q - 4 floor(q/4), with h = floor(j/2) and o = j mod 2 (all exact in
// doubles, floor(y) of an integer multiple of 1/4 as round(y - 3/8)):
//   sin x = (1 - 2h) (o ? cos r : sin r),   cos x = (1 - 2h)(1 - 2o) (o ? sin r : cos r),
// the selection by multiplying with o and 1 - o (exact: 0 or 1).
// Accuracy, measured against glibc over 10^6 arguments (tests/plant/vector_math_test.cc): at most
// 2^-52 absolute (1 ulp of 1) for |x| <= 1e5 rad.

#include <Eigen/Core>

namespace uvms {

/// sin(x) and cos(x) of every element; see the file comment for the method and its accuracy.
template <int N>
void BlockSinCos(const Eigen::Array<double, N, 1>& x, Eigen::Array<double, N, 1>* sin_x,
                 Eigen::Array<double, N, 1>* cos_x) {
  using Block = Eigen::Array<double, N, 1>;
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kP1 = 0x1.921fb544p+0;        // pi/2, first 33 bits
  constexpr double kP2 = 0x1.0b4611a6p-34;       // the next 33
  constexpr double kP3 = 0x1.3198a2e037073p-69;  // the rest, rounded
  constexpr double kRound = 6755399441055744.0;  // 1.5 2^52
  constexpr double kS[6] = {1.58962301576546568060E-10, -2.50507477628578072866E-8,
                            2.75573136213857245213E-6,  -1.98412698295895385996E-4,
                            8.33333333332211858878E-3,  -1.66666666666666307295E-1};
  constexpr double kC[6] = {-1.13585365213876817300E-11, 2.08757008419747316778E-9,
                            -2.75573141792967388112E-7,  2.48015872888517045348E-5,
                            -1.38888888888730564116E-3,  4.16666666666665929218E-2};
  const Block q = (x * kTwoOverPi + kRound) - kRound;
  const Block r = ((x - q * kP1) - q * kP2) - q * kP3;
  const Block z = r * r;
  Block s_poly = Block::Constant(kS[0]);
  Block c_poly = Block::Constant(kC[0]);
  for (int i = 1; i < 6; ++i) {
    s_poly = s_poly * z + kS[i];
    c_poly = c_poly * z + kC[i];
  }
  const Block sin_r = r + r * z * s_poly;
  const Block cos_r = (1.0 - 0.5 * z) + z * z * c_poly;
  const Block quarter = (q * 0.25 - 0.375 + kRound) - kRound;  // floor(q / 4)
  const Block j = q - 4.0 * quarter;                           // 0, 1, 2, 3
  const Block h = (j * 0.5 - 0.25 + kRound) - kRound;          // 0, 0, 1, 1
  const Block o = j - 2.0 * h;                                 // 0, 1, 0, 1
  const Block sign = 1.0 - 2.0 * h;
  *sin_x = sign * (sin_r * (1.0 - o) + cos_r * o);
  *cos_x = sign * (1.0 - 2.0 * o) * (cos_r * (1.0 - o) + sin_r * o);
}

}  // namespace uvms
