#include "regolith/cli/dem_command.h"

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "regolith/cli/caveats_output.h"
#include "regolith/cli/dem_telemetry.h"
#include "regolith/cli/errors.h"
#include "regolith/util/output_transaction.h"
#include "regolith/cli/output.h"
#include "regolith/cli/sweep_range.h"
#include "regolith/dem/bed.h"
#include "regolith/dem/impact.h"
#include "regolith/dem/liggghts_run.h"
#include "regolith/model/parameters.h"
#include "regolith/model/prediction.h"
#include "regolith/util/input_file.h"

namespace regolith::cli {

namespace po = boost::program_options;
using Json = nlohmann::ordered_json;

namespace {

constexpr int kExitInterrupted = 130;
constexpr double kPi = 3.14159265358979323846;

std::atomic<bool> g_interrupt{false};
extern "C" void on_sigint(int) { g_interrupt.store(true); }

// SIGINT sets a flag that the run checks between samples; the handler is restored on exit.
struct InterruptGuard {
  void (*previous)(int);
  InterruptGuard() {
    g_interrupt.store(false);
    previous = std::signal(SIGINT, on_sigint);
  }
  ~InterruptGuard() { std::signal(SIGINT, previous); }
};

// Progress is for a person watching: drawn only when stderr is the process's own terminal (a log
// file or a pipe gets none), and never with --quiet.
bool show_progress(const po::variables_map& vm, const std::ostream& err) {
  return !vm.count("quiet") && &err == &std::cerr && ::isatty(STDERR_FILENO);
}

// A one-line progress bar on stderr, redrawn at most five times a second.
class ProgressBar {
 public:
  ProgressBar(std::ostream& err, bool enabled) : err_(err), on_(enabled) {}
  void update(double fraction, const std::string& label) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    if (drawn_ && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now, drawn_ = true;
    fraction = std::min(1.0, std::max(0.0, fraction));
    const int w = 30, k = static_cast<int>(fraction * w);
    err_ << "\r[" << std::string(k, '#') << std::string(w - k, '.') << "] "
         << static_cast<int>(100.0 * fraction) << "% " << label << "        " << std::flush;
  }
  void finish() {
    if (on_ && drawn_) err_ << '\n';
    drawn_ = false;
  }

 private:
  std::ostream& err_;
  bool on_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_;
};

double number(const po::variables_map& vm, const std::string& flag) {
  return parse_flag_number(flag, vm[flag].as<std::string>());
}

double positive(const po::variables_map& vm, const std::string& flag, const std::string& unit) {
  const double v = number(vm, flag);
  if (!(v > 0.0) || !std::isfinite(v))
    throw InputError("--" + flag + " = " + vm[flag].as<std::string>() + " is out of range: must be > 0 " +
                     unit + " and finite");
  return v;
}

// The thread count a run uses, resolved once: 0 is dem::default_threads() (the cores not busy with
// other tasks now), so that the estimate printed and the run agree.
int threads_flag(const po::variables_map& vm) {
  const double t = number(vm, "threads");
  if (!(t >= 0 && t <= 256 && t == std::floor(t)))
    throw InputError("--threads = " + vm["threads"].as<std::string>() +
                     " is out of range: an integer in [0, 256] (0: the cores not busy with other tasks)");
  return t == 0 ? dem::default_threads() : static_cast<int>(t);
}

std::uint64_t seed_flag(const po::variables_map& vm) {
  const double s = number(vm, "seed");
  if (!(s >= 0 && s <= 9.007199254740992e15 && s == std::floor(s)))
    throw InputError("--seed = " + vm["seed"].as<std::string>() + " is out of range: an integer in [0, 2^53]");
  return static_cast<std::uint64_t>(s);
}

Format format_flag(const po::variables_map& vm) { return parse_format(vm["format"].as<std::string>()); }

// One cell of a report: strings as they are, numbers exact, lists joined by ';', null empty
// (a value the run did not measure; the flags say why).
std::string report_cell(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return exact_number(v.get<double>());
  if (v.is_object()) {   // a record of a list (report_rows): "key=value ..."
    std::string s;
    for (const auto& [k, e] : v.items()) s += (s.empty() ? "" : " ") + k + "=" + report_cell(e);
    return s;
  }
  if (v.is_array()) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ";") + report_cell(x);
    return s;
  }
  return v.dump();
}

// The rows of a report, nested objects flattened as "sizing.regime" and a list of records as
// "stages.1", "stages.2", ... (one row a record); `skip` keys left out.
void report_rows(const Json& j, const std::string& prefix, const std::vector<std::string>& skip,
                 std::vector<std::pair<std::string, std::string>>& rows) {
  for (const auto& [k, v] : j.items()) {
    if (std::find(skip.begin(), skip.end(), k) != skip.end()) continue;
    if (v.is_object()) {
      report_rows(v, prefix + k + ".", skip, rows);
    } else if (v.is_array() && !v.empty() && v.front().is_object()) {
      for (std::size_t i = 0; i < v.size(); ++i) rows.push_back({prefix + k + "." + std::to_string(i + 1), report_cell(v[i])});
    } else {
      rows.push_back({prefix + k, report_cell(v)});
    }
  }
}

// A prepare or impact report in the chosen format: JSON whole; table and markdown one row a key;
// CSV one header line of keys and one line of values.
void print_report(const Json& j, Format fmt, const std::vector<std::string>& skip, std::ostream& out) {
  if (fmt == Format::json) {
    out << j.dump(2) << '\n';
    return;
  }
  std::vector<std::pair<std::string, std::string>> kv;
  report_rows(j, "", skip, kv);
  if (fmt == Format::csv) {
    std::string head, row;
    for (std::size_t i = 0; i < kv.size(); ++i) {
      head += (i ? "," : "") + csv_field(kv[i].first);
      row += (i ? "," : "") + csv_field(kv[i].second);
    }
    out << head << '\n' << row << '\n';
    return;
  }
  std::vector<std::vector<std::string>> rows;
  for (const auto& [k, v] : kv) rows.push_back({k, v});
  out << render_table({"quantity", "value"}, rows, fmt == Format::markdown);
}

// A bed file's text through one of its readers, its errors named by the flag that gave it.
template <class Parse>
auto parse_named(const std::string& text, const std::string& path, const std::string& flag, Parse parse) {
  try {
    return parse(text);
  } catch (const std::runtime_error& e) {
    throw InputError(flag + " = " + path + ": " + e.what());
  }
}

// --bed: a prepared bed, or an impact checkpoint whose beads, as they stand, start a new impact
// (`note` says so).
dem::Bed load_bed(const std::string& path, std::ostream& err, const std::string& flag = "--bed") {
  const std::string text = util::read_input_file(path, flag);
  const int version = dem::bed_file_version(text);
  if (version == 2 || version == dem::Bed::kCheckpointVersion) {
    dem::Bed bed = parse_named(text, path, flag, dem::parse_checkpoint).bed;
    err << "note: " << flag << " = " << path << " is an impact checkpoint: a new impact starts on its "
        << "beads as they are (--resume continues the old one)\n";
    return bed;
  }
  return parse_named(text, path, flag, dem::parse_bed);
}

// --- scenes ---------------------------------------------------------------------------------

