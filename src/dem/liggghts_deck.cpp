#include "regolith/dem/liggghts_deck.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace regolith::dem {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string num(double v) { return shortest_number(v); }

// Values of a per-type-pair property for types 1 bead, 2 projectile, 3 wall. The projectile-wall
// pair gets the bead-wall law, as in the embedded engine; projectile-projectile never occurs.
template <class F>
std::string pair_matrix(const ContactParameters& c, F pick) {
  const LiggghtsPairInput bb = liggghts_pair_input(c.bead_bead), bp = liggghts_pair_input(c.bead_projectile),
                          bw = liggghts_pair_input(c.bead_wall);
  const LiggghtsPairInput m[3][3] = {{bb, bp, bw}, {bp, bw, bw}, {bw, bw, bw}};
  std::string out;
  for (auto& row : m)
    for (auto& p : row) out += " " + num(pick(p));
  return out;
}

// Everything before the particles exist: units, style, communication, box, materials, contact
// law, time step. `processors * * 1` comes first: a column decomposition (beds are wide and flat),
// and read_restart does not restore it (without it every bead can land on one rank).
}  // namespace

std::string liggghts_header(const Scene& s, double box_top_m, double dt, const std::string& source_cmd) {
  const ContactParameters& c = s.contact;
  const double rc = 0.5 * s.container_diameter_m;
  const double half = rc + 0.5 * s.bead_diameter_m;   // the box just encloses the cylinder
  std::ostringstream d;
  d << "# regolith dem LIGGGHTS deck: scene " << s.name << " (docs/dem.md, LIGGGHTS bridge)\n"
    << "# contact parameters: " << c.source << "\n"
    << "units si\n"
    << "atom_style granular\n"
    << "atom_modify map array\n"
    << "boundary f f fm\n"
    << "processors * * 1\n"
    << "newton off\n"
    << "communicate single vel yes\n";
  if (source_cmd.empty()) {
    d << "region domain block " << num(-half) << " " << num(half) << " " << num(-half) << " " << num(half)
      << " 0 " << num(box_top_m) << " units box\n"
      << "create_box 3 domain\n";
  } else {
    d << source_cmd << "\n";
    // Neither survives read_restart in LIGGGHTS 3.8: a deck that continues from a restart sets
    // them again after it.
    if (source_cmd.rfind("read_restart", 0) == 0) d << "newton off\n" << "communicate single vel yes\n";
  }
  // `bin`, not `multi`: LIGGGHTS 3.8 accepts `multi` but then finds no granular contacts.
  d << "neighbor " << num(s.skin_ratio * s.bead_diameter_m) << " bin\n"
    << "neigh_modify delay 0\n"
    << "# materials: type 1 beads, 2 projectile, 3 walls\n"
    << "fix m1 all property/global youngsModulus peratomtype " << num(c.bead.youngs_modulus_Pa) << " "
    << num(c.projectile.youngs_modulus_Pa) << " " << num(c.wall.youngs_modulus_Pa) << "\n"
    << "fix m2 all property/global poissonsRatio peratomtype " << num(c.bead.poisson_ratio) << " "
    << num(c.projectile.poisson_ratio) << " " << num(c.wall.poisson_ratio) << "\n"
    << "# restitution: the linear-spring input that gives the embedded damping (set e: bead-bead "
    << num(c.bead_bead.restitution) << ")\n"
    << "fix m3 all property/global coefficientRestitution peratomtypepair 3"
    << pair_matrix(c, [](const LiggghtsPairInput& p) { return p.restitution; }) << "\n"
    << "fix m4 all property/global coefficientFriction peratomtypepair 3"
    << pair_matrix(c, [](const LiggghtsPairInput& p) { return p.friction; }) << "\n"
    << "# rolling friction cdt: lever arm R* (the embedded law's), coefficients 1:1\n"
    << "# limitForce on: the normal force never pulls, as in the embedded law (LIGGGHTS's default lets\n"
    << "# the damping pull at the end of a contact)\n"
    << "fix m5 all property/global coefficientRollingFriction peratomtypepair 3"
    << pair_matrix(c, [](const LiggghtsPairInput& p) { return p.rolling_friction; }) << "\n"
    << "pair_style gran model hertz tangential history rolling_friction cdt limitForce on\n"
    << "pair_coeff * *\n"
    << "timestep " << num(dt) << "\n";
  (void)rc;
  return d.str();
}

