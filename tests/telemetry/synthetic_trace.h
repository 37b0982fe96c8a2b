// The tests' view of the library's trace synthesizer (regolith/model/synthetic_trace.h): the
// sensor's signal and sign in the telemetry layer's terms, and the trace as a foreign CSV.
#pragma once

#include <charconv>
#include <string>

#include "regolith/model/synthetic_trace.h"
#include "regolith/telemetry/measure.h"
#include "regolith/telemetry/trace.h"

namespace regolith::telemetry::test {

struct SyntheticSpec : model::SyntheticTraceSpec {
  Signal signal = Signal::kinematic;
  Positive positive = Positive::down;
};

struct Synthetic : model::SyntheticTrace {
  // The trace as a foreign CSV with a header (time in s or ms, acceleration in m/s^2 or g).
  std::string csv(bool ms = false, bool in_g = false) const {
    std::string s = three_axes ? "time,ax,ay,az\n" : "time,acc\n";
    char buf[64];
    auto put = [&](double x) {
      const auto r = std::to_chars(buf, buf + sizeof buf, x);
      s.append(buf, r.ptr);
    };
    const double ts = ms ? 1e3 : 1.0, as = in_g ? 1.0 / kStandardGravity : 1.0;
    for (std::size_t i = 0; i < t_s.size(); ++i) {
      put(t_s[i] * ts);
      if (three_axes) {
        s += ',';
        put(lateral1[i] * as);
        s += ',';
        put(lateral2[i] * as);
      }
      s += ',';
      put(column[i] * as);
      s += '\n';
    }
    return s;
  }
};

inline Synthetic synthesize(const SyntheticSpec& sp) {
  model::SyntheticTraceSpec m = sp;
  m.specific_force = sp.signal == Signal::specific_force;
  m.positive_up = sp.positive == Positive::up;
  Synthetic out;
  static_cast<model::SyntheticTrace&>(out) = model::synthesize_trace(m);
  return out;
}

// How the tests read a synthetic trace's CSV: a foreign file of time (s) and the column in m/s^2,
// with the spec's signal and sign; and the measurement options for its scene.
inline ReadOptions foreign(const SyntheticSpec& sp) {
  ReadOptions o;
  o.columns = {"time", "acc"};
  o.time_scale_s = 1.0;
  o.accel_scale_mps2 = 1.0;
  o.signal = sp.signal;
  o.positive = sp.positive;
  o.gravity_mps2 = sp.gravity_mps2;
  return o;
}

inline MeasureOptions options(const SyntheticSpec& sp) {
  MeasureOptions o;
  o.gravity_mps2 = sp.gravity_mps2;
  o.diameter_m = sp.diameter_m;
  return o;
}

}  // namespace regolith::telemetry::test