void add_scene_options(po::options_description& d) {
  d.add_options()
      ("scene", po::value<std::string>()->default_value("auto"),
       "auto (sized from the predicted regime), small (CI-sized: a 4 cm sphere, 4 bead diameters, "
       "whose depths are not the continuum model's: Fr 1 gives 0.12-0.19 D against the model's "
       "0.31 D), paper (45 cm, 22 cm, 1 kg 10 cm)")
      ("froude-max", po::value<std::string>()->default_value("10"), "auto scene: largest Froude number the bed must take")
      ("container-diameter", po::value<std::string>(), "override: container diameter [m]")
      ("bed-depth", po::value<std::string>(), "override: fill height [m]")
      ("projectile-diameter", po::value<std::string>(), "projectile diameter D [m] (auto default 0.1)")
      ("projectile-mass", po::value<std::string>(), "projectile mass [kg] (auto default 1)")
      ("bead-diameter", po::value<std::string>(), "mean bead diameter [m] (default 0.01)")
      ("youngs-modulus", po::value<std::string>(), "bead, wall and projectile Young's modulus [Pa] (default 5e7)")
      ("contact-time", po::value<std::string>(), "instead: bead-bead contact time at 1 m/s [s], sets the Young's modulus")
      ("restitution", po::value<std::string>(), "restitution of every pair (default 0.5)")
      ("friction", po::value<std::string>(), "sliding friction of every pair (default 0.5)")
      ("rolling-friction", po::value<std::string>(), "rolling friction of every pair (default 0.1)");
}

struct SceneChoice {
  dem::Scene scene;
  std::optional<dem::SceneSizing> sizing;
};

SceneChoice scene_from_flags(const po::variables_map& vm, double gravity) {
  const std::string name = vm["scene"].as<std::string>();
  SceneChoice c;
  if (name == "small") c.scene = dem::small_scene();
  else if (name == "paper") c.scene = dem::paper_scene();
  else if (name == "auto") {
    c.scene = dem::paper_scene();
    c.scene.name = "auto";
  } else {
    throw InputError("--scene = " + name + " is unknown: auto, small or paper");
  }
  dem::Scene& s = c.scene;
  if (vm.count("projectile-diameter")) s.projectile_diameter_m = positive(vm, "projectile-diameter", "m");
  if (vm.count("projectile-mass")) s.projectile_mass_kg = positive(vm, "projectile-mass", "kg");
  s.contact.projectile.density_kgpm3 = s.projectile_mass_kg / (kPi / 6.0 * std::pow(s.projectile_diameter_m, 3));
  if (vm.count("bead-diameter")) s.bead_diameter_m = positive(vm, "bead-diameter", "m");
  auto all_laws = [&](auto member, double v) {
    s.contact.bead_bead.*member = v, s.contact.bead_wall.*member = v, s.contact.bead_projectile.*member = v;
  };
  if (vm.count("restitution")) {
    const double e = number(vm, "restitution");
    if (!(e >= 0.05 && e <= 1.0)) throw InputError("--restitution = " + vm["restitution"].as<std::string>() + " is out of range: [0.05, 1]");
    all_laws(&dem::PairLaw::restitution, e);
  }
  if (vm.count("friction")) {
    const double f = number(vm, "friction");
    if (!(f >= 0.0 && f <= 10.0)) throw InputError("--friction = " + vm["friction"].as<std::string>() + " is out of range: [0, 10]");
    all_laws(&dem::PairLaw::friction, f);
  }
  if (vm.count("rolling-friction")) {
    const double f = number(vm, "rolling-friction");
    if (!(f >= 0.0 && f <= 10.0)) throw InputError("--rolling-friction = " + vm["rolling-friction"].as<std::string>() + " is out of range: [0, 10]");
    all_laws(&dem::PairLaw::rolling_friction, f);
  }
  if (vm.count("youngs-modulus") && vm.count("contact-time"))
    throw InputError("--youngs-modulus and --contact-time both set the stiffness: give one");
  double E = s.contact.bead.youngs_modulus_Pa;
  if (vm.count("youngs-modulus")) E = positive(vm, "youngs-modulus", "Pa");
  if (vm.count("contact-time")) {
    const double tc = positive(vm, "contact-time", "s");
    const double r = 0.5 * s.bead_diameter_m;
    const double m = s.contact.bead.density_kgpm3 * 4.0 / 3.0 * kPi * r * r * r;
    E = dem::youngs_modulus_for_contact_time(tc, s.contact.bead_bead.restitution, s.contact.bead.poisson_ratio,
                                             0.5 * r, 0.5 * m, 1.0);
  }
  s.contact.bead.youngs_modulus_Pa = s.contact.wall.youngs_modulus_Pa = s.contact.projectile.youngs_modulus_Pa = E;
  if (name == "auto") {
    const double fr_max = number(vm, "froude-max");
    if (!(fr_max >= 0.0 && fr_max <= 20.0))
      throw InputError("--froude-max = " + vm["froude-max"].as<std::string>() + " is out of range: [0, 20]");
    c.sizing = dem::size_scene(s, gravity, fr_max);
    s.container_diameter_m = c.sizing->container_diameter_m;
    s.bed_depth_m = c.sizing->bed_depth_m;
  }
  if (vm.count("container-diameter")) s.container_diameter_m = positive(vm, "container-diameter", "m");
  if (vm.count("bed-depth")) s.bed_depth_m = positive(vm, "bed-depth", "m");
  if (auto e = s.check(); !e.empty()) throw InputError("scene: " + e);
  return c;
}

// Simulated time a preparation is expected to need: the inserted column's fall, then about five
// grain free-fall times per relaxation stage.
double prepare_time_estimate_s(const dem::Scene& s, const dem::PrepareOptions& o) {
  const double column = dem::insertion_region(s).z_hi_m;   // the inserted cloud's top
  double t = std::sqrt(2.0 * column / o.settle_gravity_mps2) + 0.15;
  const std::vector<double> stages = dem::preparation_stages(o.settle_gravity_mps2, o.gravity_mps2, o.stage_factor);
  // Measured: a stage to the 1e-6 threshold lasts about 5 grain free-fall times.
  for (std::size_t i = 1; i < stages.size(); ++i) t += 5.0 * std::sqrt(s.bead_diameter_m / stages[i]);
  return t;
}

std::string mb(std::size_t bytes) { return rounded_number(static_cast<double>(bytes) / 1048576.0, 3) + " MB"; }

// Where a run goes: the embedded engine on its threads, or LIGGGHTS (lig set), which the
// embedded engine's run-time estimate does not describe.
void announce(std::ostream& err, const dem::Scene& s, std::size_t beads, double sim_s, double dt, int threads,
              const std::string& what, const std::optional<dem::LiggghtsOptions>& lig = std::nullopt) {
  const double ps = static_cast<double>(beads) * sim_s / dt;
  err << "regolith dem " << what << ": scene " << s.name << ", " << beads << " beads, container "
      << rounded_number(s.container_diameter_m, 3) << " m, bed " << rounded_number(s.bed_depth_m, 3)
      << " m, memory ~" << mb(dem::memory_estimate_bytes(beads)) << ", dt " << rounded_number(dt, 3)
      << " s; ~" << rounded_number(sim_s, 3) << " s simulated";
  if (!lig) {
    err << ", estimate ~" << rounded_number(dem::run_time_estimate_s(ps, threads), 2) << " s of run time on "
        << threads << (threads == 1 ? " thread\n" : " threads\n");
  } else if (lig->write_only) {
    err << ", a LIGGGHTS deck for " << lig->ranks << (lig->ranks == 1 ? " rank" : " ranks")
        << " written, not run (--write-only)\n";
  } else if (lig->read_back) {
    err << "; reading a finished LIGGGHTS run back (--read-back)\n";
  } else {
    err << ", run by LIGGGHTS on " << lig->ranks << (lig->ranks == 1 ? " MPI rank" : " MPI ranks")
        << " (no run-time estimate: the embedded engine's does not apply)\n";
  }
}

// --- LIGGGHTS engine (docs/dem.md "LIGGGHTS bridge") ----------------------------------------