namespace {

// Cylinder and floor, acting on `group` (the beads while a bed is prepared; beads and projectile
// in an impact, as in the embedded engine).
std::string walls(const Scene& s, const std::string& group) {
  // A wall's model keywords (limitForce) come after the wall's own arguments, unlike the pair style's.
  const std::string law = "wall/gran model hertz tangential history rolling_friction cdt primitive type 3";
  return "fix floor " + group + " " + law + " zplane 0.0 limitForce on\n" + "fix cylinder " + group + " " +
         law + " zcylinder " + num(0.5 * s.container_diameter_m) + " 0.0 0.0 limitForce on\n";
}

// Runs `steps_per_check` steps at a time until `condition` holds (then jumps to `done`) or
// `max_checks` checks have passed. LIGGGHTS's `run` takes steps, not time.
std::string loop_until(const std::string& name, std::int64_t steps_per_check, std::int64_t max_checks,
                       const std::string& condition) {
  std::ostringstream d;
  d << "variable " << name << "_n loop " << std::max<std::int64_t>(1, max_checks) << "\n"
    << "label " << name << "_loop\n"
    << "run " << steps_per_check << " pre no post no\n"
    << "if \"" << condition << "\" then \"jump SELF " << name << "_done\"\n"
    << "next " << name << "_n\n"
    << "jump SELF " << name << "_loop\n"
    << "print \"regolith: " << name << " reached its cap\"\n"
    << "jump SELF " << name << "_end\n"
    << "label " << name << "_done\n"
    << "print \"regolith: " << name << " met its condition\"\n"
    << "label " << name << "_end\n";
  return d.str();
}

double mean_bead_mass(const Scene& s) {
  const double r = 0.5 * s.bead_diameter_m;
  return s.contact.bead.density_kgpm3 * 4.0 / 3.0 * kPi * r * r * r;
}

}  // namespace

LiggghtsPairInput liggghts_pair_input(const PairLaw& law) {
  LiggghtsPairInput p;
  p.restitution = linear_spring_restitution(damping_for_restitution(law.restitution));
  p.friction = law.friction;
  p.rolling_friction = law.rolling_friction;   // both engines: torque mu_r R* F_n
  return p;
}

double cdt_from_own_radius(double mu_own, double r_i, double r_j) {
  const double r_eff = std::isfinite(r_j) ? r_i * r_j / (r_i + r_j) : r_i;
  return mu_own * r_i / r_eff;
}

bool is_prime(std::uint64_t n) {
  if (n < 2) return false;
  if (n % 2 == 0) return n == 2;
  for (std::uint64_t k = 3; k * k <= n; k += 2)
    if (n % k == 0) return false;
  return true;
}

std::uint64_t prime_above(std::uint64_t n) {
  std::uint64_t k = n + 1;
  while (!is_prime(k)) ++k;
  return k;
}

std::uint64_t liggghts_seed(std::uint64_t seed, int which) {
  // Within one deck the purposes are 10^7 apart, so their primes differ; kept below 2^31
  // (LIGGGHTS reads an int).
  const std::uint64_t base = 10007 + (seed % 100000) * 97 + static_cast<std::uint64_t>(which) * 10000019;
  return prime_above(base);
}

