// Running a LIGGGHTS deck (liggghts_deck.h) and reading its output back: the settled bed into a
// regolith bed file, the projectile's trajectory into the trace v1 rows the embedded DEM writes
// (cut at the same stop, summarize_trace; the command line reports both engines' runs through
// the telemetry layer).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "regolith/dem/bed.h"
#include "regolith/dem/impact.h"
#include "regolith/dem/liggghts_deck.h"

namespace regolith::dem {

// A missing tool, a failed run or unreadable output; the message says what to do.
class LiggghtsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LiggghtsOptions {
  int ranks = 1;
  // Launcher prefix; empty: default_launcher(ranks). "none": run the executable directly. A cluster
  // scheduler's launcher (srun, ...) goes here.
  std::string mpirun;
  std::string executable = "liggghts";   // Debian's liggghts package installs /usr/bin/liggghts
  std::string directory;                 // run directory (created); deck, data, log and output
  bool write_only = false;               // write the deck (and data), do not run
  bool read_back = false;                // do not write or run: read a finished run in `directory`
};

std::string default_launcher(int ranks);
std::string launcher(const LiggghtsOptions& o);
// The shell command that runs `deck` in o.directory (log.liggghts, screen.txt there).
std::string run_command(const LiggghtsOptions& o, const std::string& deck);
// Throws LiggghtsError naming the missing program and the install command.
void check_tools(const LiggghtsOptions& o);
std::string find_in_path(const std::string& program);   // empty when not found

struct LiggghtsRun {
  double wall_s = 0.0;               // the whole run, start-up included
  double loop_s = 0.0;               // sum of LIGGGHTS's "Loop time" lines
  long long loop_particle_steps = 0; // sum of steps x atoms over the same lines
  std::string log;
};
// Runs the deck; a non-zero exit throws LiggghtsError with the log's last lines.
LiggghtsRun run_deck(const LiggghtsOptions& o, const std::string& deck);
// Loop time and particle-steps from a log (both engines' throughput is particle-steps / s).
void parse_loop_lines(const std::string& log, LiggghtsRun& r);
std::string last_lines(const std::string& text, int n);

// Parsers (throw LiggghtsError naming the file and line).
std::vector<TraceRow> parse_trajectory(const std::string& text);
Beads parse_bed_dump(const std::string& text);

// Prepare a bed with LIGGGHTS: deck prepare.in; the dump read back into a Bed (velocities zero,
// measures by measure_bed). With write_only, returns a Bed without beads.
Bed liggghts_prepare(const Scene& s, const PrepareOptions& opt, const LiggghtsOptions& lo);

// One impact with LIGGGHTS on a regolith bed: bed.data and impact.in, the trajectory read back,
// cut at the stop sample as the embedded DEM's trace is. With write_only, status "written".
ImpactResult liggghts_impact(const Bed& bed, const ImpactOptions& opt, const LiggghtsOptions& lo);

// The trace v1 text of a LIGGGHTS impact (the embedded DEM's format, its source line naming LIGGGHTS).
std::string liggghts_trace_csv(const ImpactResult& r);

}  // namespace regolith::dem