void add_engine_options(po::options_description& d) {
  d.add_options()
      ("engine", po::value<std::string>()->default_value("embedded"), "embedded or liggghts (an MPI run of the same scene)")
      ("ranks", po::value<std::string>()->default_value("1"), "liggghts: MPI ranks")
      ("mpirun", po::value<std::string>(),
       "liggghts: launcher prefix (default 'mpirun --allow-run-as-root --oversubscribe -np N'; 'none': no MPI)")
      ("run-dir", po::value<std::string>(), "liggghts: run directory (default: the output path + .liggghts)")
      ("write-only", po::value<std::string>(), "liggghts: only write the deck (and data) into DIR, for a cluster")
      ("read-back", po::value<std::string>(), "liggghts: only read a finished run in DIR (after --write-only)");
}

bool liggghts_engine(const po::variables_map& vm) {
  const std::string e = vm["engine"].as<std::string>();
  if (e != "embedded" && e != "liggghts") throw InputError("--engine = " + e + " is unknown: embedded or liggghts");
  if (e == "embedded")
    for (const char* f : {"mpirun", "run-dir", "write-only", "read-back"})
      if (vm.count(f)) throw InputError(std::string("--") + f + " applies to --engine liggghts only");
  return e == "liggghts";
}

dem::LiggghtsOptions liggghts_options(const po::variables_map& vm, const std::string& default_dir) {
  dem::LiggghtsOptions o;
  const double r = number(vm, "ranks");
  if (!(r >= 1 && r <= 100000 && r == std::floor(r)))
    throw InputError("--ranks = " + vm["ranks"].as<std::string>() + " is out of range: an integer in [1, 100000]");
  o.ranks = static_cast<int>(r);
  if (vm.count("mpirun")) {
    o.mpirun = vm["mpirun"].as<std::string>();
    if (o.mpirun.empty()) throw InputError("--mpirun is empty: give a launcher prefix, or none");
  }
  if (vm.count("write-only") && vm.count("read-back")) throw InputError("--write-only and --read-back exclude each other");
  o.directory = default_dir;
  if (vm.count("run-dir")) o.directory = vm["run-dir"].as<std::string>();
  if (vm.count("write-only")) o.directory = vm["write-only"].as<std::string>(), o.write_only = true;
  if (vm.count("read-back")) o.directory = vm["read-back"].as<std::string>(), o.read_back = true;
  return o;
}

// The command line again, less --write-only DIR (for the read-back hint).
std::string without_write_only(const std::vector<std::string>& args) {
  std::string s;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--write-only") { ++i; continue; }
    if (args[i].rfind("--write-only=", 0) == 0) continue;
    s += args[i].find_first_of(" \t\"") == std::string::npos ? " " + args[i] : " '" + args[i] + "'";
  }
  return s;
}

// What a --write-only run leaves: the command that runs the deck, then how to read it back.
void announce_written(std::ostream& out, const dem::LiggghtsOptions& o, const std::string& deck,
                      const std::string& again) {
  out << "wrote " << o.directory << "/" << deck << "; run it with\n  " << dem::run_command(o, deck)
      << "\nthen read it back with\n  " << again << " --read-back " << o.directory << "\n";
}

// --- prepare --------------------------------------------------------------------------------

std::string prepare_usage() {
  return "Usage: regolith dem prepare --gravity M/S2 [--scene auto|small|paper] --out BED\n"
         "         [--froude-max FR] [--container-diameter M] [--bed-depth M] [--projectile-diameter M]\n"
         "         [--projectile-mass KG] [--youngs-modulus PA | --contact-time S] [--restitution E]\n"
         "         [--friction MU] [--rolling-friction MU_R] [--seed N] [--threads N]\n"
         "         [--checkpoint FILE] [--checkpoint-every MIN] [--format table|markdown|json|csv]\n"
         "       regolith dem prepare --resume CHECKPOINT --out BED [--threads N] [--checkpoint FILE]\n"
         "         [--checkpoint-every MIN] [--format table|markdown|json|csv]\n\n"
         "Prepares a bed of 1 cm +/- 5 % glass beads (embedded DEM, docs/dem.md): random insertion\n"
         "(seeded), settling at 9.81 m/s^2 until the kinetic energy is below 1e-4 m g d a bead, then\n"
         "relaxation to the target gravity in stages of at most a factor 3 (each to 1e-6 m g d a\n"
         "bead at its gravity). The small scene tests the engine and the Froude scaling; with a\n"
         "sphere only 4 bead diameters wide it stops at about half the continuum model's depth.\n"
         "The auto scene is sized from the forward model's regime at\n"
         "--froude-max: container 3 D in regime I, 4.5 D in regime II; bed depth = predicted\n"
         "z_stop + max(D/2, 5 d) + d. Writes a versioned,\n"
         "checksummed bed file. Bead count, memory and a run-time estimate go to stderr first.\n"
         "Each stage runs for at most --max-stage-time; the report's stages say how each ended\n"
         "(ended_by threshold or time cap, with its kinetic energy over its threshold), and a bed\n"
         "with a stage at its cap is not settled (a warning names them).\n\n"
         "A preparation of hours (low gravity, large scenes) is checkpointed: every --checkpoint-every\n"
         "minutes of wall time (default 10; 0: only Ctrl-C) and on Ctrl-C (SIGINT) the state goes to\n"
         "--checkpoint FILE (default BED.checkpoint; with --resume, the file resumed): bed file v5,\n"
         "the beads with their velocities, the contact springs and forces, the stage and the settings.\n"
         "Ctrl-C writes no bed and exits 130. --resume CHECKPOINT finishes the preparation: the bed\n"
         "is bitwise that of the run never interrupted, at any --threads; the scene, gravity, seed,\n"
         "thresholds and stage cap are the checkpoint's (refused with --resume); wall_s sums the\n"
         "runs, segments counts them. A finished run removes the checkpoint it wrote itself.\n\n"
         "Examples:\n"
         "  regolith dem prepare --gravity 9.81 --scene small --out small.bed\n"
         "  regolith dem prepare --gravity 0.1 --scene paper --out paper.bed     (Ctrl-C after an hour)\n"
         "  regolith dem prepare --resume paper.bed.checkpoint --out paper.bed\n\n";
}

// The flags of a new preparation that a checkpoint carries: refused with --resume.
std::vector<std::string> preparation_flags() {
  po::options_description scene;
  add_scene_options(scene);
  std::vector<std::string> flags{"gravity", "seed", "kinetic-threshold", "max-stage-time", "relax-threshold"};
  for (const auto& o : scene.options()) flags.push_back(o->long_name());
  return flags;
}

