#include "regolith/dem/bed.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <functional>
#include <istream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

namespace regolith::dem {

const char* status_name(ImpactStatus s) {
  switch (s) {
    case ImpactStatus::stopped: return "stopped";
    case ImpactStatus::time_cap: return "time_cap";
    case ImpactStatus::interrupted: return "interrupted";
    case ImpactStatus::written: return "written";
  }
  return "?";
}

std::optional<ImpactStatus> status_named(std::string_view name) {
  for (ImpactStatus s : {ImpactStatus::stopped, ImpactStatus::time_cap, ImpactStatus::interrupted,
                         ImpactStatus::written})
    if (name == status_name(s)) return s;
  return std::nullopt;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

double mean_bead_mass(const Scene& s) {
  const double r = 0.5 * s.bead_diameter_m;
  return s.contact.bead.density_kgpm3 * 4.0 / 3.0 * kPi * r * r * r;
}

}  // namespace

InsertionRegion insertion_region(const Scene& s) {
  const double d = s.bead_diameter_m, d_max = d * (1.0 + s.bead_size_spread);
  InsertionRegion g;
  g.radius_m = 0.5 * s.container_diameter_m - 0.6 * d_max;
  const double v_beads = static_cast<double>(s.bead_count()) * kPi / 6.0 * d * d * d *
                         (1.0 + s.bead_size_spread * s.bead_size_spread);
  g.z_lo_m = 0.6 * d_max;
  // A fifth of the region: the centres, which keep a radius from its walls, see about 0.8 of
  // its volume in a 12 cm container, so the last beads still find a place in a few tries.
  g.z_hi_m = g.z_lo_m + v_beads / (0.2 * kPi * g.radius_m * g.radius_m);
  return g;
}

Beads insert_beads(const Scene& s, std::uint64_t seed) {
  // Random sequential insertion with a hash grid of cells one largest diameter wide: each new
  // bead is checked against the beads of the 27 cells around it. Written here because it is a
  // dozen lines over the engine's own types; LIGGGHTS's insert/pack does the same in its deck.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const InsertionRegion g = insertion_region(s);
  const std::size_t count = s.bead_count();
  const double d_max = s.bead_diameter_m * (1.0 + s.bead_size_spread);
  const double cell = d_max;
  const int nxy = static_cast<int>(2.0 * g.radius_m / cell) + 3;
  const int nz = static_cast<int>((g.z_hi_m - g.z_lo_m) / cell) + 3;
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nxy) * nxy * nz);
  auto cell_of = [&](double x, double y, double z, int& cx, int& cy, int& cz) {
    cx = static_cast<int>((x + g.radius_m) / cell) + 1;
    cy = static_cast<int>((y + g.radius_m) / cell) + 1;
    cz = static_cast<int>((z - g.z_lo_m) / cell) + 1;
  };
  Beads b;
  for (std::size_t n = 0; n < count; ++n) {
    const double r = 0.5 * s.bead_diameter_m * (1.0 + s.bead_size_spread * (2.0 * u(rng) - 1.0));
    bool placed = false;
    for (int attempt = 0; attempt < 500 && !placed; ++attempt) {
      // Uniform in the disc the centre may take (the bead inside the region), and in height.
      const double rho = (g.radius_m - r) * std::sqrt(u(rng)), phi = 2.0 * kPi * u(rng);
      const double x = rho * std::cos(phi), y = rho * std::sin(phi);
      const double z = g.z_lo_m + r + (g.z_hi_m - g.z_lo_m - 2.0 * r) * u(rng);
      int cx, cy, cz;
      cell_of(x, y, z, cx, cy, cz);
      bool free = true;
      for (int dz = -1; dz <= 1 && free; ++dz)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dx = -1; dx <= 1 && free; ++dx)
            for (std::uint32_t j : grid[(static_cast<std::size_t>(cz + dz) * nxy + (cy + dy)) * nxy + (cx + dx)]) {
              const double ex = x - b.x[j], ey = y - b.y[j], ez = z - b.z[j], rs = r + b.r[j];
              if (ex * ex + ey * ey + ez * ez < rs * rs) {
                free = false;
                break;
              }
            }
      if (!free) continue;
      grid[(static_cast<std::size_t>(cz) * nxy + cy) * nxy + cx].push_back(static_cast<std::uint32_t>(b.size()));
      b.add({x, y, z}, r);
      placed = true;
    }
    if (!placed)
      throw std::runtime_error("bead insertion: no free place for bead " + std::to_string(n + 1) + " of " +
                               std::to_string(count) + " in 500 tries");
  }
  // Number the beads cell by cell (layer, row, column), as a lattice would: neighbours in space are
  // then near in memory, which the force loops need (in insertion order they are scattered over
  // the whole bed, and two threads run no faster than one, waiting on memory). The cloud falls
  // as a whole, so the order stays local in the settled bed.
  std::vector<std::pair<std::size_t, std::uint32_t>> key(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    int cx, cy, cz;
    cell_of(b.x[i], b.y[i], b.z[i], cx, cy, cz);
    key[i] = {(static_cast<std::size_t>(cz) * nxy + cy) * nxy + cx, static_cast<std::uint32_t>(i)};
  }
  std::sort(key.begin(), key.end());
  Beads sorted;
  for (const auto& [k, i] : key) sorted.add({b.x[i], b.y[i], b.z[i]}, b.r[i]);
  return sorted;
}

BedMeasures measure_bed(const Scene& s, const Beads& b) {
  BedMeasures m;
  const double d = s.bead_diameter_m, rc = 0.5 * s.container_diameter_m;
  std::map<std::pair<int, int>, double> tops;
  for (std::size_t i = 0; i < b.size(); ++i) {
    m.surface_top_m = std::max(m.surface_top_m, b.z[i] + b.r[i]);
    if (std::hypot(b.x[i], b.y[i]) > rc - d) continue;
    const auto key = std::pair{static_cast<int>(std::floor(b.x[i] / d)), static_cast<int>(std::floor(b.y[i] / d))};
    auto& t = tops[key];
    t = std::max(t, b.z[i] + b.r[i]);
  }
  double sum = 0.0;
  for (const auto& [k, t] : tops) sum += t;
  m.surface_mean_m = tops.empty() ? m.surface_top_m : sum / static_cast<double>(tops.size());
  // Packing: bead volume with centres inside the inner cylinder, over its volume.
  const double r_in = rc - 2.0 * d, z_lo = 2.0 * d, z_hi = m.surface_mean_m - 2.0 * d;
  if (r_in > d && z_hi > z_lo + d) {
    double v = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i)
      if (std::hypot(b.x[i], b.y[i]) < r_in && b.z[i] > z_lo && b.z[i] < z_hi)
        v += 4.0 / 3.0 * kPi * b.r[i] * b.r[i] * b.r[i];
    m.packing_fraction = v / (kPi * r_in * r_in * (z_hi - z_lo));
  }
  return m;
}

