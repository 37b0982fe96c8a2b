// A forward prediction of one impact, in SI units, by the cheapest method that is exact for the
// question: the closed forms for the Eq. 12 law, the adaptive ODE for time histories and for the
// other drag laws. Every result says which method made it.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "regolith/integrate/trajectory.h"
#include "regolith/model/drag_law.h"
#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/parameters.h"
#include "regolith/util/caveats.h"

namespace regolith::model {

enum class Method { automatic, closed, ode };

// Where the rows of a sampled trajectory lie in time. `linear`: evenly over the whole run (the
// default; right for a run that stops). `log`: t = 0, then geometrically from a first instant
// small enough to resolve the contact (1e-3 of the contact time D / v_c and 1e-6 of the run) to
// the end, so that a no-arrest run to 1000 D still shows its first milliseconds.
enum class SampleSpacing { linear, log };

// The integrator could not finish a case (step cap, non-finite state): a limit of the numerical
// method at extreme inputs, not a physical outcome and not a bad input. The closed forms (method
// auto or closed) give Eq. 12's depth and duration wherever the inputs are accepted.
struct NumericalLimit : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PredictOptions {
  Method method = Method::automatic;
  integrate::Options ode;          // scaled units; defaults meet 1e-9 against the closed forms
  double vstar_threshold = 1e-2;   // end criterion of t_stop_vstar (paper Appendix B)
  double no_arrest_depth_limit = 1e3;   // [D] where an ODE run with no arrest is stopped
  SampleSpacing spacing = SampleSpacing::linear;   // rows of trajectory_eq12 / trajectory_law

  std::string check() const;   // "" when valid, else a line naming the field (ode's too)
};

// The largest Froude number the model was tested at (paper Sect. 4.2, Fig. 12): beyond it every
// result is an extrapolation and says so (a warning; in an inversion the flag beyond_tested_froude).
constexpr double kTestedFroudeMax = 10.0;

// What the projectile does, the `regime` of every output: Eq. 12's regimes (I stops before z_1,
// II passes z_1, no_arrest never stops: f_o <= m g), and, for a Table 1 law without a saturation
// depth, arrest.
enum class PredictedRegime { I, II, no_arrest, arrest };
const char* regime_name(PredictedRegime r);   // "I", "II", "no_arrest", "arrest"

// Keys follow DESIGN.md. Quantities the physics leaves unbounded are +infinity (written inf in
// CSV, null in JSON); quantities a law does not define are empty optionals (null / empty cell).
struct Prediction {
  double froude = 0.0;
  PredictedRegime regime = PredictedRegime::I;
  double z_stop_m = 0.0;
  double t_stop_s = 0.0;
  double t_stop_vstar_s = 0.0;
  double z_stop_over_d = 0.0;
  double t_stop_scaled = 0.0;    // t_stop / sqrt(D / g)
  double a_peak_mps2 = 0.0;      // peak deceleration, positive
  double z_h_m = 0.0;            // friction = inertial drag
  // Eq. 9; empty for no_arrest (no Froude number gives an arrest, so there is no transition)
  // and for the Table 1 laws.
  std::optional<double> fr_transition;
  std::optional<double> f_o_N, h_kgpm, z_1_m;
  std::string method;            // "closed" or "ode"
  std::string law;               // "sunday2022" or a Table 1 law name
  std::string path;              // sunday2022: "physical" (alpha, eta, z1') or "fit" (f'_o, h', z'_1)
  util::Caveats caveats;         // warnings (a prediction raises no flag: its regime says it)
};

// Eq. 12 law. `auto` and `closed` use the closed forms; `ode` integrates the same law. The ODE
// throws NumericalLimit when it cannot finish.
Prediction predict_eq12(const Eq12Drag& d, double froude, const PredictOptions& opt = {});

// Any Table 1 law, by the ODE (method must not be `closed`).
Prediction predict_law(const DragLaw& law, const LawContext& ctx, double froude,
                       const PredictOptions& opt = {});

// A time history in SI units (t, z, v, a with z, v, a positive downward, a kinematic) with
// `samples` points spaced over the collision as PredictOptions::spacing says, from the ODE. For no
// arrest it runs to PredictOptions::no_arrest_depth_limit diameters. Throws NumericalLimit when the
// integrator cannot finish (step cap, step failure, non-finite state) rather than return a
// history cut short.
struct Trajectory {
  std::vector<integrate::Sample> samples;   // SI
  integrate::Termination status = integrate::Termination::stopped;
};
Trajectory trajectory_eq12(const Eq12Drag& d, double froude, int samples,
                           const PredictOptions& opt = {});
Trajectory trajectory_law(const DragLaw& law, const LawContext& ctx, double froude, int samples,
                          const PredictOptions& opt = {});

// Warnings for inputs outside the range the model was calibrated on (paper Sect. 3-4): Fr > 10,
// projectile density far from the tested sphere's, friction angle or bulk density far from
// glass beads'. Never errors.
std::vector<std::string> calibration_warnings(const Projectile& p, const std::optional<Material>& m,
                                              double froude);
// The densities calibration_warnings accepts silently [kg/m^3].
constexpr double kSolidDensityMin = 100.0, kSolidDensityMax = 23000.0;       // projectile
constexpr double kRegolithDensityMin = 300.0, kRegolithDensityMax = 3500.0;  // bulk
// Whether calibration_warnings has any, without building them (a column of cases asks first;
// | and not ||: no branch to mispredict where the answer varies from case to case).
inline bool beyond_calibration(const Projectile& p, const std::optional<Material>& m, double froude) {
  const double rho_p = p.density();
  const bool bulk = m && (m->bulk_density_kgpm3 < kRegolithDensityMin || m->bulk_density_kgpm3 > kRegolithDensityMax);
  return (froude > kTestedFroudeMax) | (rho_p < kSolidDensityMin) | (rho_p > kSolidDensityMax) | bulk;
}

}  // namespace regolith::model