std::string prepare_deck(const Scene& s, const PrepareOptions& o, const DeckFiles& files) {
  if (auto e = s.check(); !e.empty()) throw std::invalid_argument("scene: " + e);
  const double dt = time_step_s(s, 1.0);
  const std::size_t count = s.bead_count();
  const double d = s.bead_diameter_m, d_max = d * (1.0 + s.bead_size_spread);
  // The embedded engine's insertion region (bed.h): a cloud a fifth full that falls.
  const InsertionRegion g = insertion_region(s);
  const double box_top = g.z_hi_m + 2.0 * d_max;
  std::ostringstream k;
  k << liggghts_header(s, box_top, dt, "");
  k << "group beads type 1\n" << walls(s, "beads");
  // Five equally numerous size classes spanning 1 +/- spread (the embedded DEM draws uniformly).
  const int classes = 5;
  for (int i = 0; i < classes; ++i) {
    const double f = classes == 1 ? 0.0 : -1.0 + 2.0 * (i + 0.5) / classes;
    k << "fix pts" << i + 1 << " all particletemplate/sphere " << liggghts_seed(o.seed, 10 + i)
      << " atom_type 1 density constant " << num(s.contact.bead.density_kgpm3) << " radius constant "
      << num(0.5 * d * (1.0 + s.bead_size_spread * f)) << "\n";
  }
  k << "fix pdd all particledistribution/discrete/numberbased " << liggghts_seed(o.seed, 1) << " " << classes;
  for (int i = 0; i < classes; ++i) k << " pts" << i + 1 << " " << num(1.0 / classes);
  k << "\n"
    << "region insertion cylinder z 0.0 0.0 " << num(g.radius_m) << " " << num(g.z_lo_m) << " "
    << num(g.z_hi_m) << " units box\n"
    << "fix ins beads insert/pack seed " << liggghts_seed(o.seed, 2)
    << " distributiontemplate pdd maxattempt 500 insert_every once overlapcheck yes all_in yes"
    << " vel constant 0.0 0.0 0.0 region insertion particles_in_region " << count << "\n"
    << "fix integrate all nve/sphere\n"
    << "compute rot all erotate/sphere\n"
    << "thermo_style custom step atoms ke c_rot\n"
    << "thermo_modify lost ignore norm no\n"
    << "thermo " << std::max<std::int64_t>(1, std::llround(0.05 / dt)) << "\n"
    << "variable ke_mean equal (ke+c_rot)/count(beads)\n";
  // Stages: the settle gravity, then at most stage_factor down per stage to the target, the
  // embedded engine's stages.
  const std::vector<double> gs = preparation_stages(o.settle_gravity_mps2, o.gravity_mps2, o.stage_factor);
  // Checks every 10 ms of simulated time (a stage lasts tenths of a second or more).
  const std::int64_t per_check = std::max<std::int64_t>(1, std::llround(0.01 / dt));
  const double m_bead = mean_bead_mass(s);
  for (std::size_t i = 0; i < gs.size(); ++i) {
    const double g = gs[i];
    const double thr = (i == 0 ? o.kinetic_threshold : o.relax_kinetic_threshold) * m_bead * g * d;
    // At least the column's fall time (first stage) or three grain free-fall times.
    const double t_min = i == 0 ? std::sqrt(2.0 * box_top / g) : relaxation_stage_min_s(s, g);
    const std::string name = "stage" + std::to_string(i);
    k << "# stage " << i << ": g = " << num(g) << " m/s^2 until ke_mean < " << num(thr) << " J\n";
    if (i > 0) k << "unfix gravity\n";
    k << "fix gravity all gravity " << num(g) << " vector 0.0 0.0 -1.0\n"
      << "print \"regolith: " << name << " g " << num(g) << "\"\n"
      << "run " << std::llround(t_min / dt) << "\n"
      << loop_until(name, per_check, static_cast<std::int64_t>(std::ceil(o.max_settle_time_s / (per_check * dt))),
                    "${ke_mean} < " + num(thr));
  }
  k << "velocity all set 0.0 0.0 0.0\n"
    << "write_restart " << files.restart_out << "\n"
    << "dump bed beads custom 1 " << files.bed_dump << " id type x y z radius\n"
    << "dump_modify bed sort id\n"
    << "run 0\n"
    << "undump bed\n"
    << "print \"regolith: prepare done\"\n";
  return k.str();
}