std::string PrepareOptions::check() const {
  if (!(gravity_mps2 > 0.0 && std::isfinite(gravity_mps2))) return "gravity_mps2 must be finite and > 0";
  if (!(settle_gravity_mps2 > 0.0 && std::isfinite(settle_gravity_mps2)))
    return "settle_gravity_mps2 must be finite and > 0";
  if (!(kinetic_threshold > 0.0) || !(relax_kinetic_threshold > 0.0))
    return "kinetic_threshold and relax_kinetic_threshold must be > 0";
  if (!(stage_factor > 1.0)) return "stage_factor must be > 1";
  // A bound far above any preparation (9.81 to 1e-6 m/s^2 by a factor 3 is 15 stages), so that a
  // stage factor a hair above 1 cannot ask for billions of stages.
  if (!(std::abs(std::log(settle_gravity_mps2 / gravity_mps2)) / std::log(stage_factor) <= 1000.0))
    return "stage_factor must take settle_gravity_mps2 to gravity_mps2 in at most 1000 stages";
  if (!(max_settle_time_s > 0.0)) return "max_settle_time_s must be > 0";
  if (threads < 0) return "threads must be >= 0";
  return "";
}

double relaxation_stage_min_s(const Scene& s, double gravity_mps2) {
  return 3.0 * std::sqrt(s.bead_diameter_m / gravity_mps2);
}

namespace {

SimulationOptions preparation_options(const Scene& s, double gravity_mps2, int threads) {
  SimulationOptions so;
  so.gravity_mps2 = gravity_mps2;
  so.time_step_s = time_step_s(s, 1.0);
  so.skin_m = s.skin_ratio * s.bead_diameter_m;
  so.threads = threads;
  return so;
}

// The stages from where `p` stands to the end. A stage's state is only looked at between two
// chunks: there it ends (settled, or at its time cap), or is checkpointed, or runs one more chunk.
// A checkpoint taken there holds everything the next decision depends on, so that a resumed run
// takes every decision, and so every step, of the run never interrupted.
Bed run_stages(const Scene& s, Bed bed, Simulation& sim, PrepareProgress p, bool stage_begun,
               const PrepareOptions& opt) {
  using clock = std::chrono::steady_clock;
  const auto started = clock::now();
  auto last_checkpoint = started;
  const double wall_before = p.wall_s;
  const std::vector<double> stages = preparation_stages(p.settle_gravity_mps2, bed.gravity_mps2, p.stage_factor);
  const double m_bead = mean_bead_mass(s);
  const std::size_t n = sim.beads().size();
  const std::int64_t chunk = 200;
  auto checkpoint = [&] {
    const SimulationState st = sim.export_state();
    PrepareCheckpoint c;
    c.bed = bed;
    c.bed.method = "preparation in progress: stage " + std::to_string(p.stage + 1) + " of " +
                   std::to_string(stages.size());
    c.bed.beads = st.beads;
    c.bed.settled = p.settled;
    c.bed.settle_time_s = st.time_s;
    c.bed.steps = sim.steps();
    c.bed.measures = measure_bed(s, st.beads);
    c.bed.measures.mean_overlap_ratio = sim.mean_overlap_ratio();
    c.time_s = st.time_s;
    c.contacts = st.contacts;
    c.prepare = p;
    c.prepare.wall_s = wall_before + std::chrono::duration<double>(clock::now() - started).count();
    opt.checkpoint(c);
  };
  for (; p.stage < static_cast<int>(stages.size()); ++p.stage, stage_begun = false) {
    const int st = p.stage;
    const double g = stages[static_cast<std::size_t>(st)];
    sim.set_gravity(g);
    const double threshold = (st == 0 ? p.kinetic_threshold : p.relax_kinetic_threshold) *
                             static_cast<double>(n) * m_bead * g * s.bead_diameter_m;
    if (!stage_begun) {
      // At least the time to fall the inserted column's height (first stage) or a few grain
      // free-fall times (relaxation stages), so that a momentarily still bed is not taken as settled.
      const double top = measure_bed(s, sim.beads()).surface_top_m;
      p.stage_min_s = st == 0 ? std::sqrt(2.0 * top / g) : relaxation_stage_min_s(s, g);
      p.stage_start_s = sim.time_s();
    }
    bool ok = false;
    while (true) {
      const double elapsed = sim.time_s() - p.stage_start_s;
      // stage_min_s > 0: a stage runs at least one chunk before its first test.
      if (elapsed >= p.stage_min_s && sim.bead_kinetic_energy_J() < threshold) {
        ok = true;
        break;
      }
      if (!(elapsed < p.max_settle_time_s)) break;
      if (opt.interrupt && opt.interrupt->load()) {
        bed.interrupted = true;
        if (opt.checkpoint) checkpoint();
        break;
      }
      if (opt.checkpoint && opt.checkpoint_interval_s > 0.0 &&
          std::chrono::duration<double>(clock::now() - last_checkpoint).count() >= opt.checkpoint_interval_s) {
        checkpoint();
        last_checkpoint = clock::now();
      }
      sim.run(chunk);
      if (opt.progress)
        opt.progress("stage " + std::to_string(st + 1) + "/" + std::to_string(stages.size()) + " g " +
                         shortest_number(g),
                     std::min(1.0, (sim.time_s() - p.stage_start_s) / std::max(p.stage_min_s, 1e-9)));
    }
    if (bed.interrupted) break;
    // The energy is a sum over the beads; it changes no state, so the steps stay those of a run
    // that never recorded it.
    p.done.push_back({g, sim.time_s() - p.stage_start_s, sim.bead_kinetic_energy_J() / threshold, !ok});
    p.settled = p.settled && ok;
  }
  // An interrupted bed is the consistent state at the interruption, never settled.
  bed.settled = p.settled && !bed.interrupted;
  bed.beads = sim.beads();
  // Velocities of a settled bed are noise at the threshold: start impacts from rest.
  std::fill(bed.beads.vx.begin(), bed.beads.vx.end(), 0.0);
  std::fill(bed.beads.vy.begin(), bed.beads.vy.end(), 0.0);
  std::fill(bed.beads.vz.begin(), bed.beads.vz.end(), 0.0);
  std::fill(bed.beads.wx.begin(), bed.beads.wx.end(), 0.0);
  std::fill(bed.beads.wy.begin(), bed.beads.wy.end(), 0.0);
  std::fill(bed.beads.wz.begin(), bed.beads.wz.end(), 0.0);
  bed.settle_time_s = sim.time_s();
  bed.steps = sim.steps();
  bed.measures = measure_bed(s, bed.beads);
  bed.measures.mean_overlap_ratio = sim.mean_overlap_ratio();
  std::ostringstream m;
  m << "random insertion (seed " << bed.seed << "), settled at " << shortest_number(p.settle_gravity_mps2)
    << " m/s^2, relaxed in " << stages.size() - 1 << " stage(s) to " << shortest_number(bed.gravity_mps2) << " m/s^2";
  if (bed.interrupted) m << " (interrupted in stage " << p.stage + 1 << " of " << stages.size() << ")";
  bed.method = m.str();
  bed.wall_s = wall_before + std::chrono::duration<double>(clock::now() - started).count();
  bed.segments = p.segments;
  bed.stages = p.done;
  return bed;
}

PrepareOptions physics_of(const PrepareProgress& p, double gravity_mps2) {
  PrepareOptions o;
  o.gravity_mps2 = gravity_mps2;
  o.settle_gravity_mps2 = p.settle_gravity_mps2;
  o.kinetic_threshold = p.kinetic_threshold;
  o.relax_kinetic_threshold = p.relax_kinetic_threshold;
  o.stage_factor = p.stage_factor;
  o.max_settle_time_s = p.max_settle_time_s;
  return o;
}

}  // namespace

