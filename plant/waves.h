#pragma once
// Linear (Airy) irregular waves from a JONSWAP spectrum with cos-2s directional spreading: the
// surface elevation and the orbital velocity and acceleration of the water, a FlowField added to
// the uniform current (plant/types.h). docs/waves.md derives every formula and gives the tests'
// numbers.
//
// Spectrum (DNV-RP-C205 (2010) Environmental conditions and environmental loads, sec. 3.5.5.1-2;
// Hasselmann et al. 1973), omega_p = 2 pi / T_p:
//   S_PM(w) = 5/16 H_s^2 omega_p^4 w^-5 exp(-5/4 (w/omega_p)^-4)
//   S_J(w)  = A_gamma S_PM(w) gamma^exp(-1/2 ((w - omega_p)/(sigma omega_p))^2)     [m^2 s/rad]
//   A_gamma = 1 - 0.287 ln(gamma),  sigma = 0.07 for w <= omega_p, 0.09 for w > omega_p.
// A_gamma is DNV's approximate normaliser: 4 sqrt(m0) of S_J differs from H_s by -0.11 % at
// gamma = 2, +0.12 % at 3.3 and -0.88 % at 7 (exact for gamma = 1).
//
// Spreading (cos-2s; Longuet-Higgins, Cartwright and Smith 1963, Observations of the directional
// spectrum of sea waves using the motions of a floating buoy), normalised to integrate to 1:
//   D(theta) = Gamma(s + 1) / (2 sqrt(pi) Gamma(s + 1/2)) cos^2s((theta - theta_0)/2),
//   |theta - theta_0| <= pi.  (DNV-RP-C205 sec. 3.5.8 writes the cos^n form instead; not used.)
//
// Discretisation: num_frequencies bins of equal width dw on [omega_min, omega_max], crossed with
// num_directions = D bins of equal width 2 pi / D on the circle centred on theta_0 (one bin:
// long-crested, all energy at theta_0). Component (i, j) has direction theta_j, the centre of its
// direction bin, and its own frequency, uniform in the central 80 % of sub-bin m_ij (width dw / D)
// of frequency bin i, where m_i. is a random permutation of 0 .. D - 1: no two components share a
// frequency (a point record never repeats), any two are at least 0.2 dw / D apart, so that a
// record of T >> 2 pi D / (0.2 dw) resolves every component (closer pairs would beat so slowly
// that their energies would not add over hours), and no direction sits systematically low or high
// in the bins:
//   a_ij = c sqrt(2 S_J(w_ij) dw W_j),   W_j = integral of D over direction bin j (normalised to
//   sum 1), and c scales the sum so that 4 sqrt(sum a^2 / 2) = H_s exactly (height_scale()).
// Without c the realised H_s of one field at the defaults (32 x 5) would scatter by about 1 %.
//
// Random draws, in this order and nothing else (the stream's contract): for each frequency bin i,
// D - 1 words shuffle its sub-bins (Fisher-Yates: for m = D - 1 down to 1, swap entries m and
// floor(u (m + 1)) of the identity, u = NextUniform()); then for each direction j, one word places
// the frequency in its sub-bin and one is the phase / (2 pi) (NextUniform). Bin i thus starts at
// word i (3 D - 1). The same stream gives a bitwise-identical field.
//
// Dispersion: w^2 = g k (deep water, water_depth_m = 0) or w^2 = g k tanh(k d), solved by Newton
// to 1e-15 relative from Eckart's (1952) approximation.
//
// Kinematics (Airy; DNV-RP-C205 sec. 3.2.2, Table 3-1), NED: z down, the depth below the mean
// surface zeta = z, chi = k_x x + k_y y - w t + phi with (k_x, k_y) = k (cos theta, sin theta):
//   eta   = a cos(chi)                                   elevation, positive UP [m]
//   u_h   = a w C(z) cos(chi) (cos theta, sin theta)    horizontal velocity [m/s]
//   w_D   = -a w S(z) sin(chi)                          vertical velocity, positive DOWN [m/s]
//   du_h/dt = a w^2 C(z) sin(chi) (cos theta, sin theta),  dw_D/dt = a w^2 S(z) cos(chi)
// with C = S = exp(-k z) in deep water, and C = cosh(k (d - z)) / sinh(k d),
// S = sinh(k (d - z)) / sinh(k d) in depth d, evaluated as exp(-k z) (1 +- exp(-2 k (d - z))) /
// (1 - exp(-2 k d)) so that nothing overflows. The field is summed over the components.
// Limits (stated, not modelled): linear theory only (no second-order or Stokes terms); above the
// mean surface (z < 0) the kinematics are those at z = 0 (no Wheeler stretching); below the
// seabed (z > d) those at z = d; the local acceleration only (FlowField).
//
// Cost: one sin/cos pair and one exp (two in finite depth) per component and call, evaluated in
// SIMD packets on blocks of 16 components (plant/vector_math.h for sin and cos, Eigen's exp; each
// within 1 ulp or so of glibc's). A component deeper than k z = 709 contributes 1e-308 of its
// amplitude instead of 0.

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "common/input_keys.h"
#include "plant/random.h"
#include "plant/types.h"

