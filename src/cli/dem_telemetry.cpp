#include "regolith/cli/dem_telemetry.h"

#include <stdexcept>

#include "regolith/dem/liggghts_run.h"
#include "regolith/telemetry/measure.h"
#include "regolith/telemetry/trace.h"

namespace regolith::cli {

std::string dem_trace_text(const dem::ImpactResult& r, bool liggghts) {
  return liggghts ? dem::liggghts_trace_csv(r) : dem::trace_csv(r);
}

DemTraceMeasurement measure_dem_trace(const dem::ImpactResult& r, const std::string& trace_v1,
                                      const std::string& source) {
  DemTraceMeasurement d;
  const std::string what = "regolith telemetry on the trace v1 rows (as for the --trace file)";
  try {
    // No read options: a trace v1 file states its columns, units, signal and sign itself.
    const telemetry::Trace tr = telemetry::parse_trace(trace_v1, source, {});
    // The metadata is written in shortest round-trip form: it reads back to the run's own values.
    if (!tr.own_format || tr.gravity_mps2 != r.gravity_mps2 || tr.diameter_m != r.diameter_m)
      throw std::logic_error("dem trace text of " + source + " does not carry the run's gravity and diameter");
    telemetry::MeasureOptions mo;   // the defaults of `regolith telemetry FILE`
    mo.gravity_mps2 = *tr.gravity_mps2;
    mo.diameter_m = *tr.diameter_m;
    const telemetry::Measurement m = telemetry::measure(tr, mo);
    d.z_stop_m = m.z_stop_m;
    d.t_stop_s = m.t_stop_s;
    d.a_peak_mps2 = m.a_peak_mps2;
    d.caveats = m.caveats;
    d.extraction = what + "; z_stop, t_stop: " + m.end_method + "; onset: " + m.onset_method +
                   "; a_peak: largest deceleration, " + m.filter_method;
  } catch (const telemetry::TraceError& e) {
    d.caveats = {};
    d.caveats.raise(util::Flag::unmeasured,
                    std::string("the telemetry layer rejects the trace: ") + e.what());
    d.extraction = what + "; not measured";
  }
  return d;
}

}  // namespace regolith::cli