// The preparation's report, of a finished bed or of the checkpoint an interruption left.
Json prepare_report(const po::variables_map& vm, const dem::Scene& s, const dem::Bed& bed, bool lig, double wall,
                    double stage_cap_s, const std::optional<SceneChoice>& sc, const std::string& checkpoint,
                    int checkpoints) {
  Json j;
  // An interrupted run writes no bed: the checkpoint holds its state.
  j["out"] = bed.interrupted ? Json(nullptr) : Json(vm["out"].as<std::string>());
  j["scene"] = s.name;
  j["gravity_mps2"] = bed.gravity_mps2;
  j["beads"] = bed.beads.size();
  j["container_diameter_m"] = s.container_diameter_m;
  j["bed_depth_m"] = s.bed_depth_m;
  j["surface_mean_m"] = bed.measures.surface_mean_m;
  j["surface_top_m"] = bed.measures.surface_top_m;
  // 0 when the bed is too small for an inner region two beads clear of every boundary.
  j["packing_fraction"] = bed.measures.packing_fraction > 0 ? Json(bed.measures.packing_fraction) : Json(nullptr);
  // Measured by the embedded engine's contact list; a LIGGGHTS bed carries none (null).
  j["mean_overlap_ratio"] = lig ? Json(nullptr) : Json(bed.measures.mean_overlap_ratio);
  j["settled"] = bed.settled;
  j["interrupted"] = bed.interrupted;
  j["settle_time_s"] = bed.settle_time_s;
  j["steps"] = bed.steps;
  j["wall_s"] = wall;
  j["particle_steps_per_s"] = wall > 0 ? static_cast<double>(bed.steps) * bed.beads.size() / wall : 0.0;
  // Runs of the embedded engine's preparation (1, plus one a resume), checkpoints this run wrote,
  // and the checkpoint that holds an interrupted run's state (null when none remains).
  j["segments"] = bed.segments;
  j["checkpoints_written"] = checkpoints;
  j["checkpoint"] = bed.interrupted && checkpoints > 0 ? Json(checkpoint) : Json(nullptr);
  // How each finished stage ended: what says how far a bed that is not settled stands from its
  // thresholds. The LIGGGHTS engine keeps no such record (null).
  j["max_stage_time_s"] = stage_cap_s;
  if (lig) {
    j["stages"] = nullptr;
  } else {
    j["stages"] = Json::array();
    for (const dem::PrepareStage& st : bed.stages)
      j["stages"].push_back({{"gravity_mps2", st.gravity_mps2},
                             {"simulated_s", st.simulated_s},
                             {"kinetic_energy_over_threshold", st.kinetic_ratio},
                             {"ended_by", st.at_cap ? "time cap" : "threshold"}});
  }
  if (sc && sc->sizing) {
    j["sizing"] = {{"regime", sc->sizing->regime},
                   {"z_stop_pred", std::isfinite(sc->sizing->z_stop_pred_m) ? Json(sc->sizing->z_stop_pred_m) : Json(nullptr)},
                   {"froude_max", number(vm, "froude-max")},
                   {"method", sc->sizing->method}};
  }
  j["method"] = (lig ? "LIGGGHTS bed: " : "embedded DEM bed: ") + bed.method;
  return j;
}

// A bed that is not settled: which stages ran to their cap, and how far from its threshold the
// last of them ended (the report's `stages` has every one).
void warn_stages_at_cap(const dem::Bed& bed, double stage_cap_s, std::ostream& err) {
  std::vector<const dem::PrepareStage*> capped;
  for (const auto& st : bed.stages)
    if (st.at_cap) capped.push_back(&st);
  if (capped.empty()) {   // a bed resumed from a checkpoint that kept no record of its stages
    err << "warning: a stage reached its time cap before the kinetic-energy threshold\n";
    return;
  }
  std::string gs;
  for (const auto* st : capped) gs += (gs.empty() ? "" : ", ") + rounded_number(st->gravity_mps2, 4);
  err << "warning: " << capped.size() << " of " << bed.stages.size() << " stages ran to their "
      << rounded_number(stage_cap_s, 4) << " s cap (--max-stage-time) before the kinetic-energy threshold (at "
      << gs << " m/s^2); the last ended at " << rounded_number(capped.back()->kinetic_ratio, 3)
      << " times its threshold (the report's stages)\n";
}

