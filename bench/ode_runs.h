// The three integrations compared in bench_ode.cpp and work_precision.cpp: ours, a plain Odeint
// dopri5 + TOMS 748 loop, and fixed-step RK4, all on the Eq. 12 law in scaled units.
#pragma once

#include <limits>

#include "regolith/model/parameters.h"

namespace regolith_bench {

struct RunResult {
  double z_stop = std::numeric_limits<double>::quiet_NaN();
  double t_stop = std::numeric_limits<double>::quiet_NaN();
  long steps = 0;
};
RunResult run_ours(const regolith::model::ScaledDrag& d, double froude, double rtol, double atol);
RunResult run_plain_dopri5(const regolith::model::ScaledDrag& d, double froude, double rtol,
                           double atol);
RunResult run_rk4_fixed(const regolith::model::ScaledDrag& d, double froude, double dt);

}  // namespace regolith_bench