namespace uvms {

struct WaveParameters {
  bool enabled = false;               ///< off: the field has no components
  double significant_height_m = 0.5;  ///< H_s, in (0, 30] [m]
  double peak_period_s = 6.0;         ///< T_p, in (0, 40] [s]
  double peak_enhancement = 3.3;      ///< gamma, in [1, 7] (DNV-RP-C205 3.5.5) [-]
  double mean_direction_rad = 0.0;    ///< theta_0, where waves travel TO, north to east [rad]
  double spreading_exponent = 2.0;    ///< s of cos^2s((theta - theta_0)/2), in [0, 500] [-]
  double water_depth_m = 0.0;         ///< d; 0: deep water; else > 0 [m]
  int num_frequencies = 32;           ///< frequency bins, in [1, 4096] [-]
  int num_directions = 5;             ///< direction bins, in [1, 360]; 1: long-crested [-]
  double min_frequency_factor = 0.5;  ///< omega_min / omega_p, in (0, 1] [-]
  double max_frequency_factor = 4.0;  ///< omega_max / omega_p, in (min, 20] [-]
  bool operator==(const WaveParameters&) const = default;
};

/// The most components a field may have: num_frequencies * num_directions <= this [-].
inline constexpr int kMaxWaveComponents = 65536;

/// Writes every key, with its unit in the name.
void to_json(nlohmann::json& j, const WaveParameters& p);
/// ParseWaveParameters(j, "<json>", "").
void from_json(const nlohmann::json& j, WaveParameters& p);
/// The key table of a study's "waves" object, which ParseWaveParameters reads through
/// (common/input_keys.h).
InputObject WaveInputObject();
/// Reads the keys present (a missing key keeps its default); throws InputError naming the file,
/// the JSON path, the value and the bound for an unknown key, a wrong type or a value out of
/// bound.
WaveParameters ParseWaveParameters(const nlohmann::json& j, const std::string& source,
                                   const std::string& json_path);
/// The bounds of ParseWaveParameters for parameters built in code, with the same messages.
void ValidateWaveParameters(const WaveParameters& p, const std::string& source,
                            const std::string& json_path);

/// S_J(omega), the JONSWAP spectral density [m^2 s / rad] (DNV-RP-C205 sec. 3.5.5); 0 for
/// omega <= 0.
double JonswapSpectrum(double omega_rad_s, double significant_height_m, double peak_period_s,
                       double peak_enhancement);

/// D(theta - theta_0), the normalised cos-2s spreading function [1/rad]; 0 outside [-pi, pi].
double CosTwoSSpreading(double relative_direction_rad, double spreading_exponent);

/// The wave number k [rad/m] of omega [rad/s]: omega^2 = g k (water_depth_m = 0) or
/// omega^2 = g k tanh(k d) (Newton, to 1e-15 relative).
double WaveNumber(double omega_rad_s, double gravity_mps2, double water_depth_m);

class WaveField final : public FlowField {
 public:
  /// Draws the components from `stream` (normally the trial's RandomPurpose::kWaves stream).
  /// Throws InputError for parameters out of bound, std::invalid_argument for a gravity that is
  /// not finite and > 0.
  WaveField(const WaveParameters& p, double gravity_mps2, RandomStream stream);

  const WaveParameters& parameters() const { return parameters_; }
  double gravity_mps2() const { return gravity_mps2_; }
  int num_components() const { return static_cast<int>(components_.size()); }
  /// The width dw of a frequency bin [rad/s] (0 when disabled).
  double frequency_bin_width() const { return frequency_bin_width_; }
  /// c, the factor applied to every amplitude so that 4 sqrt(sum a^2 / 2) = H_s [-].
  double height_scale() const { return height_scale_; }

  /// Elevation eta(t, x, y) of the surface above z = 0, positive UP [m].
  double Elevation(double t, double x_m, double y_m) const;

  /// FlowField: the orbital velocity and local acceleration at p_E (NED), added to the outputs
  /// [m/s, m/s^2]. Above the mean surface (z < 0) the values at z = 0 (no Wheeler stretching);
  /// in finite depth, below the seabed the values at z = d.
  void AddAt(double t, const Vector3& p_E, Vector3* velocity_E,
             Vector3* acceleration_E) const override;

  /// One component: frequency [rad/s], wave number [rad/m], direction it travels to (north to
  /// east) [rad], amplitude [m], phase [rad].
  struct Component {
    double omega, k, direction, amplitude, phase;
    bool operator==(const Component&) const = default;
  };
  const std::vector<Component>& components() const { return components_; }

 private:
  // What AddAt needs per component, precomputed, one array per quantity (so that AddAt works on
  // blocks of kTermBlock components in SIMD packets), padded to a multiple of kTermBlock with
  // components of zero amplitude.
  static constexpr int kTermBlock = 16;
  enum TermRow : int {
    kKx,                 // k cos(theta) [rad/m]
    kKy,                 // k sin(theta) [rad/m]
    kOmega,              // [rad/s]
    kPhase,              // [rad]
    kK,                  // [rad/m]
    kTwoKDepth,          // 2 k d (finite depth only) [-]
    kDepthScale,         // 1 / (1 - exp(-2 k d)); 1 in deep water [-]
    kVelocityNorth,      // a w cos(theta) [m/s]
    kVelocityEast,       // a w sin(theta) [m/s]
    kVelocityDown,       // a w [m/s]
    kAccelerationNorth,  // a w^2 cos(theta) [m/s^2]
    kAccelerationEast,   // a w^2 sin(theta) [m/s^2]
    kAccelerationDown,   // a w^2 [m/s^2]
    kNumTermRows
  };
  const double* term(TermRow row) const { return terms_.data() + row * padded_components_; }

  WaveParameters parameters_;
  double gravity_mps2_ = 9.81;
  double frequency_bin_width_ = 0.0;
  double height_scale_ = 1.0;
  std::vector<Component> components_;
  int padded_components_ = 0;
  std::vector<double> terms_;  // kNumTermRows rows of padded_components_
};

}  // namespace uvms