std::vector<double> preparation_stages(double settle_g, double target_g, double factor) {
  const double ratio = settle_g / target_g;
  const double count = std::ceil(std::abs(std::log(ratio)) / std::log(factor));
  if (!(settle_g > 0.0 && target_g > 0.0 && factor > 1.0 && count <= 1000.0))
    throw std::invalid_argument("preparation stages: gravities must be > 0 and the factor > 1, at most 1000 stages");
  std::vector<double> stages{settle_g};
  if (std::abs(std::log(ratio)) > 1e-12) {
    const int k = std::max(1, static_cast<int>(count));
    for (int i = 1; i <= k; ++i) stages.push_back(settle_g * std::pow(ratio, -static_cast<double>(i) / k));
  }
  return stages;
}

Bed prepare_bed(const Scene& s, const PrepareOptions& opt) {
  if (auto e = s.check(); !e.empty()) throw std::invalid_argument(e);
  if (auto e = opt.check(); !e.empty()) throw std::invalid_argument("prepare options: " + e);
  Bed bed;
  bed.scene = s;
  bed.gravity_mps2 = opt.gravity_mps2;
  bed.seed = opt.seed;
  Simulation sim(s.contact, Container{0.5 * s.container_diameter_m, true}, insert_beads(s, opt.seed), {},
                 preparation_options(s, opt.settle_gravity_mps2, opt.threads));
  PrepareProgress p;
  p.settle_gravity_mps2 = opt.settle_gravity_mps2;
  p.kinetic_threshold = opt.kinetic_threshold;
  p.relax_kinetic_threshold = opt.relax_kinetic_threshold;
  p.stage_factor = opt.stage_factor;
  p.max_settle_time_s = opt.max_settle_time_s;
  return run_stages(s, std::move(bed), sim, p, /*stage_begun=*/false, opt);
}

Bed resume_preparation(const PrepareCheckpoint& c, const PrepareOptions& opt) {
  const Scene& s = c.bed.scene;
  const PrepareProgress& p = c.prepare;
  if (auto e = s.check(); !e.empty()) throw std::invalid_argument(e);
  const PrepareOptions physics = physics_of(p, c.bed.gravity_mps2);
  if (auto e = physics.check(); !e.empty()) throw std::invalid_argument("preparation checkpoint: " + e);
  if (opt.threads < 0) throw std::invalid_argument("prepare options: threads must be >= 0");
  const std::vector<double> stages = preparation_stages(p.settle_gravity_mps2, c.bed.gravity_mps2, p.stage_factor);
  if (!(p.stage >= 0 && static_cast<std::size_t>(p.stage) < stages.size()))
    throw std::invalid_argument("preparation checkpoint: stage " + std::to_string(p.stage) + " is not in [0, " +
                                std::to_string(stages.size()) + ")");
  if (!(p.stage_start_s >= 0.0 && p.stage_start_s <= c.time_s && p.stage_min_s > 0.0 && p.segments >= 1 &&
        p.wall_s >= 0.0))
    throw std::invalid_argument("preparation checkpoint: the stage's start must lie in [0, time_s], its minimum "
                                "time be > 0, segments >= 1 and wall_s >= 0");
  // Fewer: a version 5 file written before the record was kept.
  if (p.done.size() > static_cast<std::size_t>(p.stage))
    throw std::invalid_argument("preparation checkpoint: " + std::to_string(p.done.size()) +
                                " finished stages recorded in stage " + std::to_string(p.stage + 1));
  if (c.bed.beads.size() != c.bed.scene.bead_count())
    throw std::invalid_argument("preparation checkpoint: " + std::to_string(c.bed.beads.size()) +
                                " beads, the scene has " + std::to_string(c.bed.scene.bead_count()));
  SimulationState state;
  state.beads = c.bed.beads;
  state.time_s = c.time_s;
  state.contacts = c.contacts;
  // The gravity of the stage in progress; run_stages sets it again.
  const double g = stages[static_cast<std::size_t>(p.stage)];
  Simulation sim(s.contact, Container{0.5 * s.container_diameter_m, true}, state,
                 preparation_options(s, g, opt.threads));
  Bed bed = c.bed;
  bed.interrupted = false;
  PrepareProgress next = p;
  next.segments = p.segments + 1;
  return run_stages(s, std::move(bed), sim, next, /*stage_begun=*/true, opt);
}

std::string shortest_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

namespace {
std::uint64_t fnv1a64_from(std::uint64_t h, std::string_view s) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;   // the 64-bit FNV prime
  }
  return h;
}
}  // namespace

std::uint64_t fnv1a64(std::string_view s) { return fnv1a64_from(14695981039346656037ull, s); }

std::uint64_t bed_checksum(std::string_view body, int version) {
  // Versions 1 and 2 were written with a mistyped offset basis (a digit short); they keep it so
  // that their files still read.
  return fnv1a64_from(version <= 2 ? 1469598103934665603ull : 14695981039346656037ull, body);
}

namespace {

const char* kMagic = "# regolith dem bed v";

// Every number of a bed file is finite: the writer never writes inf or nan, and a bead at
// infinity or with a NaN coordinate would only fail much later, inside the engine.
double parse_num(const std::string& key, const std::string& text) {
  double v = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() || text.empty())
    throw std::runtime_error("bed file: " + key + " = '" + text + "' is not a number");
  if (!std::isfinite(v)) throw std::runtime_error("bed file: " + key + " = " + text + " is not finite");
  return v;
}

// A count or a step number: a whole number in [lo, hi].
std::int64_t parse_whole(const std::string& key, const std::string& text, double lo, double hi) {
  const double v = parse_num(key, text);
  if (!(v >= lo && v <= hi && v == std::floor(v)))
    throw std::runtime_error("bed file: " + key + " = " + text + " is out of range: a whole number in [" +
                             shortest_number(lo) + ", " + shortest_number(hi) + "]");
  return static_cast<std::int64_t>(v);
}

std::uint64_t parse_u64(const std::string& key, const std::string& text) {
  std::uint64_t v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size())
    throw std::runtime_error("bed file: " + key + " = '" + text + "' is not a non-negative integer");
  return v;
}

std::string joined(std::initializer_list<double> v) {
  std::string out;
  for (double x : v) out += (out.empty() ? "" : ",") + shortest_number(x);
  return out;
}

// "a,b,c" into exactly `count` numbers.
std::vector<double> numbers(const std::string& what, const std::string& text, std::size_t count) {
  std::vector<double> v;
  std::size_t at = 0;
  while (true) {
    const std::size_t end = std::min(text.find(',', at), text.size());
    v.push_back(parse_num(what, text.substr(at, end - at)));
    if (end == text.size()) break;
    at = end + 1;
  }
  if (v.size() != count)
    throw std::runtime_error("bed file: " + what + " has " + std::to_string(v.size()) + " numbers, needs " +
                             std::to_string(count));
  return v;
}

std::uint32_t bead_index(const std::string& what, double v, std::size_t beads) {
  if (!(v >= 0.0 && v < static_cast<double>(beads) && v == std::floor(v)))
    throw std::runtime_error("bed file: " + what + ": bead index " + shortest_number(v) + " is not in [0, " +
                             std::to_string(beads) + ")");
  return static_cast<std::uint32_t>(v);
}