int prepare(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description desc("Options");
  desc.add_options()("help,h", "this help")
      ("gravity", po::value<std::string>(), "target gravity g [m/s^2]")
      ("out", po::value<std::string>(), "bed file to write")
      ("seed", po::value<std::string>()->default_value("1"), "insertion seed")
      ("threads", po::value<std::string>()->default_value("0"), "worker threads (0: the cores not busy with other tasks when the run starts)")
      ("kinetic-threshold", po::value<std::string>()->default_value("1e-4"),
       "settling at 1 g ends when the mean bead kinetic energy < this x m_bead g d_bead")
      ("max-stage-time", po::value<std::string>()->default_value("5"),
       "simulated time cap of each settling or relaxation stage [s] (low gravity needs more: docs/dem.md)")
      ("relax-threshold", po::value<std::string>()->default_value("1e-6"),
       "the same for each relaxation stage at its own gravity")
      ("checkpoint", po::value<std::string>(),
       "preparation checkpoint (bed file v5) written on Ctrl-C and every --checkpoint-every minutes "
       "(default BED.checkpoint; with --resume, the file resumed)")
      ("checkpoint-every", po::value<std::string>()->default_value("10"),
       "wall-clock minutes between checkpoints (0: only on Ctrl-C)")
      ("resume", po::value<std::string>(), "finish the preparation of this checkpoint (instead of --gravity and the scene)")
      ("quiet", "no progress bar")
      ("format", po::value<std::string>()->default_value("table"), "table, markdown, json or csv");
  add_scene_options(desc);
  add_engine_options(desc);
  po::variables_map vm;
  if (!parse_command_line("dem prepare", args, desc, vm, err)) return kExitBadInput;
  if (vm.count("help")) {
    out << prepare_usage() << desc << "\n";
    return kExitOk;
  }
  const bool resuming = vm.count("resume") > 0;
  if (resuming) {
    for (const std::string& f : preparation_flags())
      if (vm.count(f) && !vm[f].defaulted())
        throw InputError("--" + f + " cannot be given with --resume: the checkpoint carries the scene, gravity, seed, "
                         "thresholds and stage cap of the preparation it continues");
  } else if (!vm.count("gravity")) {
    throw InputError("--gravity is required (target gravity [m/s^2], > 0)");
  }
  if (!vm.count("out")) throw InputError("--out is required (the bed file to write)");
  const bool lig = liggghts_engine(vm);
  if (lig)
    for (const char* f : {"resume", "checkpoint"})
      if (vm.count(f))
        throw InputError(std::string("--") + f + " cannot be given with --engine liggghts: a preparation checkpoint "
                         "is the embedded engine's");
  const std::string out_path = vm["out"].as<std::string>();
  const double every_min = number(vm, "checkpoint-every");
  if (!(every_min >= 0.0 && every_min <= 1e4))
    throw InputError("--checkpoint-every = " + vm["checkpoint-every"].as<std::string>() +
                     " is out of range: [0, 1e4] minutes (0: only on Ctrl-C)");
  const Format fmt = format_flag(vm);
  util::OutputTransaction outputs;
  const std::string resume_path = resuming ? vm["resume"].as<std::string>() : "";
  // The checkpoint is read before the outputs are checked, so that a --resume that is no file is
  // named as itself, not as the --checkpoint it also defaults to.
  std::optional<dem::PrepareCheckpoint> from;
  if (resuming) {
    outputs.add_input("--resume", resume_path);
    from = parse_named(util::read_input_file(resume_path, "--resume"), resume_path, "--resume",
                       dem::parse_prepare_checkpoint);
  }
  outputs.declare("--out", out_path);
  const std::string checkpoint_path =
      vm.count("checkpoint") ? vm["checkpoint"].as<std::string>() : resuming ? resume_path : out_path + ".checkpoint";
  // Checked with the other outputs before the run; written by its own transactions (below).
  if (!lig) outputs.declare("--checkpoint", checkpoint_path, /*may_replace_input=*/checkpoint_path == resume_path);

  dem::PrepareOptions o;
  std::optional<SceneChoice> sc;
  if (!resuming) {
    const double g = positive(vm, "gravity", "m/s^2");
    if (g > 100.0) throw InputError("--gravity = " + vm["gravity"].as<std::string>() + " is out of range: (0, 100] m/s^2");
    sc = scene_from_flags(vm, g);
    o.gravity_mps2 = g;
    o.seed = seed_flag(vm);
    o.kinetic_threshold = number(vm, "kinetic-threshold");
    if (!(o.kinetic_threshold >= 1e-12 && o.kinetic_threshold <= 1.0))
      throw InputError("--kinetic-threshold = " + vm["kinetic-threshold"].as<std::string>() + " is out of range: [1e-12, 1]");
    o.max_settle_time_s = positive(vm, "max-stage-time", "s");
    o.relax_kinetic_threshold = number(vm, "relax-threshold");
    if (!(o.relax_kinetic_threshold >= 1e-12 && o.relax_kinetic_threshold <= 1.0))
      throw InputError("--relax-threshold = " + vm["relax-threshold"].as<std::string>() + " is out of range: [1e-12, 1]");
  }
  o.threads = threads_flag(vm);
  const dem::Scene& s = resuming ? from->bed.scene : sc->scene;
  const double dt = dem::time_step_s(s, 1.0);
  const std::optional<dem::LiggghtsOptions> lig_opt =
      lig ? std::optional(liggghts_options(vm, out_path + ".liggghts")) : std::nullopt;
  if (resuming) {
    // At most: the stage in progress to its cap, and every stage after it to its cap.
    const dem::PrepareProgress& p = from->prepare;
    const std::size_t stages =
        dem::preparation_stages(p.settle_gravity_mps2, from->bed.gravity_mps2, p.stage_factor).size();
    const double at_most = std::max(0.0, p.max_settle_time_s - (from->time_s - p.stage_start_s)) +
                           static_cast<double>(stages - 1 - static_cast<std::size_t>(p.stage)) * p.max_settle_time_s;
    announce(err, s, from->bed.beads.size(), at_most, dt, o.threads, "prepare resumed (at most)");
    err << "regolith dem prepare: resuming " << resume_path << " in stage " << p.stage + 1 << " of " << stages << " at t = "
        << rounded_number(from->time_s, 4) << " s, step " << from->contacts.steps << ", after "
        << p.segments << (p.segments == 1 ? " run\n" : " runs\n");
  } else {
    announce(err, s, s.bead_count(), prepare_time_estimate_s(s, o), dt, o.threads, "prepare", lig_opt);
    // The estimate assumes stages that meet their thresholds; at low gravity they may all run to
    // their caps (docs/dem.md, "Relaxation matters at low gravity"): say how long that would be.
    const std::size_t stages = dem::preparation_stages(o.settle_gravity_mps2, o.gravity_mps2, o.stage_factor).size();
    if (!lig && stages > 1) {
      const double at_most = static_cast<double>(stages) * o.max_settle_time_s;
      err << "regolith dem prepare: at most " << rounded_number(at_most, 3) << " s simulated with every one of the "
          << stages << " stages at its " << rounded_number(o.max_settle_time_s, 3) << " s cap (--max-stage-time), ~"
          << rounded_number(dem::run_time_estimate_s(static_cast<double>(s.bead_count()) * at_most / dt, o.threads), 2)
          << " s of run time\n";
      // The last stage, at the lowest gravity, has the longest minimum: a cap below it ends
      // stages before their energy is ever tested.
      const double min_s = dem::relaxation_stage_min_s(s, o.gravity_mps2);
      if (o.max_settle_time_s < min_s)
        err << "warning: --max-stage-time = " << rounded_number(o.max_settle_time_s, 4)
            << " s is below the last stage's minimum of three grain free-fall times (" << rounded_number(min_s, 3)
            << " s at " << rounded_number(o.gravity_mps2, 4)
            << " m/s^2): such stages end at the cap untested; give at least that (docs/dem.md)\n";
    }
  }
  ProgressBar bar(err, show_progress(vm, err));
  o.progress = [&](const std::string& phase, double f) { bar.update(f, phase); };
  int checkpoints = 0;
  if (!lig) {
    o.checkpoint = [&](const dem::PrepareCheckpoint& c) {
      // Replaced whole (a staged file renamed over the last): a crash while writing leaves the
      // previous checkpoint.
      util::OutputTransaction t;
      t.declare("--checkpoint", checkpoint_path, /*may_replace_input=*/true);
      t.stage(checkpoint_path, dem::serialize_prepare_checkpoint(c));
      t.commit();
      ++checkpoints;
    };
    o.checkpoint_interval_s = 60.0 * every_min;
  }
  InterruptGuard guard;
  o.interrupt = &g_interrupt;
  const auto t0 = std::chrono::steady_clock::now();
  dem::Bed bed;
  if (lig) {
    const dem::LiggghtsOptions& lo = *lig_opt;
    try {
      bed = dem::liggghts_prepare(s, o, lo);
    } catch (const dem::LiggghtsError& e) {
      err << "regolith dem prepare: " << e.what() << '\n';
      return kExitInternal;
    }
    if (lo.write_only) {
      announce_written(out, lo, "prepare.in", "regolith dem prepare" + without_write_only(args));
      return kExitOk;
    }
  } else if (resuming) {
    try {
      bed = dem::resume_preparation(*from, o);
    } catch (const std::invalid_argument& e) {
      throw InputError("--resume = " + resume_path + ": " + e.what());
    }
  } else {
    bed = dem::prepare_bed(s, o);
  }
  const double wall = lig ? std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() : bed.wall_s;
  bar.finish();
  if (!bed.interrupted) {
    outputs.stage(out_path, dem::serialize_bed(bed));
    outputs.commit();
    // The bed supersedes the checkpoints this run wrote: removed when they are a plain file (a
    // device or a link given as --checkpoint stays what it was).
    std::error_code ec;
    if (checkpoints > 0 && std::filesystem::is_regular_file(std::filesystem::symlink_status(checkpoint_path, ec)))
      std::filesystem::remove(checkpoint_path, ec);
  }
  const double stage_cap_s = resuming ? from->prepare.max_settle_time_s : o.max_settle_time_s;
  print_report(prepare_report(vm, s, bed, lig, wall, stage_cap_s, sc, checkpoint_path, checkpoints), fmt, {}, out);
  if (bed.interrupted) {
    err << "regolith dem prepare: interrupted at t = " << rounded_number(bed.settle_time_s, 4) << " s; no bed written";
    if (checkpoints > 0)
      err << "; checkpoint " << checkpoint_path << " holds the state; regolith dem prepare --resume "
          << checkpoint_path << " --out " << out_path << " finishes it";
    err << "\n";
    return kExitInterrupted;
  }
  if (!bed.settled) warn_stages_at_cap(bed, stage_cap_s, err);
  return kExitOk;
}

// --- impact ---------------------------------------------------------------------------------

