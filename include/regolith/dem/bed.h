// Bed preparation (random insertion, settling at 1 g, relaxation to the target gravity in stages)
// and the versioned, checksummed bed file that every impact on the bed starts from.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "regolith/dem/scene.h"
#include "regolith/dem/simulation.h"

namespace regolith::dem {

struct PrepareCheckpoint;

struct PrepareOptions {
  double gravity_mps2 = 9.81;          // target gravity
  double settle_gravity_mps2 = 9.81;   // the bed is settled at 1 g first
  std::uint64_t seed = 1;
  // Settled when the mean bead kinetic energy falls below this fraction of m_bead g d_bead.
  double kinetic_threshold = 1e-4;
  // The same for the relaxation stages at lower gravity: stricter, because a bed left moving at
  // 1e-4 of m g d lets a projectile at 0.1 m/s^2 creep on at v* ~ 0.03 long after it has stopped
  // in a fully relaxed bed (docs/dem.md).
  double relax_kinetic_threshold = 1e-6;
  double stage_factor = 3.0;           // gravity falls by at most this factor per relaxation stage
  double max_settle_time_s = 5.0;      // simulated, per stage
  int threads = 0;
  std::function<void(const std::string& phase, double fraction)> progress;
  const std::atomic<bool>* interrupt = nullptr;
  // Called with the preparation's resumable state between two chunks of steps: once when the
  // interrupt is seen (the run then returns, interrupted), and every checkpoint_interval_s of
  // wall time (0: never), so that a preparation of hours loses at most that much to a crash.
  std::function<void(const PrepareCheckpoint&)> checkpoint;
  double checkpoint_interval_s = 0.0;