// Version 2 sections after the bead rows: "NAME = COUNT", a header line, COUNT rows.
void write_section(std::string& body, const std::string& name, const std::string& header, std::size_t count,
                   const std::function<void(std::size_t, std::string&)>& row) {
  body += name + " = " + std::to_string(count) + "\n" + header + "\n";
  for (std::size_t k = 0; k < count; ++k) {
    row(k, body);
    body += '\n';
  }
}

void read_section(std::istream& in, const std::string& name, const std::string& header, std::size_t columns,
                  const std::function<void(const std::vector<double>&, const std::string& what)>& row) {
  std::string line;
  if (!std::getline(in, line) || line.rfind(name + " = ", 0) != 0)
    throw std::runtime_error("bed file: section '" + name + " = N' missing (a version 2 checkpoint has it)");
  const double count = parse_num(name, line.substr(name.size() + 3));
  if (!(count >= 0.0 && count <= 4e9 && count == std::floor(count)))
    throw std::runtime_error("bed file: '" + line + "' is not a row count in [0, 4e9]");
  if (!std::getline(in, line) || line != header)
    throw std::runtime_error("bed file: " + name + " header '" + header + "' missing");
  for (std::size_t k = 0; k < static_cast<std::size_t>(count); ++k) {
    const std::string what = name + " row " + std::to_string(k + 1);
    if (!std::getline(in, line))
      throw std::runtime_error("bed file: " + name + ": " + shortest_number(count) + " rows announced, " +
                               std::to_string(k) + " found");
    row(numbers(what, line, columns), what);
  }
}

void write_springs(std::string& body, const std::string& name, const std::vector<BeadSpring>& v) {
  write_section(body, name, "i,xi_x,xi_y,xi_z", v.size(), [&](std::size_t k, std::string& out) {
    out += std::to_string(v[k].i) + "," + joined({v[k].xi.x, v[k].xi.y, v[k].xi.z});
  });
}

void read_springs(std::istream& in, const std::string& name, std::size_t beads, std::vector<BeadSpring>& v) {
  read_section(in, name, "i,xi_x,xi_y,xi_z", 4, [&](const std::vector<double>& x, const std::string& what) {
    v.push_back({bead_index(what, x[0], beads), {x[1], x[2], x[3]}});
  });
}

// Geometry bounds that keep the engine's arithmetic in range (its cell grid is sized from the
// bed's extent in bead diameters); far beyond any scene the DEM is meant for.
constexpr double kMaxBeads = 1e7;                // 15 GB of engine state
constexpr double kMinBeadDiameterM = 1e-5, kMaxBeadDiameterM = 10.0;
constexpr double kMaxContainerBeads = 1e4;       // container diameter in bead diameters
constexpr double kMaxHeightBeads = 1e5;          // bead height above the floor, in bead diameters
// A soft-sphere contact stays within a few per cent of a radius (docs/dem.md: mean overlaps
// below 1e-2 of a diameter); a bead that overlaps a neighbour, the floor or the wall by a fifth of
// its radius was never simulated there (a duplicated row overlaps by all of it).
constexpr double kMaxOverlapRatio = 0.2;
// Far above any speed of a slow impact (the engine is sized for v_c of a few m/s): beyond it a
// bead crosses its own radius in a few steps and the contact forces lose their meaning.
constexpr double kMaxSpeedMps = 1e3;

std::string without_cr(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i)
    if (!(text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n')) out += text[i];
  return out;
}

// A line quoted in a message: control bytes shown as \xNN, and cut after 80 characters.
std::string printable(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < 80; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += s[i];
    }
  }
  if (s.size() > 80) out += "...";
  return out;
}

void check_scene_scale(const Scene& s) {
  const double d = s.bead_diameter_m;
  if (!(d >= kMinBeadDiameterM && d <= kMaxBeadDiameterM))
    throw std::runtime_error("bed file: bead_diameter_m = " + shortest_number(d) + " is out of range; accepted: " +
                             shortest_number(kMinBeadDiameterM) + " to " + shortest_number(kMaxBeadDiameterM) + " m");
  if (!(s.container_diameter_m <= kMaxContainerBeads * d))
    throw std::runtime_error("bed file: container_diameter_m = " + shortest_number(s.container_diameter_m) +
                             " is out of range; accepted: up to " + shortest_number(kMaxContainerBeads) +
                             " bead diameters (" + shortest_number(kMaxContainerBeads * d) + " m)");
  if (!(s.bed_depth_m <= kMaxHeightBeads * d))
    throw std::runtime_error("bed file: bed_depth_m = " + shortest_number(s.bed_depth_m) +
                             " is out of range; accepted: up to " + shortest_number(kMaxHeightBeads) + " bead diameters");
  if (!(s.projectile_diameter_m >= d && s.projectile_diameter_m <= s.container_diameter_m))
    throw std::runtime_error("bed file: projectile_diameter_m = " + shortest_number(s.projectile_diameter_m) +
                             " is out of range; accepted: one bead diameter to the container's diameter");
}

// Inside the container, up to a soft contact's overlap with its wall or floor.
void check_inside(const Scene& s, double x, double y, double z, double r, const std::string& what) {
  const double rc = 0.5 * s.container_diameter_m, tol = kMaxOverlapRatio * r;
  if (!(std::hypot(x, y) + r <= rc + tol))
    throw std::runtime_error("bed file: " + what + " at x = " + shortest_number(x) + ", y = " + shortest_number(y) +
                             " m lies outside the container (radius " + shortest_number(rc) + " m)");
  if (!(z - r >= -tol && z <= kMaxHeightBeads * s.bead_diameter_m))
    throw std::runtime_error("bed file: " + what + " at z = " + shortest_number(z) +
                             " m is out of range; accepted: on the floor (z >= r) up to " +
                             shortest_number(kMaxHeightBeads) + " bead diameters above it");
}

void check_speed(double vx, double vy, double vz, double wx, double wy, double wz, double r,
                 const std::string& what) {
  if (!(std::sqrt(vx * vx + vy * vy + vz * vz) <= kMaxSpeedMps) ||
      !(std::sqrt(wx * wx + wy * wy + wz * wz) * r <= kMaxSpeedMps))
    throw std::runtime_error("bed file: " + what + " moves or spins faster than " + shortest_number(kMaxSpeedMps) +
                             " m/s (at its surface)");
}

void check_bead(const Scene& s, const Beads& b, std::size_t i) {
  const std::string what = "bead row " + std::to_string(i + 1);
  const double lo = 0.5 * s.bead_diameter_m * (1.0 - s.bead_size_spread);
  const double hi = 0.5 * s.bead_diameter_m * (1.0 + s.bead_size_spread);
  // 1e-12: the rounding of r = d/2 (1 + spread (2u - 1)) at its ends.
  if (!(b.r[i] >= lo * (1.0 - 1e-12) && b.r[i] <= hi * (1.0 + 1e-12)))
    throw std::runtime_error("bed file: " + what + ": r = " + shortest_number(b.r[i]) +
                             " m is out of range; accepted: " + shortest_number(lo) + " to " + shortest_number(hi) +
                             " m (bead_diameter_m / 2 (1 +/- bead_size_spread))");
  check_inside(s, b.x[i], b.y[i], b.z[i], b.r[i], what);
  check_speed(b.vx[i], b.vy[i], b.vz[i], b.wx[i], b.wy[i], b.wz[i], b.r[i], what);
}