std::string impact_usage() {
  return "Usage: regolith dem impact --bed BED (--velocity M/S | --froude FR) [--trace FILE.csv]\n"
         "         [--seed N] [--threads N] [--time-cap S] [--checkpoint FILE]\n"
         "         [--format table|markdown|json|csv]\n"
         "       regolith dem impact --resume CHECKPOINT [--trace FILE.csv] [--threads N]\n"
         "         [--checkpoint FILE] [--format table|markdown|json|csv]\n\n"
         "One impact on a prepared bed (embedded DEM): the projectile released at first contact\n"
         "with speed v_c, stopped when v* = v / sqrt(g D) < 1e-2 after the speed peak (paper\n"
         "Appendix B) or at the time cap. Depth z from first contact [m], t [s], a [m/s^2] kinematic,\n"
         "positive downward; the trace (10 kHz) is trace v1 (docs/cli.md). Keys: z_stop [m], t_stop\n"
         "[s], a_peak [m/s^2, peak deceleration], particles, steps, wall_s, particle_steps_per_s.\n"
         "z_stop, t_stop and a_peak are measured by the telemetry layer from the trace (the numbers\n"
         "`regolith telemetry FILE.csv` prints for the --trace file): t_stop and z_stop where the v\n"
         "column crosses v* = 1e-2 after the speed peak, a_peak the largest filtered deceleration\n"
         "(Butterworth, 50.49 / t*); `extraction` names the method, `flags` carries telemetry's flags:\n"
         "truncated (time cap reached still moving: z_stop and t_stop null), rebound (z_stop the\n"
         "deepest point), clipped, unmeasured (a trace it cannot measure, e.g. under 16 rows: all\n"
         "three null). a_peak_unfiltered is the largest raw deceleration sample.\n"
         "The same seed and thread count give a bitwise identical trace. SIGINT stops at a sample:\n"
         "the trace so far and a checkpoint are written (bed file v4: beads with their velocities,\n"
         "projectile, contact springs, forces, the impact's settings and trace so far; --checkpoint\n"
         "FILE, else BED.checkpoint, or the --resume file itself), exit 130.\n"
         "--resume CHECKPOINT continues it: the trace (every row from t = 0) and the numbers are\n"
         "bitwise those of the run never interrupted. Bed, velocity, seed and time cap are the\n"
         "checkpoint's: --bed, --velocity, --froude, --seed and --time-cap are refused with it; wall_s\n"
         "sums the segments. A resumed run can be interrupted and resumed again.\n\n"
         "Example:\n"
         "  regolith dem impact --bed small.bed --froude 1 --trace impact.csv --format json\n"
         "  regolith dem impact --resume small.bed.checkpoint --trace impact.csv --format json\n\n";
}

Json number_or_null(const std::optional<double>& x) { return x ? Json(*x) : Json(nullptr); }

// z_stop, t_stop and a_peak as the telemetry layer measures the run's trace (dem_telemetry.h).
Json impact_json(const dem::ImpactResult& r, const DemTraceMeasurement& m, const dem::Bed& bed) {
  Json j;
  j["z_stop"] = number_or_null(m.z_stop_m);
  j["t_stop"] = number_or_null(m.t_stop_s);
  j["a_peak"] = number_or_null(m.a_peak_mps2);
  j["particles"] = r.particles;
  j["steps"] = r.steps;
  j["wall_s"] = r.wall_s;
  j["particle_steps_per_s"] = r.particle_steps_per_s;
  j["status"] = dem::status_name(r.status);
  j["froude"] = r.froude;
  j["velocity_mps"] = r.velocity_mps;
  j["gravity_mps2"] = r.gravity_mps2;
  j["z_stop_over_d"] = m.z_stop_m ? Json(*m.z_stop_m / r.diameter_m) : Json(nullptr);
  j["t_stop_scaled"] = m.t_stop_s ? Json(*m.t_stop_s / std::sqrt(r.diameter_m / r.gravity_mps2)) : Json(nullptr);
  // The largest raw deceleration sample (dem::summarize_trace), beside the filtered a_peak.
  j["a_peak_unfiltered"] = r.summary.a_peak_mps2;
  j["time_step_s"] = r.time_step_s;
  j["time_cap_s"] = r.time_cap_s;
  j["impact_point_m"] = {r.impact_x_m, r.impact_y_m};
  j["first_contact_above_mean_surface_m"] = r.first_contact_z_m - r.surface_mean_m;
  j["depth_reference"] = "first contact";
  j["scene"] = bed.scene.name;
  j["method"] = "embedded DEM (Hertz-Mindlin, rolling resistance; end: v* < 1e-2 after the speed peak)";
  j["extraction"] = m.extraction;
  put_caveats(j, m.caveats, /*with_warnings=*/false);
  return j;
}

int report_impact(const po::variables_map& vm, const dem::ImpactResult& r, const dem::Bed& bed, bool lig,
                  const std::string& interrupt_checkpoint, util::OutputTransaction& outputs,
                  std::ostream& out, std::ostream& err);

// --trace and --checkpoint, checked before the run (not after minutes of it).
void declare_impact_outputs(const po::variables_map& vm, util::OutputTransaction& outputs) {
  for (const char* f : {"trace", "checkpoint"})
    if (vm.count(f)) outputs.declare(std::string("--") + f, vm[f].as<std::string>());
}

// dem impact --resume CHECKPOINT: the checkpoint carries the bed and the impact's settings.
int resume(const po::variables_map& vm, std::ostream& out, std::ostream& err) {
  for (const char* f : {"bed", "velocity", "froude", "seed", "time-cap"})
    if (vm.count(f) && !vm[f].defaulted())
      throw InputError(std::string("--") + f + " cannot be given with --resume: the checkpoint carries the bed, "
                       "velocity, seed and time cap of the impact it continues");
  if (liggghts_engine(vm)) throw InputError("--engine = liggghts cannot be given with --resume: a checkpoint is the embedded engine's");
  format_flag(vm);
  const std::string path = vm["resume"].as<std::string>();
  util::OutputTransaction outputs;
  outputs.add_input("--resume", path);
  // Read first: a --resume that is no file is named as itself, not as the --checkpoint it also
  // defaults to.
  const dem::ImpactCheckpoint cp =
      parse_named(util::read_input_file(path, "--resume"), path, "--resume", dem::parse_checkpoint);
  declare_impact_outputs(vm, outputs);
  dem::ImpactOptions o;
  o.threads = threads_flag(vm);
  const dem::ImpactProgress& p = cp.impact;
  announce(err, cp.bed.scene, cp.bed.beads.size(), std::max(0.0, p.time_cap_s - cp.time_s), p.time_step_s,
           o.threads, "impact resumed (at most)");
  err << "regolith dem impact: resuming " << path << " (" << dem::status_name(p.status) << ") at t = " << rounded_number(cp.time_s, 4)
      << " s, step " << cp.contacts.steps << ", " << p.trace.size() << " samples\n";
  ProgressBar bar(err, show_progress(vm, err));
  o.progress = [&](double t, double cap, double z, double v) {
    bar.update(t / cap, "t " + rounded_number(t, 3) + " s, z " + rounded_number(z, 3) + " m, v " + rounded_number(v, 3) + " m/s");
  };
  InterruptGuard guard;
  o.interrupt = &g_interrupt;
  dem::ImpactResult r;
  try {
    r = dem::resume_impact(cp, o);
  } catch (const std::invalid_argument& e) {
    throw InputError("--resume = " + path + ": " + e.what());
  }
  bar.finish();
  return report_impact(vm, r, cp.bed, false, path, outputs, out, err);
}

