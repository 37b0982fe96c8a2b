// Durations of the Eq. 12 law in scaled time t sqrt(g/D) (MODEL-NOTES "Duration").
//
// Phase 1 (linear friction, 0 <= z <= min(Z1, z_stop)) is t = int dz / sqrt(u(z)), which has
// integrable 1/sqrt end singularities (at z_stop in regime I, at z = 0 when Fr = 0). A
// substitution at each end, x = (rho^2 - u0) / b with x the distance from that end and u0, b
// the value and slope of u there, removes them (and the near ones where u0 is small), and
// adaptive Gauss-Kronrod integrates what is left (tanh-sinh, made for such singularities, is the
// fallback: it takes about three times as long). The stretch next to the end of the branch is
// evaluated in the backward form of scaled_kinetics.h, where u has full relative precision as
// u -> 0. Phase 2 of regime II (constant friction) has the closed form
// t_2 = atan(v_1 sqrt(H/(F-1))) / sqrt(H (F-1)).
#pragma once

#include "regolith/model/parameters.h"

namespace regolith::model {

// First instant of v = 0. Infinity for no arrest.
double duration_scaled(const ScaledDrag& d, double froude);

// First instant after the speed peak where v / sqrt(g D) < vstar (paper Appendix B criterion,
// what telemetry and the DEM measure). When the peak speed itself is below vstar this is the
// instant of the peak. Infinity for no arrest.
double duration_vstar_scaled(const ScaledDrag& d, double froude, double vstar = 1e-2);

// Both at once, sharing the quadrature of the linear branch.
struct Durations {
  double t_stop = 0.0;
  double t_vstar = 0.0;
};
Durations durations_scaled(const ScaledDrag& d, double froude, double vstar = 1e-2);

}  // namespace regolith::model
