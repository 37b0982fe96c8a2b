#include "regolith/dem/liggghts_run.h"

#include <unistd.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "regolith/util/output_transaction.h"
#include "regolith/util/errors.h"

namespace regolith::dem {

namespace fs = std::filesystem;

namespace {

const char* kInstall = "install it with: apt-get install liggghts openmpi-bin (Debian; about 1.4 GB)";

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw LiggghtsError("LIGGGHTS output " + p.string() + " cannot be read");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// The files of one run, through one output transaction: LIGGGHTS never sees half a deck, or a
// deck without its data file, and a failed write leaves no staging file.
void write_text(const std::vector<std::pair<fs::path, std::string>>& files) {
  util::OutputTransaction tx;
  try {
    for (const auto& [p, text] : files) tx.declare("LIGGGHTS deck", p.string());
    for (const auto& [p, text] : files) tx.stage(p.string(), text);
    tx.commit();
  } catch (const util::InputError& e) {
    throw LiggghtsError(std::string("cannot write the run directory: ") + e.what());
  }
}

fs::path run_dir(const LiggghtsOptions& o) {
  if (o.directory.empty()) throw LiggghtsError("a LIGGGHTS run needs a directory");
  std::error_code ec;
  fs::create_directories(o.directory, ec);
  if (ec) throw LiggghtsError("cannot create the run directory " + o.directory + ": " + ec.message());
  return fs::path(o.directory);
}

std::string first_word(const std::string& s) {
  std::istringstream in(s);
  std::string w;
  in >> w;
  return w;
}

}  // namespace

std::string default_launcher(int ranks) {
  return "mpirun --allow-run-as-root --oversubscribe -np " + std::to_string(ranks);
}

std::string launcher(const LiggghtsOptions& o) {
  if (o.mpirun == "none") return "";
  return o.mpirun.empty() ? default_launcher(o.ranks) : o.mpirun;
}

std::string run_command(const LiggghtsOptions& o, const std::string& deck) {
  const std::string l = launcher(o);
  return "cd " + quote(o.directory) + " && " + (l.empty() ? "" : l + " ") + quote(o.executable) + " -in " +
         quote(deck) + " -log log.liggghts -echo none > screen.txt 2>&1";
}

std::string find_in_path(const std::string& program) {
  if (program.find('/') != std::string::npos) return access(program.c_str(), X_OK) == 0 ? program : "";
  const char* path = std::getenv("PATH");
  std::istringstream in(path ? path : "");
  std::string dir;
  while (std::getline(in, dir, ':')) {
    const std::string p = (dir.empty() ? "." : dir) + "/" + program;
    if (access(p.c_str(), X_OK) == 0) return p;
  }
  return "";
}

void check_tools(const LiggghtsOptions& o) {
  if (find_in_path(o.executable).empty())
    throw LiggghtsError("LIGGGHTS executable '" + o.executable + "' not found on PATH; " + kInstall);
  const std::string l = first_word(launcher(o));
  if (!l.empty() && find_in_path(l).empty())
    throw LiggghtsError("MPI launcher '" + l + "' not found on PATH; " + kInstall +
                        " (or give --mpirun CMD, or --mpirun none for one rank without MPI)");
}

std::string last_lines(const std::string& text, int n) {
  std::size_t pos = text.size();
  if (pos > 0 && text[pos - 1] == '\n') --pos;
  for (int i = 0; i < n && pos != std::string::npos && pos > 0; ++i) pos = text.rfind('\n', pos - 1);
  return pos == std::string::npos || pos == 0 ? text : text.substr(pos + 1);
}

void parse_loop_lines(const std::string& log, LiggghtsRun& r) {
  // "Loop time of 1.234 on 2 procs for 1000 steps with 5000 atoms"
  std::istringstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("Loop time of ", 0) != 0) continue;
    std::istringstream w(line.substr(13));
    double t = 0;
    std::string on, procs, for_, steps_word, with;
    long long procs_n = 0, steps = 0, atoms = 0;
    if (w >> t >> on >> procs_n >> procs >> for_ >> steps >> steps_word >> with >> atoms) {
      r.loop_s += t;
      r.loop_particle_steps += steps * atoms;
    }
  }
}