int impact(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description desc("Options");
  desc.add_options()("help,h", "this help")
      ("bed", po::value<std::string>(), "bed file from regolith dem prepare")
      ("velocity", po::value<std::string>(), "impact speed v_c at first contact [m/s]")
      ("froude", po::value<std::string>(), "instead: Froude number v_c / sqrt(g D)")
      ("trace", po::value<std::string>(), "write the trace t,z,v,a (trace v1) to FILE.csv")
      ("seed", po::value<std::string>()->default_value("1"), "impact-point seed (within 2 bead diameters)")
      ("threads", po::value<std::string>()->default_value("0"), "worker threads (0: the cores not busy with other tasks when the run starts)")
      ("time-cap", po::value<std::string>(), "simulated time cap [s] (default max(10 sqrt(D/g), 3x predicted))")
      ("checkpoint", po::value<std::string>(), "write the final state (a resumable bed file v4) here")
      ("resume", po::value<std::string>(), "continue the impact of this checkpoint (instead of --bed ...)")
      ("quiet", "no progress bar")
      ("format", po::value<std::string>()->default_value("table"), "table, markdown, json or csv");
  add_engine_options(desc);
  po::variables_map vm;
  if (!parse_command_line("dem impact", args, desc, vm, err)) return kExitBadInput;
  if (vm.count("help")) {
    out << impact_usage() << desc << "\n";
    return kExitOk;
  }
  if (vm.count("resume")) return resume(vm, out, err);
  if (!vm.count("bed")) throw InputError("--bed is required (a bed file from regolith dem prepare)");
  if (liggghts_engine(vm) && vm.count("checkpoint"))
    throw InputError("--checkpoint cannot be given with --engine liggghts: a checkpoint is the embedded engine's "
                     "state (beads, springs, forces), which a LIGGGHTS run does not give back");
  if (vm.count("velocity") == vm.count("froude"))
    throw InputError("give exactly one of --velocity [m/s] and --froude");
  format_flag(vm);   // rejected before the run, not after it
  util::OutputTransaction outputs;
  outputs.add_input("--bed", vm["bed"].as<std::string>());
  declare_impact_outputs(vm, outputs);
  dem::ImpactOptions o;
  o.seed = seed_flag(vm);
  o.threads = threads_flag(vm);
  const dem::Bed bed = load_bed(vm["bed"].as<std::string>(), err);
  const double g = bed.gravity_mps2, D = bed.scene.projectile_diameter_m;
  if (vm.count("velocity")) {
    o.velocity_mps = number(vm, "velocity");
    if (!(o.velocity_mps >= 0.0 && o.velocity_mps <= 50.0))
      throw InputError("--velocity = " + vm["velocity"].as<std::string>() + " is out of range: [0, 50] m/s");
  } else {
    const double fr = number(vm, "froude");
    if (!(fr >= 0.0 && fr <= 20.0)) throw InputError("--froude = " + vm["froude"].as<std::string>() + " is out of range: [0, 20]");
    o.velocity_mps = fr * std::sqrt(g * D);
  }
  if (vm.count("time-cap")) o.time_cap_s = positive(vm, "time-cap", "s");
  const double dt = dem::time_step_s(bed.scene, o.velocity_mps);
  const double cap_guess = o.time_cap_s > 0 ? o.time_cap_s : 10.0 * std::sqrt(D / g);
  const bool lig = liggghts_engine(vm);
  const std::optional<dem::LiggghtsOptions> lig_opt =
      lig ? std::optional(liggghts_options(vm, vm["bed"].as<std::string>() + ".liggghts")) : std::nullopt;
  announce(err, bed.scene, bed.beads.size(), cap_guess, dt, o.threads, "impact (at most)", lig_opt);
  ProgressBar bar(err, show_progress(vm, err));
  o.progress = [&](double t, double cap, double z, double v) {
    bar.update(t / cap, "t " + rounded_number(t, 3) + " s, z " + rounded_number(z, 3) + " m, v " + rounded_number(v, 3) + " m/s");
  };
  InterruptGuard guard;
  o.interrupt = &g_interrupt;
  dem::ImpactResult r;
  if (lig) {
    const dem::LiggghtsOptions& lo = *lig_opt;
    try {
      r = dem::liggghts_impact(bed, o, lo);
    } catch (const dem::LiggghtsError& e) {
      err << "regolith dem impact: " << e.what() << '\n';
      return kExitInternal;
    }
    if (lo.write_only) {
      announce_written(out, lo, "impact.in", "regolith dem impact" + without_write_only(args));
      return kExitOk;
    }
  } else {
    r = dem::run_impact(bed, o);
  }
  bar.finish();
  return report_impact(vm, r, bed, lig, vm["bed"].as<std::string>() + ".checkpoint", outputs, out, err);
}

// Trace, checkpoint and report of a finished, stopped or interrupted impact, new or resumed.
int report_impact(const po::variables_map& vm, const dem::ImpactResult& r, const dem::Bed& bed, bool lig,
                  const std::string& interrupt_checkpoint, util::OutputTransaction& outputs,
                  std::ostream& out, std::ostream& err) {
  const Format fmt = format_flag(vm);
  // One trace text: the file --trace writes and what the telemetry layer measures.
  const std::string trace_text = dem_trace_text(r, lig);
  if (vm.count("trace")) outputs.stage(vm["trace"].as<std::string>(), trace_text);
  std::string checkpoint;
  if (vm.count("checkpoint")) {
    checkpoint = vm["checkpoint"].as<std::string>();
  } else if (r.status == dem::ImpactStatus::interrupted) {
    // The documented checkpoint of an interrupted run, beside the bed (a resumed run writes
    // back to the checkpoint it continued).
    checkpoint = interrupt_checkpoint;
    outputs.declare("interrupt checkpoint", checkpoint, /*may_replace_input=*/true);
  }
  if (!checkpoint.empty() && r.checkpoint) outputs.stage(checkpoint, dem::serialize_checkpoint(*r.checkpoint));
  outputs.commit();
  const DemTraceMeasurement m =
      measure_dem_trace(r, trace_text, vm.count("trace") ? vm["trace"].as<std::string>() : "the impact's trace");
  Json j = impact_json(r, m, bed);
  if (lig) {
    j["method"] = "LIGGGHTS 3.8 (Hertz, tangential history, rolling friction cdt; end: v* < 1e-2 after the speed peak)";
    j["engine"] = "liggghts";
  }
  print_report(j, fmt, {"messages"}, out);   // the messages go to stderr below
  for (const std::string& line : m.caveats.messages()) err << "warning: " << line << '\n';
  if (r.status == dem::ImpactStatus::interrupted) {
    err << "regolith dem impact: interrupted at t = " << rounded_number(r.checkpoint ? r.checkpoint->time_s : r.trace.back().t, 4)
        << " s; trace and checkpoint " << checkpoint << " hold the state there"
        << (lig ? "" : "; regolith dem impact --resume " + checkpoint + " continues it") << "\n";
    return kExitInterrupted;
  }
  if (r.status == dem::ImpactStatus::time_cap) err << "warning: the time cap was reached before v* < 1e-2\n";
  return kExitOk;
}

// --- sweep ----------------------------------------------------------------------------------

std::vector<double> parse_range(const std::string& flag, const std::string& text) {
  const SweepText t = split_sweep(flag, text);
  const double lo = parse_flag_number(flag, t.lo), hi = parse_flag_number(flag, t.hi);
  if (!(lo >= 0.0 && hi >= lo && hi <= 20.0))
    throw InputError("--" + flag + " = " + text + " is out of range: 0 <= LO <= HI <= 20, N an integer in [1, 1000]");
  return sweep_values(flag, text, lo, hi, t.n, 1, 1000);
}

std::vector<double> parse_list(const std::string& flag, const std::string& text) {
  std::vector<double> v;
  std::istringstream in(text);
  std::string cell;
  while (std::getline(in, cell, ',')) {
    const double g = parse_flag_number(flag, cell);
    if (!(g > 0.0 && g <= 100.0)) throw InputError("--" + flag + " = " + cell + " is out of range: (0, 100] m/s^2");
    v.push_back(g);
  }
  if (v.empty()) throw InputError("--" + flag + " is empty: give G1,G2,...");
  return v;
}