void check_projectile(const Scene& s, const Body& p) {
  // The projectile is the scene's (to the rounding of a printed number).
  const auto same = [](double a, double b) { return std::fabs(a - b) <= 1e-12 * std::fabs(b); };
  if (!same(2.0 * p.radius_m, s.projectile_diameter_m) || !same(p.mass_kg, s.projectile_mass_kg))
    throw std::runtime_error("bed file: projectile radius " + shortest_number(p.radius_m) + " m and mass " +
                             shortest_number(p.mass_kg) + " kg are not the scene's (projectile_diameter_m / 2 = " +
                             shortest_number(0.5 * s.projectile_diameter_m) + ", projectile_mass_kg = " +
                             shortest_number(s.projectile_mass_kg) + ")");
  check_inside(s, p.pos.x, p.pos.y, p.pos.z, p.radius_m, "projectile");
  check_speed(p.vel.x, p.vel.y, p.vel.z, p.omega.x, p.omega.y, p.omega.z, p.radius_m, "projectile");
}

// No two beads overlap by more than kMaxOverlapRatio of the smaller radius: a hash grid of cells
// one largest diameter wide, each bead checked against the 27 cells around it.
void check_no_overlaps(const Scene& s, const Beads& b) {
  const double cell = s.bead_diameter_m * (1.0 + s.bead_size_spread);
  const double rc = 0.5 * s.container_diameter_m;
  auto key = [&](double x, double y, double z) {
    // Coordinates are bounded (check_inside): each index fits in 21 bits.
    const auto ix = static_cast<std::uint64_t>(std::floor((x + rc) / cell) + 1.0);
    const auto iy = static_cast<std::uint64_t>(std::floor((y + rc) / cell) + 1.0);
    const auto iz = static_cast<std::uint64_t>(std::floor(z / cell) + 2.0);
    return (ix << 42) | (iy << 21) | iz;
  };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  for (std::size_t i = 0; i < b.size(); ++i) grid[key(b.x[i], b.y[i], b.z[i])].push_back(static_cast<std::uint32_t>(i));
  for (std::size_t i = 0; i < b.size(); ++i)
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = grid.find(key(b.x[i] + dx * cell, b.y[i] + dy * cell, b.z[i] + dz * cell));
          if (it == grid.end()) continue;
          for (std::uint32_t j : it->second) {
            if (j <= i) continue;
            const double ex = b.x[i] - b.x[j], ey = b.y[i] - b.y[j], ez = b.z[i] - b.z[j];
            const double limit = b.r[i] + b.r[j] - kMaxOverlapRatio * std::min(b.r[i], b.r[j]);
            if (ex * ex + ey * ey + ez * ez < limit * limit)
              throw std::runtime_error("bed file: bead rows " + std::to_string(i + 1) + " and " + std::to_string(j + 1) +
                                       " overlap by more than " + shortest_number(kMaxOverlapRatio) +
                                       " of a radius (a duplicated row, or beads never simulated there)");
          }
        }
}

}  // namespace

SimulationState checkpoint_state(const ImpactCheckpoint& c) {
  SimulationState s;
  s.beads = c.bed.beads;
  s.projectile = c.projectile;
  s.time_s = c.time_s;
  s.contacts = c.contacts;
  return s;
}

