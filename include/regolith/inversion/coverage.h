// Simulation-based calibration of the grid posterior: draw the truth from the prior, simulate a
// noisy observation with the forward model, invert, and count how often the 68 % and 95 %
// intervals cover the truth (docs/inversion.md, "Calibration"). `regolith sbc` runs the full
// count; tests/inversion/calibration_test.cpp a CI-sized one.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "regolith/inversion/grid_posterior.h"

namespace regolith::inversion {

// The paper's 1 kg, 10 cm sphere; the known property at 1400 kg/m^3 or 30 deg; observation
// sigmas 5 % of the mid-prior prediction, fixed per setting as an instrument's are.
struct CoverageSetting {
  Target target = Target::friction_angle;
  double gravity_mps2 = 9.81;
  double froude = 3.0;
  bool with_duration = false;
  double velocity_rel_sigma = 0.0;   // 0: speed known exactly; else a marginalized nuisance
};

struct CoverageResult {
  CoverageSetting setting;
  int draws = 0;
  int in68 = 0, in95 = 0;
  int inconsistent = 0;   // false observations_inconsistent flags
  double coverage68() const { return draws ? double(in68) / draws : 0.0; }
  double coverage95() const { return draws ? double(in95) / draws : 0.0; }
};

// Deterministic for a seed whatever the thread count: the draws are made in order first.
// `on_draw`, when set, is called once per finished draw, from the worker threads (it must be
// thread-safe).
CoverageResult coverage_check(const CoverageSetting& s, int draws, std::uint64_t seed,
                              int threads = 1, const std::function<void()>& on_draw = {});

// The settings of the documented table: friction angle at Fr 0.5, 3, 10 and g 9.81 and 0.006,
// depth alone and with duration; bulk density from depth; and a 5 % speed nuisance.
std::vector<CoverageSetting> standard_coverage_settings();

std::string describe(const CoverageSetting& s);

}  // namespace regolith::inversion