int sweep(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description desc("Options");
  desc.add_options()("help,h", "this help")
      ("froude", po::value<std::string>()->default_value("0:10:11"), "Froude numbers LO:HI:N")
      ("gravity", po::value<std::string>()->default_value("9.81"), "gravities G1,G2,... [m/s^2]: one bed each")
      ("out", po::value<std::string>(), "CSV file to write (default: stdout)")
      ("bed-dir", po::value<std::string>(), "keep each gravity's bed file in this folder")
      ("seed", po::value<std::string>()->default_value("1"), "bed seed; impact i uses seed + i")
      ("threads", po::value<std::string>()->default_value("0"), "worker threads (0: the cores not busy with other tasks when the run starts)")
      ("max-stage-time", po::value<std::string>()->default_value("5"),
       "simulated time cap of each bed's settling or relaxation stage [s] (as in dem prepare)")
      ("quiet", "no progress bar");
  add_scene_options(desc);
  po::variables_map vm;
  if (!parse_command_line("dem sweep", args, desc, vm, err)) return kExitBadInput;
  if (vm.count("help")) {
    out << "Usage: regolith dem sweep --froude LO:HI:N --gravity G1,G2 [--scene auto|small|paper] [--out FILE.csv]\n\n"
           "Prepares one bed per gravity (auto: sized for the largest Fr) and runs one impact per Froude\n"
           "number on it. CSV columns: fr, z_stop_over_d, gravity_mps2, t_stop_scaled, z_stop [m],\n"
           "t_stop [s], a_peak [m/s^2], velocity_mps, diameter_m, mass_kg, status, seed, beads, method,\n"
           "flags, extraction; ready for calibration against the forward model. z_stop, t_stop and\n"
           "a_peak are measured from each trace by the telemetry layer, as in dem impact; a cell is\n"
           "empty where it reports none (flags: truncated, unmeasured).\n\n"
           "Example:\n"
           "  regolith dem sweep --froude 0:10:11 --gravity 9.81,0.1 --scene small --out sweep.csv\n\n"
        << desc << "\n";
    return kExitOk;
  }
  const std::vector<double> frs = parse_range("froude", vm["froude"].as<std::string>());
  const std::vector<double> gs = parse_list("gravity", vm["gravity"].as<std::string>());
  const std::uint64_t seed = seed_flag(vm);
  const int threads = threads_flag(vm);
  const double max_stage_time_s = positive(vm, "max-stage-time", "s");
  // Every file the sweep writes, checked before the first bed is made.
  util::OutputTransaction outputs;
  auto bed_path = [&](double g) {
    return vm["bed-dir"].as<std::string>() + "/bed_g" + exact_number(g) + ".bed";
  };
  if (vm.count("out")) outputs.declare("--out", vm["out"].as<std::string>());
  if (vm.count("bed-dir"))
    for (double g : gs) outputs.declare("--bed-dir", bed_path(g));
  std::string csv = "fr,z_stop_over_d,gravity_mps2,t_stop_scaled,z_stop,t_stop,a_peak,velocity_mps,diameter_m,mass_kg,status,seed,beads,method,flags,extraction\n";
  ProgressBar bar(err, show_progress(vm, err));
  InterruptGuard guard;
  for (double g : gs) {
    // Auto scenes are sized for the sweep's largest Froude number.
    SceneChoice sc = scene_from_flags(vm, g);
    if (sc.sizing) {
      const dem::SceneSizing sz = dem::size_scene(sc.scene, g, frs.back());
      if (!vm.count("container-diameter")) sc.scene.container_diameter_m = sz.container_diameter_m;
      if (!vm.count("bed-depth")) sc.scene.bed_depth_m = sz.bed_depth_m;
    }
    dem::PrepareOptions po_;
    po_.gravity_mps2 = g;
    po_.seed = seed;
    po_.threads = threads;
    po_.max_settle_time_s = max_stage_time_s;
    po_.interrupt = &g_interrupt;
    po_.progress = [&](const std::string& phase, double f) { bar.update(f, "bed g " + rounded_number(g, 3) + ": " + phase); };
    announce(err, sc.scene, sc.scene.bead_count(), prepare_time_estimate_s(sc.scene, po_), dem::time_step_s(sc.scene, 1.0),
             threads, "sweep bed");
    const dem::Bed bed = dem::prepare_bed(sc.scene, po_);
    bar.finish();
    if (bed.interrupted) break;
    if (vm.count("bed-dir")) outputs.stage(bed_path(g), dem::serialize_bed(bed));
    for (std::size_t i = 0; i < frs.size(); ++i) {
      dem::ImpactOptions o;
      o.velocity_mps = frs[i] * std::sqrt(g * sc.scene.projectile_diameter_m);
      o.seed = seed + i;
      o.threads = threads;
      o.interrupt = &g_interrupt;
      o.progress = [&](double t, double cap, double, double) {
        bar.update(t / cap, "g " + rounded_number(g, 3) + ", Fr " + rounded_number(frs[i], 3));
      };
      const dem::ImpactResult r = dem::run_impact(bed, o);
      bar.finish();
      if (r.status == dem::ImpactStatus::interrupted) break;
      const double D = r.diameter_m;
      const DemTraceMeasurement m = measure_dem_trace(
          r, dem_trace_text(r, false), "impact Fr " + exact_number(frs[i]) + " at g " + exact_number(g));
      // An empty cell where the telemetry layer reports no value (the flags column says why).
      auto scaled = [](const std::optional<double>& x, double unit) {
        return x ? std::optional<double>(*x / unit) : std::nullopt;
      };
      std::string row;
      append_exact_number(row, r.froude);
      for (const std::optional<double>& v :
           {scaled(m.z_stop_m, D), std::optional<double>(g), scaled(m.t_stop_s, std::sqrt(D / g)), m.z_stop_m,
            m.t_stop_s, m.a_peak_mps2, std::optional<double>(r.velocity_mps), std::optional<double>(D),
            std::optional<double>(r.mass_kg)}) {
        row += ',';
        if (v) append_exact_number(row, *v);
      }
      const std::string flags = m.caveats.joined_flags(";");
      row += "," + std::string(dem::status_name(r.status)) + "," + std::to_string(o.seed) + "," + std::to_string(bed.beads.size()) +
             ",embedded DEM scene " + sc.scene.name + "," + csv_field(flags) + "," + csv_field(m.extraction) + "\n";
      csv += row;
      for (const std::string& line : m.caveats.messages())
        err << "warning: g " << rounded_number(g, 4) << ", Fr " << rounded_number(frs[i], 4) << ": " << line << '\n';
    }
    if (g_interrupt.load()) break;
  }
  if (vm.count("out")) outputs.stage(vm["out"].as<std::string>(), csv);
  else out << csv;
  outputs.commit();
  if (g_interrupt.load()) {
    err << "regolith dem sweep: interrupted; the rows written are the impacts that finished\n";
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

int dem_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const char* usage =
      "Usage: regolith dem prepare|impact|sweep [OPTIONS]   (regolith dem SUBCOMMAND --help)\n\n"
      "Embedded soft-sphere DEM for validation scenes (docs/dem.md):\n"
      "  prepare   settle a bed of glass beads at 1 g, relax it to the target gravity, write a bed file\n"
      "  impact    one impact on a bed: z_stop, t_stop, a_peak and a trace (trace v1)\n"
      "  sweep     beds at several gravities, impacts over a Froude range: a CSV for calibration\n\n"
      "Example:\n"
      "  regolith dem prepare --gravity 9.81 --scene small --out small.bed\n"
      "  regolith dem impact --bed small.bed --froude 1 --trace impact.csv --format json\n";
  if (args.empty()) {
    err << usage;
    return kExitBadInput;
  }
  const std::string sub = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (sub == "--help" || sub == "-h" || sub == "help") {
    out << usage;
    return kExitOk;
  }
  if (sub == "prepare") return prepare(rest, out, err);
  if (sub == "impact") return impact(rest, out, err);
  if (sub == "sweep") return sweep(rest, out, err);
  throw InputError("dem subcommand = " + sub + " is unknown: prepare, impact or sweep");
}

}  // namespace regolith::cli