LiggghtsRun run_deck(const LiggghtsOptions& o, const std::string& deck) {
  check_tools(o);
  const fs::path dir(o.directory);
  std::error_code ec;
  fs::remove(dir / "log.liggghts", ec);
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(run_command(o, deck).c_str());
  LiggghtsRun r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::string log, screen;
  try { log = read_text(dir / "log.liggghts"); } catch (const LiggghtsError&) {}
  try { screen = read_text(dir / "screen.txt"); } catch (const LiggghtsError&) {}
  const int code = status == -1 ? -1 : (WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
  // LIGGGHTS can exit 0 after an ERROR line on some ranks' paths: treat one as a failure too.
  const bool error_line = log.find("\nERROR") != std::string::npos || screen.find("ERROR") != std::string::npos;
  if (code != 0 || error_line) {
    const std::string tail = last_lines(log.empty() ? screen : log, 12);
    throw LiggghtsError("LIGGGHTS run in " + o.directory + " failed (exit " + std::to_string(code) +
                        "); last lines of its " + (log.empty() ? "screen output" : "log") + ":\n" + tail);
  }
  r.log = log;
  parse_loop_lines(log, r);
  return r;
}

std::vector<TraceRow> parse_trajectory(const std::string& text) {
  std::vector<TraceRow> rows;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream w(line);
    TraceRow r{};
    if (!(w >> r.t >> r.z >> r.v >> r.a) || !std::isfinite(r.t + r.z + r.v + r.a))
      throw LiggghtsError("trajectory line " + std::to_string(n) + " is not four numbers: " + line);
    rows.push_back(r);
  }
  return rows;
}

Beads parse_bed_dump(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  bool atoms = false;
  Beads b;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.pop_back();
    if (line.rfind("ITEM: ATOMS", 0) == 0) {
      if (line != "ITEM: ATOMS id type x y z radius")
        throw LiggghtsError("bed dump line " + std::to_string(n) + ": columns are not id type x y z radius: " + line);
      atoms = true;
      continue;
    }
    if (!atoms || line.empty()) continue;
    std::istringstream w(line);
    long long id = 0, type = 0;
    double x, y, z, r;
    if (!(w >> id >> type >> x >> y >> z >> r) || !(r > 0.0))
      throw LiggghtsError("bed dump line " + std::to_string(n) + " is not id type x y z radius: " + line);
    if (type == 1) b.add({x, y, z}, r);
  }
  if (!atoms || b.size() == 0) throw LiggghtsError("bed dump holds no beads");
  return b;
}

Bed liggghts_prepare(const Scene& s, const PrepareOptions& opt, const LiggghtsOptions& lo) {
  if (auto e = s.check(); !e.empty()) throw std::invalid_argument(e);
  if (auto e = opt.check(); !e.empty()) throw std::invalid_argument("prepare options: " + e);
  const fs::path dir = run_dir(lo);
  const DeckFiles files;
  if (!lo.read_back) write_text({{dir / "prepare.in", prepare_deck(s, opt, files)}});
  Bed bed;
  bed.scene = s;
  bed.gravity_mps2 = opt.gravity_mps2;
  bed.seed = opt.seed;
  if (lo.write_only) {
    bed.settled = false;
    bed.method = "LIGGGHTS deck written to " + (dir / "prepare.in").string() + " (not run)";
    return bed;
  }
  LiggghtsRun run;
  if (!lo.read_back) run = run_deck(lo, "prepare.in");
  else run.log = read_text(dir / "log.liggghts");
  if (run.log.find("regolith: prepare done") == std::string::npos)
    throw LiggghtsError("the LIGGGHTS log in " + lo.directory + " does not reach the end of prepare.in; last lines:\n" +
                        last_lines(run.log, 12));
  bed.beads = parse_bed_dump(read_text(dir / files.bed_dump));
  bed.measures = measure_bed(s, bed.beads);
  bed.settled = run.log.find("reached its cap") == std::string::npos;
  // Steps: the log's loop lines over the bead count.
  parse_loop_lines(run.log, run);
  bed.steps = bed.beads.size() ? run.loop_particle_steps / static_cast<long long>(bed.beads.size()) : 0;
  bed.settle_time_s = static_cast<double>(bed.steps) * time_step_s(s, 1.0);
  std::ostringstream m;
  m << "LIGGGHTS 3.8 (insert/pack seeds from " << opt.seed << "), settled at " << opt.settle_gravity_mps2
    << " m/s^2 to " << opt.kinetic_threshold << " m g d a bead, relaxed to " << opt.gravity_mps2
    << " m/s^2 in stages of at most x" << opt.stage_factor << " to " << opt.relax_kinetic_threshold
    << "; deck " << (dir / "prepare.in").string();
  bed.method = m.str();
  return bed;
}

