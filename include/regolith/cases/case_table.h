// The mission-case table (paper Table 2 and beyond): for each case its Froude number, regime, and
// the depth and duration band the Eq. 12 closed forms give over the material's friction-angle
// range.
#pragma once

#include <string>
#include <vector>

#include "regolith/cases/case_file.h"
#include "regolith/model/parameters.h"
#include "regolith/model/prediction.h"

namespace regolith::cases {

struct CaseRow {
  std::string file, mission, event, target, material;
  double v_c_mps = 0.0;
  double gravity_mps2 = 0.0;
  double d_eff_m = 0.0;           // effective diameter D'
  double mass_kg = 0.0;
  double projectile_density_kgpm3 = 0.0;
  double bulk_density_kgpm3 = 0.0;
  double phi_lo_deg = 0.0, phi_hi_deg = 0.0;
  double froude = 0.0;
  // "I", "II" or "no_arrest" when the whole angle range agrees; otherwise the regimes met from the
  // lowest to the highest angle, joined by '-' (e.g. "no_arrest-II").
  std::string regime;
  // Band over the angle range; +infinity where some angle gives no arrest.
  double z_stop_lo_m = 0.0, z_stop_hi_m = 0.0;
  double t_stop_lo_s = 0.0, t_stop_hi_s = 0.0;
  // "tested" for Fr <= 10 (the range the paper tested the model in), "extrapolated" beyond.
  std::string validity;
  std::string method;             // always "closed" (Eq. 12 closed forms, physical path)
  bool has_assumption = false;    // some number of the case or its material is an assumption
  // The event is one the model does not describe (a rebound): the reason; the table gives no
  // band for it (the band fields keep what a granular surface would have done).
  std::string outside_model;
};

struct TableOptions {
  model::ScalingConstants constants;   // alpha, eta, z1' (default: paper Eq. 12)
  int angle_samples = 33;              // angles evaluated over [min, max], ends included
};

// Angles at which the band is taken: the ends of the range and evenly spaced points between
// (the depth falls monotonically with the angle, the duration need not). Throws CaseFileError
// naming the file and key when a number lies outside the model's accepted range
// (model/input_ranges.h), before anything is computed.
CaseRow evaluate_case(const MissionCase& c, const TableOptions& opt = {});

using model::kTestedFroudeMax;   // paper Sect. 4.2, Fig. 12
const char* validity_of(double froude);

}  // namespace regolith::cases
