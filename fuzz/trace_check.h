// What a parsed trace promises (telemetry/trace.h): finite samples, strictly increasing time,
// the columns of one length, metadata finite and positive.
#pragma once

#include "fuzz_common.h"
#include "regolith/telemetry/trace.h"

namespace regolith::fuzz {

inline void check_trace(const telemetry::Trace& tr) {
  const std::size_t n = tr.t_s.size();
  if (n < 16 || tr.a_mps2.size() != n) finding("trace columns of unequal length or too short");
  require_finite(tr.t_s, "t_s");
  require_finite(tr.a_mps2, "a_mps2");
  require_finite(tr.z_m, "z_m");
  require_finite(tr.v_mps, "v_mps");
  require_finite(tr.lateral1_mps2, "lateral1_mps2");
  require_finite(tr.lateral2_mps2, "lateral2_mps2");
  for (std::size_t i = 1; i < n; ++i)
    if (!(tr.t_s[i] > tr.t_s[i - 1])) finding("time not strictly increasing");
  for (const auto* m : {&tr.gravity_mps2, &tr.diameter_m, &tr.mass_kg})
    if (*m && !(std::isfinite(**m) && **m > 0.0)) finding("metadata not finite and positive");
  if (tr.froude && !(std::isfinite(*tr.froude) && *tr.froude >= 0.0)) finding("froude out of range");
}

}  // namespace regolith::fuzz
