// The DEM's impact observables, measured by the telemetry layer: a run's trace v1 text (what
// `dem impact --trace` writes) is parsed and measured as `regolith telemetry FILE` does it, so that
// z_stop, t_stop and a_peak of `dem impact` and `dem sweep` are the numbers `regolith telemetry`
// prints for the written trace, to the digit. The composition lives here because dem and telemetry
// do not know each other (cli -> telemetry | dem).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "regolith/dem/impact.h"
#include "regolith/util/caveats.h"

namespace regolith::cli {

struct DemTraceMeasurement {
  // Empty where the telemetry layer reports none: z_stop and t_stop of a `truncated` trace (a run
  // that met its time cap still moving), all three when the trace could not be measured.
  std::optional<double> z_stop_m, t_stop_s, a_peak_mps2;
  // telemetry's flags (truncated, rebound, clipped) and messages, or `unmeasured` and why
  util::Caveats caveats;
  std::string extraction;              // the method, from the telemetry layer's own method strings
};

// The trace v1 text of a run: dem::trace_csv for the embedded engine, dem::liggghts_trace_csv for
// a LIGGGHTS run (its source line naming LIGGGHTS).
std::string dem_trace_text(const dem::ImpactResult& r, bool liggghts);

// Measures `trace_v1` (the text of dem_trace_text(r, ...)) with the telemetry layer's defaults for
// a trace v1 file: gravity and diameter from its metadata, Butterworth filter at 50.49 / t*,
// v* < 1e-2. A trace the telemetry layer rejects (fewer than 16 rows, too few samples over the
// collision) is reported with the flag "unmeasured" and the reason, never with invented numbers.
DemTraceMeasurement measure_dem_trace(const dem::ImpactResult& r, const std::string& trace_v1,
                                      const std::string& source);

}  // namespace regolith::cli
