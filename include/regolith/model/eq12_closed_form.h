// Closed-form results of the Eq. 12 law (MODEL-NOTES "Closed forms"), in scaled units:
// lengths in D, times in sqrt(D/g), accelerations in g. Every function is total: a physical
// outcome such as no arrest is a value (infinity), never NaN.
#pragma once

#include <cstddef>

#include "regolith/model/parameters.h"

namespace regolith::model {

enum class Regime { I, II, no_arrest };
const char* regime_name(Regime r);   // "I", "II", "no_arrest"

// Regime I ends at Z1 or before; regime II passes Z1; no arrest when F <= 1 (f_o <= m g).
Regime regime_of(const ScaledDrag& d, double froude);

// Depth of arrest z_stop / D. Infinity for no_arrest.
double depth_scaled(const ScaledDrag& d, double froude);

// depth_scaled by lane arithmetic that runs several cases at once in vector registers: for
// columns of cases (F, H, Z1 of ScaledDrag and the Froude number) into z_over_d, and for one case.
// Both give the same double for a case, whatever the column around it and the processor, and
// agree with depth_scaled to 5e-15 relative (tests/model/eq12_depth_lanes_test.cpp). predict's
// z_stop is this one, so that a single case, a CLI batch and a NumPy array agree bit for bit.
double depth_scaled_lanes(const ScaledDrag& d, double froude);
void depth_scaled_lanes(const double* F, const double* H, const double* Z1, const double* froude,
                        double* z_over_d, std::size_t n);

// Regime I depth alone (caller guarantees regime I): Lambert W0 (paper Eq. 3 solved exactly),
// with a safeguarded Newton polish on the cancellation-free form where the Lambert form cancels.
double depth_regime1_scaled(const ScaledDrag& d, double froude);

// u = v^2 at z = Z1 from the forward form (>0: the projectile passes Z1).
double speed2_at_z1_scaled(const ScaledDrag& d, double froude);

// Transition Froude number (paper Eq. 9), from u(Z1) = 0 so that it needs no exp(2 H Z1):
//   Fr_t^2 = 2 Z1 (F phi2(x1) - phi1(x1)) e^{x1},  x1 = 2 H Z1.
// 0 when even Fr = 0 passes Z1 (negative bracket, or no arrest). Infinity only when Fr_t itself
// exceeds the double range (then log10_fr_transition_scaled still gives it).
double fr_transition(const ScaledDrag& d);
double log10_fr_transition(const ScaledDrag& d);

// Peak deceleration / g. In the linear branch d(z) = k z + H u - 1 obeys d' = k - 2 H d, so it
// moves monotonically toward k / (2H); past Z1 it decays. The maximum is at z = 0 or at the end
// of the linear branch.
double peak_deceleration_scaled(const ScaledDrag& d, double froude);

// Depth z_h / D where friction f(z) first equals the inertial drag h v^2 (paper Fig. 5-6).
// 0 at Fr = 0; infinity when inertial drag dominates for ever (some no-arrest cases).
double inertial_crossover_depth_scaled(const ScaledDrag& d, double froude);

// Depth where the speed peaks (0 when the projectile decelerates from the first contact).
double speed_peak_depth_scaled(const ScaledDrag& d, double froude);

// Corrected paper Eq. 5: Z1 from the sinkage at rest Zo = z_stop(Fr = 0) / D.
double z1_from_sinkage_scaled(double F, double H, double Zo);

}  // namespace regolith::model