ImpactResult liggghts_impact(const Bed& bed, const ImpactOptions& opt, const LiggghtsOptions& lo) {
  if (auto e = opt.check(); !e.empty()) throw std::invalid_argument("impact options: " + e);
  const fs::path dir = run_dir(lo);
  const Scene& s = bed.scene;
  const ImpactSetup u = impact_setup(bed, opt);
  const DeckFiles files;
  if (!lo.read_back) {
    write_text({{dir / files.bed_data, bed_data_file(bed, u)}, {dir / "impact.in", impact_deck(bed, u, files)}});
  }
  ImpactResult r;
  r.velocity_mps = opt.velocity_mps;
  r.gravity_mps2 = bed.gravity_mps2, r.diameter_m = s.projectile_diameter_m, r.mass_kg = s.projectile_mass_kg;
  r.froude = opt.velocity_mps / std::sqrt(r.gravity_mps2 * r.diameter_m);
  r.surface_mean_m = bed.measures.surface_mean_m;
  r.impact_x_m = u.impact_x_m, r.impact_y_m = u.impact_y_m;
  r.first_contact_z_m = u.centre_z_m - 0.5 * s.projectile_diameter_m;
  r.time_step_s = u.time_step_s, r.time_cap_s = u.time_cap_s;
  r.particles = bed.beads.size() + 1;
  if (lo.write_only) {
    r.status = ImpactStatus::written;
    return r;
  }
  LiggghtsRun run;
  if (!lo.read_back) run = run_deck(lo, "impact.in");
  else {
    run.log = read_text(dir / "log.liggghts");
    parse_loop_lines(run.log, run);
  }
  if (run.log.find("regolith: impact done") == std::string::npos)
    throw LiggghtsError("the LIGGGHTS log in " + lo.directory + " does not reach the end of impact.in; last lines:\n" +
                        last_lines(run.log, 12));
  std::vector<TraceRow> rows = parse_trajectory(read_text(dir / files.trajectory));
  // The first sample is the release itself: at first contact, gravity alone acts (a = g).
  r.trace.push_back({0.0, 0.0, opt.velocity_mps, bed.gravity_mps2});
  for (const TraceRow& row : rows)
    if (row.t > 0.0) r.trace.push_back(row);
  r.summary = summarize_trace(r.trace, r.gravity_mps2, r.diameter_m, opt.vstar_stop);
  if (r.summary.stopped) {
    // Cut after the stop sample, as the embedded DEM's trace ends there.
    std::size_t k = 0;
    while (k < r.trace.size() && r.trace[k].t < r.summary.t_stop_s) ++k;
    r.trace.resize(std::min(r.trace.size(), k + 1));
  }
  r.status = r.summary.stopped ? ImpactStatus::stopped : ImpactStatus::time_cap;
  // Steps run (to the first check past the stop), from LIGGGHTS's own loop lines.
  r.steps = run.loop_particle_steps / static_cast<long long>(r.particles);
  r.wall_s = run.wall_s;
  // Throughput from LIGGGHTS's own loop timers (start-up and file reading excluded).
  r.particle_steps_per_s = run.loop_s > 0.0 ? static_cast<double>(run.loop_particle_steps) / run.loop_s : 0.0;
  return r;
}

std::string liggghts_trace_csv(const ImpactResult& r) {
  return trace_csv(r, "regolith dem impact --engine liggghts (LIGGGHTS 3.8, " +
                          std::to_string(r.particles - 1) + " beads, dt " +
                          shortest_number(r.time_step_s) + " s, " + status_name(r.status) + ")");
}

}  // namespace regolith::dem