namespace {

// The contact sections after the bead rows: forces, then the springs (the projectile's only in
// an impact checkpoint).
void write_contacts(std::string& body, const ContactState& c, bool projectile) {
  write_section(body, "bead_forces", "fx,fy,fz,tx,ty,tz", c.force.size(), [&](std::size_t k, std::string& out) {
    out += joined({c.force[k].x, c.force[k].y, c.force[k].z, c.torque[k].x, c.torque[k].y, c.torque[k].z});
  });
  write_section(body, "springs_bead_bead", "i,j,xi_x,xi_y,xi_z", c.bead_bead.size(), [&](std::size_t k, std::string& out) {
    const PairSpring& p = c.bead_bead[k];
    out += std::to_string(p.i) + "," + std::to_string(p.j) + "," + joined({p.xi.x, p.xi.y, p.xi.z});
  });
  write_springs(body, "springs_bead_floor", c.bead_floor);
  write_springs(body, "springs_bead_wall", c.bead_wall);
  if (projectile) write_springs(body, "springs_projectile_bead", c.projectile_bead);
}

// The preparation's keys of a version 5 file, in the order written.
struct PrepareKeys {
  static constexpr const char* settle_gravity = "prepare_settle_gravity_mps2";
  static constexpr const char* kinetic = "prepare_kinetic_threshold";
  static constexpr const char* relax = "prepare_relax_kinetic_threshold";
  static constexpr const char* factor = "prepare_stage_factor";
  static constexpr const char* max_time = "prepare_max_stage_time_s";
  static constexpr const char* stage = "prepare_stage";
  static constexpr const char* stage_start = "prepare_stage_start_s";
  static constexpr const char* stage_min = "prepare_stage_min_s";
  static constexpr const char* settled = "prepare_settled";
  static constexpr const char* wall = "prepare_wall_s";
  static constexpr const char* segments = "prepare_segments";
};

// One writer for every kind of file: an impact checkpoint adds the projectile, the impact's keys
// and, after the bead rows, its sections; a preparation checkpoint its keys and the bead sections.
std::string serialize(const Bed& b, const ImpactCheckpoint* cp, const PrepareCheckpoint* pc = nullptr) {
  std::string body;
  auto kv = [&](const std::string& k, const std::string& v) { body += k + " = " + v + "\n"; };
  Scene s = b.scene;
  kv("scene", s.name);
  kv("method", b.method);
  kv("gravity_mps2", shortest_number(b.gravity_mps2));
  kv("seed", std::to_string(b.seed));
  kv("settled", b.settled ? "true" : "false");
  kv("settle_time_s", shortest_number(b.settle_time_s));
  kv("steps", std::to_string(b.steps));
  kv("surface_top_m", shortest_number(b.measures.surface_top_m));
  kv("surface_mean_m", shortest_number(b.measures.surface_mean_m));
  kv("packing_fraction", shortest_number(b.measures.packing_fraction));
  kv("mean_overlap_ratio", shortest_number(b.measures.mean_overlap_ratio));
  for (auto& [k, p] : scene_fields(s)) kv(k, shortest_number(*p));
  if (pc) {
    const PrepareProgress& p = pc->prepare;
    if (pc->contacts.force.size() != b.beads.size() || pc->contacts.torque.size() != b.beads.size())
      throw std::logic_error("serialize_prepare_checkpoint: the checkpoint's forces are not one a bead");
    kv("time_s", shortest_number(pc->time_s));
    kv("simulated_steps", std::to_string(pc->contacts.steps));
    kv(PrepareKeys::settle_gravity, shortest_number(p.settle_gravity_mps2));
    kv(PrepareKeys::kinetic, shortest_number(p.kinetic_threshold));
    kv(PrepareKeys::relax, shortest_number(p.relax_kinetic_threshold));
    kv(PrepareKeys::factor, shortest_number(p.stage_factor));
    kv(PrepareKeys::max_time, shortest_number(p.max_settle_time_s));
    kv(PrepareKeys::stage, std::to_string(p.stage));
    kv(PrepareKeys::stage_start, shortest_number(p.stage_start_s));
    kv(PrepareKeys::stage_min, shortest_number(p.stage_min_s));
    kv(PrepareKeys::settled, p.settled ? "true" : "false");
    kv(PrepareKeys::wall, shortest_number(p.wall_s));
    kv(PrepareKeys::segments, std::to_string(p.segments));
  }
  const bool resumable = cp != nullptr;
  if (resumable) {
    const Body& p = cp->projectile;
    kv("time_s", shortest_number(cp->time_s));
    kv("projectile", shortest_number(p.pos.x) + "," + shortest_number(p.pos.y) + "," +
                         shortest_number(p.pos.z) + "," + shortest_number(p.vel.x) + "," +
                         shortest_number(p.vel.y) + "," + shortest_number(p.vel.z) + "," +
                         shortest_number(p.omega.x) + "," + shortest_number(p.omega.y) + "," +
                         shortest_number(p.omega.z) + "," + shortest_number(p.radius_m) + "," +
                         shortest_number(p.mass_kg));
  }
  if (resumable && (cp->contacts.force.size() != b.beads.size() || cp->contacts.torque.size() != b.beads.size()))
    throw std::logic_error("serialize_checkpoint: the checkpoint's forces are not one a bead");
  if (resumable) {
    const ContactState& c = cp->contacts;
    const ImpactProgress& m = cp->impact;
    kv("simulated_steps", std::to_string(c.steps));
    kv("projectile_force", joined({c.projectile_force.x, c.projectile_force.y, c.projectile_force.z,
                                   c.projectile_torque.x, c.projectile_torque.y, c.projectile_torque.z}));
    kv("projectile_floor_spring", joined({c.projectile_floor.x, c.projectile_floor.y, c.projectile_floor.z}));
    kv("projectile_wall_spring", joined({c.projectile_wall.x, c.projectile_wall.y, c.projectile_wall.z}));
    kv("impact_velocity_mps", shortest_number(m.velocity_mps));
    kv("impact_seed", std::to_string(m.seed));
    kv("impact_sample_rate_hz", shortest_number(m.sample_rate_hz));
    kv("impact_vstar_stop", shortest_number(m.vstar_stop));
    kv("impact_time_cap_s", shortest_number(m.time_cap_s));
    kv("impact_time_step_s", shortest_number(m.time_step_s));
    kv("impact_point_m", joined({m.impact_x_m, m.impact_y_m}));
    kv("impact_release_z_m", shortest_number(m.release_z_m));
    kv("impact_v_peak_mps", shortest_number(m.v_peak_mps));
    kv("impact_wall_s", shortest_number(m.wall_s));
    kv("impact_status", status_name(m.status));
  }
  kv("beads", std::to_string(b.beads.size()));
  body += "x,y,z,r,vx,vy,vz,wx,wy,wz\n";
  const Beads& q = b.beads;
  for (std::size_t i = 0; i < q.size(); ++i) {
    for (double v : {q.x[i], q.y[i], q.z[i], q.r[i], q.vx[i], q.vy[i], q.vz[i], q.wx[i], q.wy[i]}) {
      body += shortest_number(v);
      body += ',';
    }
    body += shortest_number(q.wz[i]);
    body += '\n';
  }
  if (pc) {
    write_contacts(body, pc->contacts, /*projectile=*/false);
    const std::vector<PrepareStage>& d = pc->prepare.done;
    write_section(body, "prepare_stages_done", "gravity_mps2,simulated_s,kinetic_ratio,at_cap", d.size(),
                  [&](std::size_t k, std::string& out) {
                    out += joined({d[k].gravity_mps2, d[k].simulated_s, d[k].kinetic_ratio}) + (d[k].at_cap ? ",1" : ",0");
                  });
  }
  if (resumable) {
    write_contacts(body, cp->contacts, /*projectile=*/true);
    const std::vector<TraceRow>& tr = cp->impact.trace;
    write_section(body, "trace", "t,z,v,a", tr.size(), [&](std::size_t k, std::string& out) {
      out += joined({tr[k].t, tr[k].z, tr[k].v, tr[k].a});
    });
  }
  const int version = pc ? Bed::kPrepareCheckpointVersion : resumable ? Bed::kCheckpointVersion : Bed::kBedVersion;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(bed_checksum(body, version)));
  return std::string(kMagic) + std::to_string(version) + "\n# checksum = fnv1a64:" + hex + "\n" + body;
}

// What a bed file holds, of any kind.
struct ParsedFile {
  int version = 0;
  Bed bed;
  std::optional<Body> projectile;   // any checkpoint, version 1's included
  double time_s = 0.0;
  std::optional<ContactState> contacts;   // a resumable checkpoint (versions 2, 4 and 5)
  std::optional<ImpactProgress> impact;   // an impact checkpoint (2 and 4)
  std::optional<PrepareProgress> prepare;   // a preparation checkpoint (5)
};

// The contact sections that write_contacts writes, for `beads` beads.
void read_contacts(std::istream& in, std::size_t count, ContactState& c, bool projectile) {
  read_section(in, "bead_forces", "fx,fy,fz,tx,ty,tz", 6, [&](const std::vector<double>& x, const std::string&) {
    c.force.push_back({x[0], x[1], x[2]});
    c.torque.push_back({x[3], x[4], x[5]});
  });
  if (c.force.size() != count)
    throw std::runtime_error("bed file: bead_forces has " + std::to_string(c.force.size()) + " rows for " +
                             std::to_string(count) + " beads");
  read_section(in, "springs_bead_bead", "i,j,xi_x,xi_y,xi_z", 5, [&](const std::vector<double>& x, const std::string& what) {
    const std::uint32_t i = bead_index(what, x[0], count), j = bead_index(what, x[1], count);
    if (!(i < j)) throw std::runtime_error("bed file: " + what + ": a pair must be listed as i < j");
    c.bead_bead.push_back({i, j, {x[2], x[3], x[4]}});
  });
  read_springs(in, "springs_bead_floor", count, c.bead_floor);
  read_springs(in, "springs_bead_wall", count, c.bead_wall);
  if (projectile) read_springs(in, "springs_projectile_bead", count, c.projectile_bead);
}

