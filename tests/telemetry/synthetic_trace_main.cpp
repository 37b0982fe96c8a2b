// synthetic_trace OUT.csv [GRAVITY] [FROUDE] [FRICTION_DEG] [BULK_DENSITY] [SEED]
// Writes one synthetic accelerometer trace of the tests (synthetic_trace.h) as a foreign CSV:
// time in s, specific force in g on an up-pointing axis, 10 kHz, 1 % noise, 0.5 % bias, grain-
// scale force; the paper's 1 kg, 10 cm sphere. Prints the truth to stdout. Used by
// tools/telemetry-example.sh for docs/telemetry.md.
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "telemetry/synthetic_trace.h"

int main(int argc, char** argv) {
  using namespace regolith;
  if (argc < 2) {
    std::fprintf(stderr, "usage: synthetic_trace OUT.csv [GRAVITY] [FROUDE] [FRICTION_DEG] [BULK_DENSITY] [SEED]\n");
    return 2;
  }
  auto arg = [&](int i, double dflt) { return argc > i ? std::atof(argv[i]) : dflt; };
  telemetry::test::SyntheticSpec sp;
  sp.gravity_mps2 = arg(2, 9.81);
  sp.froude = arg(3, 3.0);
  const model::Projectile pr{1.0, 0.1, {}, {}};
  const model::Material mat{arg(4, 30.0) * 3.14159265358979323846 / 180.0, arg(5, 1190.0)};
  sp.drag = model::scaled(model::physical_drag(pr, mat, sp.gravity_mps2));
  sp.signal = telemetry::Signal::specific_force;
  sp.positive = telemetry::Positive::up;
  sp.seed = static_cast<unsigned>(arg(6, 42));
  const auto s = telemetry::test::synthesize(sp);
  std::ofstream(argv[1]) << s.csv(false, true);
  std::printf("truth: t_impact %.9g s, v_c %.9g m/s, z_stop %.9g m, t_stop_vstar %.9g s, a_peak %.6g m/s^2\n",
              s.t_impact_s, s.v_c_mps, s.z_stop_m, s.t_stop_vstar_s, s.a_peak_mps2);
  return 0;
}
