#pragma once
// SUNDIALS CVODE (Hindmarsh et al. 2005, ACM TOMS 31(3); SUNDIALS 6.x or 7.x) on the plant ODE of
// integrators/plant_ode.h: variable-order, variable-step Adams-Moulton (orders 1-12) or BDF
// (orders 1-5) with the local error test
//   || e_n ||_WRMS <= 1,   w_i = 1 / (rtol |x_i| + atol).
// The corrector is a fixed-point iteration or Newton with a dense linear solver and the
// structured difference Jacobian PlantOde::Jacobian (or CVODE's own difference quotient).
//
// The input is held over a sample and jumps at its end; ZohStrategy chooses whether CVODE is
// re-initialised at every sample or integrates through with a stop time. In both cases the stop
// time is t1, so CVODE never steps past a sample with the old input.
//
// Re-initialised, each sample restarts at order 1. The first sample of a trial takes CVODE's own
// initial step estimate (cvHin, 2 to 4 f evaluations); every later one starts with
//   h_0(k+1) = h_1(k),  the first step accepted in sample k (CVodeSetInitStep),
// taken alone in CV_ONE_STEP mode so that CVodeGetLastStep reads it. h_0 never grows, so a sample
// never retries a step that an earlier one had to reject; after the first step CVODE may grow h
// by up to 10^4 (its ETAMX1), so a small first step costs about one step. On the paper's trial
// this cuts the f evaluations at rtol 1e-9 from 240,414 to about 157,000 and the error of the
// tracking RMS about fourfold (docs/integrators.md section 4). Reset() returns to cvHin, so a
// trial's solution does not depend on the trials before it.
//
// Every SUNDIALS object is owned by a unique_ptr with its destroy function; every return code is
// checked (construction throws std::runtime_error naming the call and the flag; Advance reports
// failures in its result). CVODE's error messages go to an error handler of ours, not to stderr
// (CVodeSetErrHandlerFn in SUNDIALS 6, SUNContext_PushErrHandler in SUNDIALS 7). The C callbacks
// never let an exception out: a non-finite state or derivative is a recoverable failure (> 0,
// CVODE retries with a smaller step), an exception unrecoverable (< 0).

#include <memory>
#include <string>

#include "integrators/plant_integrator.h"

namespace uvms {

class CvodeIntegrator final : public PlantIntegrator {
 public:
  /// Throws InputError for options out of bound, std::runtime_error if SUNDIALS fails to set up.
  CvodeIntegrator(const UvmsModel& model, const OceanCurrent* current, const CvodeOptions& options,
                  const Actuators* actuators = nullptr, const FlowField* waves = nullptr);
  ~CvodeIntegrator() override;

  const CvodeOptions& options() const { return options_; }
  std::string name() const override;

  struct Impl;  // SUNDIALS objects and the C callbacks' context, kept out of this header

 private:
  void DoReset(double t0, const StateVector& x0) override;
  AdvanceResult DoAdvance(double t0, double t1, const HeldInput& input, StateVector* x) override;

  CvodeOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uvms