ParsedFile parse_file(const std::string& file_text) {
  // A file that went through a tool writing CRLF line ends reads as the LF file it was written
  // as (the checksum is of that).
  const std::string text = file_text.find("\r\n") == std::string::npos ? file_text : without_cr(file_text);
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line.rfind(kMagic, 0) != 0)
    throw std::runtime_error("not a regolith dem bed file (first line must be '" + std::string(kMagic) + "N')");
  const std::string version_text = line.substr(std::string(kMagic).size());
  int version = 0;
  for (int v = 1; v <= Bed::kPrepareCheckpointVersion; ++v)
    if (version_text == std::to_string(v)) version = v;
  if (version == 0)
    throw std::runtime_error("bed file version " + printable(version_text) +
                             " is not supported; this build reads versions 1 to " +
                             std::to_string(Bed::kPrepareCheckpointVersion));
  if (!std::getline(in, line) || line.rfind("# checksum = fnv1a64:", 0) != 0)
    throw std::runtime_error("bed file: checksum line missing");
  const std::string want = line.substr(std::string("# checksum = fnv1a64:").size());
  const std::size_t body_at = in.eof() ? text.size() : static_cast<std::size_t>(in.tellg());
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(bed_checksum(std::string_view(text).substr(body_at), version)));
  if (want != hex)
    throw std::runtime_error("bed file: checksum mismatch (file says " + printable(want) + ", content gives " + hex +
                             "): the file is damaged or was edited");
  ParsedFile r;
  r.version = version;
  Bed& b = r.bed;
  std::map<std::string, std::string> kv;
  std::size_t count = 0;
  bool have_count = false;
  while (std::getline(in, line)) {
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) throw std::runtime_error("bed file: line '" + line + "' is not 'key = value'");
    const std::string k = line.substr(0, eq), v = line.substr(eq + 3);
    if (k == "beads") {
      count = static_cast<std::size_t>(parse_whole(k, v, 1.0, kMaxBeads));
      have_count = true;
      break;
    }
    kv[k] = v;
  }
  if (!have_count) throw std::runtime_error("bed file: 'beads = N' line missing");
  auto get = [&](const std::string& k) {
    auto it = kv.find(k);
    if (it == kv.end()) throw std::runtime_error("bed file: key " + k + " missing");
    return it->second;
  };
  b.scene.name = get("scene");
  b.method = get("method");
  b.gravity_mps2 = parse_num("gravity_mps2", get("gravity_mps2"));
  b.seed = parse_u64("seed", get("seed"));
  b.settled = get("settled") == "true";
  b.settle_time_s = parse_num("settle_time_s", get("settle_time_s"));
  b.steps = parse_whole("steps", get("steps"), 0.0, 9e18);
  b.measures.surface_top_m = parse_num("surface_top_m", get("surface_top_m"));
  b.measures.surface_mean_m = parse_num("surface_mean_m", get("surface_mean_m"));
  b.measures.packing_fraction = parse_num("packing_fraction", get("packing_fraction"));
  b.measures.mean_overlap_ratio = parse_num("mean_overlap_ratio", get("mean_overlap_ratio"));
  for (auto& [k, p] : scene_fields(b.scene)) *p = parse_num(k, get(k));
  // The scene first: the rows are checked against it.
  if (auto e = b.scene.check(); !e.empty()) throw std::runtime_error("bed file: " + e);
  check_scene_scale(b.scene);
  if (!(b.gravity_mps2 > 0.0)) throw std::runtime_error("bed file: gravity_mps2 = " + get("gravity_mps2") + " must be > 0");
  if (kv.count("projectile")) {
    std::vector<double> v;
    std::istringstream ps(kv["projectile"]);
    std::string cell;
    while (std::getline(ps, cell, ',')) v.push_back(parse_num("projectile", cell));
    if (v.size() != 11) throw std::runtime_error("bed file: projectile needs 11 numbers");
    Body p;
    p.pos = {v[0], v[1], v[2]}, p.vel = {v[3], v[4], v[5]}, p.omega = {v[6], v[7], v[8]};
    p.radius_m = v[9], p.mass_kg = v[10];
    check_projectile(b.scene, p);
    r.projectile = p;
    r.time_s = parse_num("time_s", get("time_s"));
  }
  const bool resumable = version == Bed::kCheckpointVersion || version == 2;
  if (resumable) {
    if (!r.projectile) throw std::runtime_error("bed file: a version " + std::to_string(version) + " checkpoint needs the key projectile");
    ContactState c;
    ImpactProgress m;
    c.steps = parse_whole("simulated_steps", get("simulated_steps"), 0.0, 9e18);
    const std::vector<double> pf = numbers("projectile_force", get("projectile_force"), 6);
    c.projectile_force = {pf[0], pf[1], pf[2]}, c.projectile_torque = {pf[3], pf[4], pf[5]};
    const std::vector<double> fl = numbers("projectile_floor_spring", get("projectile_floor_spring"), 3);
    const std::vector<double> wl = numbers("projectile_wall_spring", get("projectile_wall_spring"), 3);
    c.projectile_floor = {fl[0], fl[1], fl[2]}, c.projectile_wall = {wl[0], wl[1], wl[2]};
    m.velocity_mps = parse_num("impact_velocity_mps", get("impact_velocity_mps"));
    m.seed = parse_u64("impact_seed", get("impact_seed"));
    m.sample_rate_hz = parse_num("impact_sample_rate_hz", get("impact_sample_rate_hz"));
    m.vstar_stop = parse_num("impact_vstar_stop", get("impact_vstar_stop"));
    m.time_cap_s = parse_num("impact_time_cap_s", get("impact_time_cap_s"));
    m.time_step_s = parse_num("impact_time_step_s", get("impact_time_step_s"));
    const std::vector<double> at = numbers("impact_point_m", get("impact_point_m"), 2);
    m.impact_x_m = at[0], m.impact_y_m = at[1];
    m.release_z_m = parse_num("impact_release_z_m", get("impact_release_z_m"));
    m.v_peak_mps = parse_num("impact_v_peak_mps", get("impact_v_peak_mps"));
    m.wall_s = parse_num("impact_wall_s", get("impact_wall_s"));
    const std::string status = get("impact_status");
    const std::optional<ImpactStatus> st = status_named(status);
    if (!st || *st == ImpactStatus::written)
      throw std::runtime_error("bed file: impact_status = " + status + " is not interrupted, stopped or time_cap");
    m.status = *st;
    if (!(m.sample_rate_hz > 0.0) || !(m.time_step_s > 0.0) || !std::isfinite(m.time_cap_s))
      throw std::runtime_error("bed file: impact_sample_rate_hz, impact_time_step_s must be > 0 and impact_time_cap_s finite");
    r.contacts = std::move(c);
    r.impact = std::move(m);
  }
  const bool preparing = version == Bed::kPrepareCheckpointVersion;
  if (preparing) {
    if (r.projectile) throw std::runtime_error("bed file: a version 5 file (a bed being prepared) has no projectile");
    ContactState c;
    c.steps = parse_whole("simulated_steps", get("simulated_steps"), 0.0, 9e18);
    r.time_s = parse_num("time_s", get("time_s"));
    PrepareProgress p;
    p.settle_gravity_mps2 = parse_num(PrepareKeys::settle_gravity, get(PrepareKeys::settle_gravity));
    p.kinetic_threshold = parse_num(PrepareKeys::kinetic, get(PrepareKeys::kinetic));
    p.relax_kinetic_threshold = parse_num(PrepareKeys::relax, get(PrepareKeys::relax));
    p.stage_factor = parse_num(PrepareKeys::factor, get(PrepareKeys::factor));
    p.max_settle_time_s = parse_num(PrepareKeys::max_time, get(PrepareKeys::max_time));
    p.stage = static_cast<int>(parse_whole(PrepareKeys::stage, get(PrepareKeys::stage), 0.0, 1e4));
    p.stage_start_s = parse_num(PrepareKeys::stage_start, get(PrepareKeys::stage_start));
    p.stage_min_s = parse_num(PrepareKeys::stage_min, get(PrepareKeys::stage_min));
    const std::string settled = get(PrepareKeys::settled);
    if (settled != "true" && settled != "false")
      throw std::runtime_error(std::string("bed file: ") + PrepareKeys::settled + " = " + printable(settled) +
                               " is not true or false");
    p.settled = settled == "true";
    p.wall_s = parse_num(PrepareKeys::wall, get(PrepareKeys::wall));
    p.segments = static_cast<int>(parse_whole(PrepareKeys::segments, get(PrepareKeys::segments), 1.0, 1e6));
    // The settings as prepare_bed checks them (a stage factor of 1 would never reach the target).
    if (auto e = physics_of(p, b.gravity_mps2).check(); !e.empty()) throw std::runtime_error("bed file: the preparation's settings: " + e);
    if (!(p.stage_start_s >= 0.0 && p.stage_start_s <= r.time_s && p.stage_min_s > 0.0 && p.wall_s >= 0.0))
      throw std::runtime_error("bed file: prepare_stage_start_s must lie in [0, time_s], prepare_stage_min_s be > 0 "
                               "and prepare_wall_s >= 0");
    r.contacts = std::move(c);
    r.prepare = p;
  }
  if (!std::getline(in, line) || line != "x,y,z,r,vx,vy,vz,wx,wy,wz")
    throw std::runtime_error("bed file: bead header 'x,y,z,r,vx,vy,vz,wx,wy,wz' missing");
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::getline(in, line)) throw std::runtime_error("bed file: " + std::to_string(count) + " beads announced, " + std::to_string(i) + " found");
    double v[10];
    std::size_t at = 0;
    for (int c = 0; c < 10; ++c) {
      const std::size_t end = c < 9 ? line.find(',', at) : line.size();
      if (end == std::string::npos) throw std::runtime_error("bed file: bead row " + std::to_string(i + 1) + " has fewer than 10 numbers");
      static const char* const names[10] = {"x", "y", "z", "r", "vx", "vy", "vz", "wx", "wy", "wz"};
      v[c] = parse_num("bead row " + std::to_string(i + 1) + ": " + names[c], line.substr(at, end - at));
      at = end + 1;
    }
    b.beads.add({v[0], v[1], v[2]}, v[3], {v[4], v[5], v[6]}, {v[7], v[8], v[9]});
    check_bead(b.scene, b.beads, i);
  }
  check_no_overlaps(b.scene, b.beads);
  if (preparing) {
    read_contacts(in, count, *r.contacts, /*projectile=*/false);
    // The finished stages' record; a version 5 file written before it was kept ends at the springs.
    if (in.peek() != std::char_traits<char>::eof()) {
      std::vector<PrepareStage>& done = r.prepare->done;
      read_section(in, "prepare_stages_done", "gravity_mps2,simulated_s,kinetic_ratio,at_cap", 4,
                   [&](const std::vector<double>& x, const std::string& what) {
                     if (!(x[0] > 0.0 && x[1] >= 0.0 && x[2] >= 0.0 && std::isfinite(x[0] + x[1] + x[2]) &&
                           (x[3] == 0.0 || x[3] == 1.0)))
                       throw std::runtime_error("bed file: " + what + " must have gravity_mps2 > 0, simulated_s and "
                                                "kinetic_ratio finite and >= 0, and at_cap 0 or 1");
                     done.push_back({x[0], x[1], x[2], x[3] == 1.0});
                   });
      if (done.size() != static_cast<std::size_t>(r.prepare->stage))
        throw std::runtime_error("bed file: prepare_stages_done has " + std::to_string(done.size()) +
                                 " rows, but the preparation is in stage " + std::to_string(r.prepare->stage + 1) +
                                 " (one row a finished stage)");
    }
    if (std::getline(in, line))
      throw std::runtime_error("bed file: unexpected line after the stages: '" + printable(line) + "'");
  } else if (resumable) {
    read_contacts(in, count, *r.contacts, /*projectile=*/true);
    read_section(in, "trace", "t,z,v,a", 4, [&](const std::vector<double>& x, const std::string&) {
      r.impact->trace.push_back({x[0], x[1], x[2], x[3]});
    });
    if (r.impact->trace.empty()) throw std::runtime_error("bed file: a version 2 checkpoint's trace has no rows");
    if (std::getline(in, line)) throw std::runtime_error("bed file: unexpected line after the trace: '" + printable(line) + "'");
  } else if (std::getline(in, line)) {
    throw std::runtime_error("bed file: unexpected line after the " + std::to_string(count) +
                             " bead rows announced by 'beads = " + std::to_string(count) + "': '" +
                             printable(line) + "'");
  }
  return r;
}

}  // namespace

