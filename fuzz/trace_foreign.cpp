// `regolith telemetry TRACE.csv --columns ...` on a foreign CSV. The first byte picks one of the
// representative flag sets (one axis or three, each axis or the norm, kinematic or specific
// force, up or down, s or ms, m/s^2 or g); the rest is the file.
#include "trace_check.h"

namespace {

regolith::telemetry::ReadOptions options_from(std::uint8_t b) {
  using namespace regolith::telemetry;
  ReadOptions o;
  const bool three = b & 1;
  if (three) {
    o.columns = {"time", "ax", "ay", "az"};
    static const Axis axes[] = {Axis::x, Axis::y, Axis::z, Axis::norm};
    o.axis = axes[(b >> 1) & 3];
  } else {
    o.columns = {"time", "acc"};
  }
  o.signal = (b & 8) ? Signal::specific_force : Signal::kinematic;
  o.positive = (b & 16) || o.axis == Axis::norm ? Positive::up : Positive::down;
  o.time_scale_s = (b & 32) ? 1e-3 : 1.0;
  o.accel_scale_mps2 = (b & 64) ? kStandardGravity : 1.0;
  if (b & 128 || o.signal == Signal::specific_force) o.gravity_mps2 = 1.62;
  return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace regolith;
  if (size == 0) return 0;
  try {
    const telemetry::Trace tr = telemetry::parse_trace(
        fuzz::text_of(data + 1, size - 1), "fuzz.csv", options_from(data[0]));
    fuzz::check_trace(tr);
  } catch (const telemetry::TraceError&) {
  }
  return 0;
}