  std::string check() const;   // "" when valid, else a line naming the field
};

// Where the beads are inserted, in both engines: the cylinder less 0.6 of the largest bead's
// diameter, from 0.6 d_max above the floor, tall enough that the beads fill a fifth of it
// (random sequential insertion with overlap checks stalls above about 0.3; a loose, tall cloud
// that falls onto the floor packs to a glass-bead density, a lattice does not: docs/dem.md).
struct InsertionRegion {
  double radius_m = 0.0, z_lo_m = 0.0, z_hi_m = 0.0;
};
InsertionRegion insertion_region(const Scene& s);

// The beads of a scene, inserted at random without overlaps in the region above, at rest: radii
// uniform in d (1 +/- spread), positions uniform, seeded. Throws if a bead finds no place in 500
// tries (a region that dense is a defect of the region, not of the seed).
Beads insert_beads(const Scene& s, std::uint64_t seed);

// Bulk measures of a bed, over its inner part (away from walls, floor and surface).
struct BedMeasures {
  double surface_top_m = 0.0;     // highest bead top
  double surface_mean_m = 0.0;    // mean of the column tops (columns one bead wide)
  double packing_fraction = 0.0;  // bead volume fraction 2 d from the wall and floor, 2 d below the surface
  double mean_overlap_ratio = 0.0;
};
BedMeasures measure_bed(const Scene& s, const Beads& b);

// One sample of an impact's trace (impact.h).
struct TraceRow {
  double t, z, v, a;   // [s], [m], [m/s], [m/s^2]; z, v, a downward, z from first contact
};

// How an impact run ended (or stands, for a checkpoint).
enum class ImpactStatus {
  stopped,       // v* fell below its threshold after the speed peak: the paper's end
  time_cap,      // the time cap came first (still moving)
  interrupted,   // stopped on request (SIGINT): its checkpoint resumes it
  written,       // LIGGGHTS with write_only: the decks are written, nothing was run
};
const char* status_name(ImpactStatus s);   // "stopped", "time_cap", "interrupted", "written"
// The status of that name; none for any other text.
std::optional<ImpactStatus> status_named(std::string_view name);

// An impact's own state at a sample, beside the simulation's: what it was started with, where it
// stands, and its trace so far (impact.h, resume_impact).
struct ImpactProgress {
  double velocity_mps = 0.0;        // v_c
  std::uint64_t seed = 1;           // impact-point seed
  double sample_rate_hz = 1e4;
  double vstar_stop = 1e-2;
  double time_cap_s = 0.0;          // the cap in force (the default already resolved)
  double time_step_s = 0.0;
  double impact_x_m = 0.0, impact_y_m = 0.0;
  double release_z_m = 0.0;         // projectile centre height at first contact: the depth reference
  double v_peak_mps = 0.0;          // largest downward speed sampled so far
  double wall_s = 0.0;              // wall time spent so far, all segments
  ImpactStatus status = ImpactStatus::interrupted;   // or how the impact ended
  std::vector<TraceRow> trace;      // every sample from t = 0
};

// How one finished stage of a preparation ended: what says how far a bed that is not `settled`
// stands from its thresholds, stage by stage.
struct PrepareStage {
  double gravity_mps2 = 0.0;
  double simulated_s = 0.0;     // simulated time the stage ran
  double kinetic_ratio = 0.0;   // mean bead kinetic energy at its end / the stage's threshold
  bool at_cap = false;          // ended by the time cap (max_settle_time_s), not by the threshold
};

// A prepared bed: the scene, the gravity it was relaxed to and the beads at rest.
struct Bed {
  // Version 1: a prepared bed (before version 2, an impact checkpoint with the projectile only,
  // which still reads as the bed it holds). Version 2: an impact checkpoint that can be resumed
  // (ImpactCheckpoint). Versions 3 and 4 are 1 and 2 with the checksum's FNV-1a offset basis
  // corrected (bed_checksum). serialize_bed writes version 3, serialize_checkpoint version 4.
  // Version 5: a preparation checkpoint (PrepareCheckpoint).
  static constexpr int kBedVersion = 3;
  static constexpr int kCheckpointVersion = 4;
  static constexpr int kPrepareCheckpointVersion = 5;   // a bed being prepared (PrepareCheckpoint)
  Scene scene;
  double gravity_mps2 = 9.81;
  std::uint64_t seed = 1;
  Beads beads;
  BedMeasures measures;
  double settle_time_s = 0.0;      // simulated, all stages
  std::int64_t steps = 0;
  bool settled = true;             // every stage met the kinetic threshold within its time cap
  bool interrupted = false;
  std::string method;              // how it was made
  // Of the preparation that made it, not in the file: its wall time [s] and the runs it took
  // (1, plus one a resume). 0 and 1 for a bed read from a file or made by LIGGGHTS.
  double wall_s = 0.0;
  int segments = 1;
  // Its stages in order, also not in the file; empty for a bed read from a file or made by
  // LIGGGHTS, and without the stages a version 5 checkpoint written before it carried them
  // had finished.
  std::vector<PrepareStage> stages;
};

// Where a preparation stands between two chunks of steps, and the settings that fix its bits
// (PrepareOptions' physics): what a preparation checkpoint carries beside the beads and springs.
struct PrepareProgress {
  double settle_gravity_mps2 = 9.81;
  double kinetic_threshold = 1e-4, relax_kinetic_threshold = 1e-6;
  double stage_factor = 3.0;
  double max_settle_time_s = 5.0;
  int stage = 0;                 // the stage in progress, 0-based (0: settling at settle gravity)
  double stage_start_s = 0.0;    // simulated time at which it began
  double stage_min_s = 0.0;      // its minimum simulated duration
  bool settled = true;           // every stage before it met its threshold
  double wall_s = 0.0;           // wall time so far, all segments
  int segments = 1;              // runs so far, the one that wrote the checkpoint included
  std::vector<PrepareStage> done;   // the stages before `stage`, as they ended
};

// A preparation's resumable state: the bed as it stands (scene, target gravity, seed; beads with
// their velocities, the simulated time and steps so far), the contact springs and forces, and the
// progress. The stages are recomputed from the settings, as prepare_bed makes them.
struct PrepareCheckpoint {
  Bed bed;
  double time_s = 0.0;
  ContactState contacts;         // no projectile: its fields are zero
  PrepareProgress prepare;
};

// An impact's resumable state, beside the bed it runs on: the bed (its scene, gravity and
// measures, with the beads as they stand at the checkpoint, velocities kept), the projectile, the
// simulated clock, the contact springs and forces, and the impact's own progress and trace.
struct ImpactCheckpoint {
  Bed bed;
  Body projectile;
  double time_s = 0.0;             // simulated time of the checkpoint
  ContactState contacts;
  ImpactProgress impact;
};

// The simulation state a checkpoint holds (beads, projectile, clock, contacts).
SimulationState checkpoint_state(const ImpactCheckpoint& checkpoint);

// The gravity of each stage: the settling gravity, then towards the target by at most `factor`
// a stage. Throws std::invalid_argument unless both gravities are > 0, the factor > 1 and the
// stages at most 1000 (PrepareOptions::check).
std::vector<double> preparation_stages(double settle_gravity_mps2, double gravity_mps2, double factor);
// The least simulated time a relaxation stage at gravity g runs before its kinetic energy is
// tested: three grain free-fall times sqrt(d / g), so that a momentarily still bed is not taken
// as relaxed. A stage cap below it ends the stage untested.
double relaxation_stage_min_s(const Scene& s, double gravity_mps2);

Bed prepare_bed(const Scene& s, const PrepareOptions& opt);
// Continues a preparation from its checkpoint: the bed is bitwise the one of the run never
// interrupted (at any thread count). Of `opt`, only threads, progress, interrupt and checkpoint
// are used; the physics is the checkpoint's. wall_s and segments sum the runs. Throws
// std::invalid_argument on an inconsistent checkpoint (a stage out of range, springs on beads
// apart, settings out of range).
Bed resume_preparation(const PrepareCheckpoint& checkpoint, const PrepareOptions& opt);

// Text file: "# regolith dem bed v3", a checksum line (FNV-1a 64 of everything after it), key =
// value lines, then one bead a row. Version 4 (a resumable checkpoint) adds the impact's keys and,
// after the bead rows, sections of spring, force and trace rows (docs/dem.md "Impact"); a build
// that reads older versions only rejects it by its version line. parse_bed reads versions 1 to 5
// (LF or CRLF line ends), validates every row as any other input (numbers finite; the scene's
// sizes within the engine's range; bead radii within the scene's spread; beads and projectile
// inside the container and slower than 1e3 m/s; no two beads overlapping by more than a fifth of
// a radius; exactly `beads = N` rows), throws std::runtime_error naming what is wrong (version,
// checksum, a key, a row, a section) and never returns a partial bed.
//
// parse_bed reads a prepared bed (versions 1 and 3) and names a checkpoint file (2, 4, 5) as one;
// parse_checkpoint reads a checkpoint and says why a bed file is not one (a prepared bed, or a
// version 1 checkpoint without contact springs). Version 5 is a preparation checkpoint: the bed
// keys, the preparation's (prepare_*), time_s and simulated_steps, the bead rows with their
// velocities, then the bead_forces and the bead springs' sections (no projectile, no trace);
// parse_prepare_checkpoint reads it, the other two readers name it. bed_file_version gives the
// version line's number (0 when the text is not a bed file), so that a client can pick the reader.
std::string serialize_bed(const Bed& b);
std::string serialize_checkpoint(const ImpactCheckpoint& c);
std::string serialize_prepare_checkpoint(const PrepareCheckpoint& c);
Bed parse_bed(const std::string& text);
ImpactCheckpoint parse_checkpoint(const std::string& text);
PrepareCheckpoint parse_prepare_checkpoint(const std::string& text);
int bed_file_version(std::string_view text);

std::uint64_t fnv1a64(std::string_view s);   // FNV-1a 64, offset basis 14695981039346656037
// The checksum of a bed file's body for its version: FNV-1a 64 from version 3 on; versions 1 and
// 2 used the offset basis 1469598103934665603 (a digit short), kept so that they still read.
std::uint64_t bed_checksum(std::string_view body, int version);
std::string shortest_number(double v);   // shortest round-trip decimal form

}  // namespace regolith::dem