std::string serialize_bed(const Bed& b) { return serialize(b, nullptr); }

std::string serialize_checkpoint(const ImpactCheckpoint& c) { return serialize(c.bed, &c); }

std::string serialize_prepare_checkpoint(const PrepareCheckpoint& c) { return serialize(c.bed, nullptr, &c); }

int bed_file_version(std::string_view text) {
  const std::string_view magic = kMagic;
  if (text.substr(0, magic.size()) != magic) return 0;
  const std::string_view rest = text.substr(magic.size());
  const std::size_t end = std::min(rest.find('\n'), rest.find('\r'));
  const std::string_view number = rest.substr(0, end);
  for (int v = 1; v <= Bed::kPrepareCheckpointVersion; ++v)
    if (number == std::to_string(v)) return v;
  return 0;
}

Bed parse_bed(const std::string& text) {
  ParsedFile f = parse_file(text);
  if (f.prepare)
    throw std::runtime_error("a version 5 bed file is a bed being prepared, not a prepared bed: dem prepare "
                             "--resume finishes it");
  // A version 1 impact checkpoint (the projectile only, no contact springs) cannot be resumed; its
  // beads are a bed as they stand.
  if (f.contacts)
    throw std::runtime_error("a version " + std::to_string(f.version) +
                             " bed file is an impact checkpoint, not a prepared bed: dem impact --resume continues it");
  return std::move(f.bed);
}

ImpactCheckpoint parse_checkpoint(const std::string& text) {
  ParsedFile f = parse_file(text);
  if (f.prepare)
    throw std::runtime_error("not a resumable impact checkpoint: a bed being prepared (bed file v5); dem prepare "
                             "--resume finishes it");
  if (!f.contacts || !f.impact || !f.projectile)
    throw std::runtime_error(std::string("not a resumable checkpoint: ") +
                             (f.projectile ? "a version 1 checkpoint (no contact springs)" : "a prepared bed (no impact)") +
                             "; resumable checkpoints are bed file v2 or v4, written by dem impact on SIGINT or --checkpoint");
  ImpactCheckpoint c;
  c.bed = std::move(f.bed);
  c.projectile = *f.projectile;
  c.time_s = f.time_s;
  c.contacts = std::move(*f.contacts);
  c.impact = std::move(*f.impact);
  return c;
}

PrepareCheckpoint parse_prepare_checkpoint(const std::string& text) {
  ParsedFile f = parse_file(text);
  if (!f.prepare)
    throw std::runtime_error(std::string("not a preparation checkpoint (bed file v5): ") +
                             (f.impact ? "an impact checkpoint; dem impact --resume continues it"
                                       : "a prepared bed; dem impact --bed runs on it"));
  PrepareCheckpoint c;
  c.bed = std::move(f.bed);
  c.time_s = f.time_s;
  c.contacts = std::move(*f.contacts);
  c.prepare = *f.prepare;
  return c;
}

}  // namespace regolith::dem
