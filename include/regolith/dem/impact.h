// One impact on a prepared bed: the projectile released at first contact with speed v_c, its
// trajectory sampled at 10 kHz in the trace v1 format (docs/cli.md), stopped by the paper's
// criterion (v* = v / sqrt(g D) < 1e-2 after the speed peak) or a time cap.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "regolith/dem/bed.h"

namespace regolith::dem {

struct ImpactOptions {
  double velocity_mps = 1.0;         // v_c, downward, at first contact
  std::uint64_t seed = 1;            // impact point within two bead diameters of the axis
  double sample_rate_hz = 1e4;
  double vstar_stop = 1e-2;          // paper Appendix B
  double time_cap_s = 0.0;           // simulated; 0: 10 sqrt(D/g) or 3x the predicted duration, the longer
  int threads = 0;
  std::size_t parallel_min_beads = 2000;   // SimulationOptions: smaller loops run on one thread
  std::function<void(double t_s, double cap_s, double z_m, double v_mps)> progress;
  const std::atomic<bool>* interrupt = nullptr;

  std::string check() const;   // "" when valid, else a line naming the field
};

// TraceRow (t, z, v, a): bed.h, since a checkpoint carries the rows so far.

// z_stop, t_stop and a_peak of a trace by the v* criterion (DESIGN.md t_stop_vstar): t_stop is the
// first sample after the speed peak with |v| / sqrt(g D) < vstar, z_stop the depth there; a_peak
// the largest deceleration (max of -a, positive). `stopped` is false when no sample qualifies
// (then z_stop and t_stop are the last sample's).
struct TraceSummary {
  double z_stop_m = 0.0, t_stop_s = 0.0, a_peak_mps2 = 0.0;
  bool stopped = false;
};
TraceSummary summarize_trace(const std::vector<TraceRow>& trace, double gravity_mps2,
                             double diameter_m, double vstar = 1e-2);

struct ImpactResult {
  std::vector<TraceRow> trace;
  TraceSummary summary;
  ImpactStatus status = ImpactStatus::time_cap;
  double velocity_mps = 0.0, froude = 0.0;
  double gravity_mps2 = 0.0, diameter_m = 0.0, mass_kg = 0.0;
  double impact_x_m = 0.0, impact_y_m = 0.0;   // impact point
  double first_contact_z_m = 0.0;     // projectile bottom at first contact, height above the floor
  double surface_mean_m = 0.0;        // the bed's mean surface height (reference: first contact)
  double time_step_s = 0.0, time_cap_s = 0.0;
  std::size_t particles = 0;          // beads + projectile
  std::int64_t steps = 0;
  double wall_s = 0.0, particle_steps_per_s = 0.0;
  // The embedded engine's state at the end (beads with their velocities, projectile, clock,
  // contact springs, forces and the impact's progress), which serialize_checkpoint writes and
  // resume_impact continues; none from LIGGGHTS (its run cannot be resumed by this engine).
  std::optional<ImpactCheckpoint> checkpoint;
};

// The impact's set-up: the impact point drawn (seeded) within two bead diameters of the axis, the
// projectile's centre at first contact moving straight down, the time step, time cap and
// sampling. run_impact starts from it, and so does a LIGGGHTS deck: both engines start from the
// same state, to the bit.
struct ImpactSetup {
  double impact_x_m = 0.0, impact_y_m = 0.0;
  double centre_z_m = 0.0;             // projectile centre at first contact
  double velocity_mps = 0.0, gravity_mps2 = 0.0;
  double time_step_s = 0.0, time_cap_s = 0.0, sample_rate_hz = 1e4, vstar_stop = 1e-2;
  std::int64_t steps_per_sample = 1;
};
ImpactSetup impact_setup(const Bed& bed, const ImpactOptions& opt);

ImpactResult run_impact(const Bed& bed, const ImpactOptions& opt);

// Continues an impact from its checkpoint (ImpactResult::checkpoint, or a checkpoint file read
// back by parse_checkpoint): result, trace (every row from t = 0) and checkpoint are bitwise those of the run that was
// never interrupted. Velocity, seed, sample rate, v* and time cap are the checkpoint's; of `opt`
// only threads, parallel_min_beads, progress and interrupt are used (the thread count does not
// change the bits). wall_s sums the segments. A checkpoint of a finished impact gives that result
// without stepping. Throws std::invalid_argument on an inconsistent checkpoint (a time step that
// is not the scene's for its speed, no trace rows).
ImpactResult resume_impact(const ImpactCheckpoint& checkpoint, const ImpactOptions& opt);

// The trace v1 text (docs/cli.md): "# regolith trace v1", metadata lines, "t,z,v,a", rows.
std::string trace_csv(const ImpactResult& r);
// The same with another `# source = ...` line (another engine's run).
std::string trace_csv(const ImpactResult& r, const std::string& source);

}  // namespace regolith::dem