std::string bed_data_file(const Bed& bed, const ImpactSetup& u) {
  const Scene& s = bed.scene;
  const Beads& b = bed.beads;
  const double half = 0.5 * s.container_diameter_m + 0.5 * s.bead_diameter_m;
  const double top = u.centre_z_m + s.projectile_diameter_m;
  std::string out = "LIGGGHTS data file: regolith dem bed (scene " + s.name + ", " + std::to_string(b.size()) +
                    " beads) and projectile\n\n";
  out += std::to_string(b.size() + 1) + " atoms\n3 atom types\n\n";
  out += num(-half) + " " + num(half) + " xlo xhi\n" + num(-half) + " " + num(half) + " ylo yhi\n0 " + num(top) +
         " zlo zhi\n\nAtoms\n\n";
  for (std::size_t i = 0; i < b.size(); ++i)
    out += std::to_string(i + 1) + " 1 " + num(2.0 * b.r[i]) + " " + num(s.contact.bead.density_kgpm3) + " " +
           num(b.x[i]) + " " + num(b.y[i]) + " " + num(b.z[i]) + "\n";
  out += std::to_string(b.size() + 1) + " 2 " + num(s.projectile_diameter_m) + " " +
         num(s.contact.projectile.density_kgpm3) + " " + num(u.impact_x_m) + " " + num(u.impact_y_m) + " " +
         num(u.centre_z_m) + "\n";
  return out;
}

std::string impact_deck(const Bed& bed, const ImpactSetup& u, const DeckFiles& files) {
  const Scene& s = bed.scene;
  const double D = s.projectile_diameter_m;
  std::ostringstream k;
  // Always from the exported bed: LIGGGHTS 3.8 refuses create_atoms (and change_box) after a
  // read_restart with per-atom data, so a restart cannot take the projectile.
  k << liggghts_header(s, u.centre_z_m + D, u.time_step_s, "read_data " + files.bed_data);
  k << "group beads type 1\n"
    << "group projectile type 2\n"
    << walls(s, "all")
    << "velocity beads set 0.0 0.0 0.0\n"
    << "velocity projectile set 0.0 0.0 " << num(-u.velocity_mps) << " units box\n"
    << "fix gravity all gravity " << num(u.gravity_mps2) << " vector 0.0 0.0 -1.0\n"
    << "fix integrate all nve/sphere\n"
    << "thermo_style custom step atoms ke\n"
    << "thermo_modify lost ignore norm no\n"
    << "thermo " << std::max<std::int64_t>(1, std::llround(0.01 / u.time_step_s)) << "\n"
    << "reset_timestep 0\n"
    // fcm() is the total force on the group, gravity included: a = -F_z / m, as the embedded DEM.
    << "variable t equal step*" << num(u.time_step_s) << "\n"
    << "variable z equal " << num(u.centre_z_m) << "-xcm(projectile,z)\n"
    << "variable v equal -vcm(projectile,z)\n"
    << "variable a equal -fcm(projectile,z)/mass(projectile)\n"
    << "variable vstar equal abs(vcm(projectile,z))/" << num(std::sqrt(u.gravity_mps2 * D)) << "\n"
    << "fix trajectory all print " << u.steps_per_sample << " \"${t} ${z} ${v} ${a}\" file " << files.trajectory
    << " screen no title \"# t z v a\"\n";
  // The paper's end (v* below the threshold), checked every 10 samples; the trace is cut at the
  // first qualifying sample when it is read back.
  const std::int64_t per_check = 10 * u.steps_per_sample;
  const std::int64_t checks =
      static_cast<std::int64_t>(std::ceil(u.time_cap_s / (static_cast<double>(per_check) * u.time_step_s)));
  k << "run 0\n" << loop_until("impact", per_check, checks, "${vstar} < " + num(u.vstar_stop));
  k << "print \"regolith: impact done\"\n";
  return k.str();
}

}  // namespace regolith::dem
