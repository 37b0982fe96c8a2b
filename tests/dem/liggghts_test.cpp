#include "regolith/dem/liggghts_deck.h"
#include "regolith/dem/liggghts_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <set>
#include <sstream>

#include "dem/liggghts_fixtures.h"

namespace regolith::dem {
namespace {

namespace fs = std::filesystem;
using test::grid_bed;
using test::scratch;

std::size_t line_of(const std::string& deck, const std::string& start) {
  std::istringstream in(deck);
  std::string line;
  for (std::size_t n = 0; std::getline(in, line); ++n)
    if (line.rfind(start, 0) == 0) return n;
  return std::string::npos;
}

TEST(LiggghtsDeck, PrimesAndSeeds) {
  EXPECT_EQ(prime_above(10000), 10007u);
  EXPECT_TRUE(is_prime(15485863));
  EXPECT_FALSE(is_prime(10001));   // 73 x 137
  std::set<std::uint64_t> seen;
  for (std::uint64_t s : {0, 1, 2, 99999})
    for (int w = 0; w < 16; ++w) {
      const std::uint64_t p = liggghts_seed(s, w);
      EXPECT_TRUE(is_prime(p));
      EXPECT_GT(p, 10000u);
      EXPECT_LT(p, 2147483647u);   // LIGGGHTS reads seeds as int
      seen.insert(p);
    }
  EXPECT_EQ(seen.size(), 64u);   // distinct for each seed and purpose
}

TEST(LiggghtsDeck, PairInputsMatchTheEmbeddedLaw) {
  PairLaw law{0.5, 0.5, 0.1};
  const LiggghtsPairInput p = liggghts_pair_input(law);
  // docs/dem.md table: e = 0.5 needs LIGGGHTS's coefficientRestitution 0.4363 (4 digits given).
  EXPECT_NEAR(p.restitution, 0.4363, 5e-5);
  EXPECT_EQ(p.friction, 0.5);
  EXPECT_EQ(p.rolling_friction, 0.1);   // both use R* as lever arm: 1:1
  // Own-radius (Chrono) coefficients: twice for equal beads (R* = r/2), unchanged at a wall.
  EXPECT_DOUBLE_EQ(cdt_from_own_radius(0.1, 0.005, 0.005), 0.2);
  EXPECT_DOUBLE_EQ(cdt_from_own_radius(0.1, 0.005, INFINITY), 0.1);
  EXPECT_EQ(liggghts_pair_input(PairLaw{1.0, 0.3, 0.0}).restitution, 1.0);
}

TEST(LiggghtsDeck, PrepareDeckHasTheSceneAndTheTraps) {
  PrepareOptions o;
  o.gravity_mps2 = 0.1;
  o.seed = 7;
  const std::string deck = prepare_deck(small_scene(), o);
  for (const char* cmd :
       {"units si", "atom_style granular", "processors * * 1", "newton off", "communicate single vel yes",
        "create_box 3 domain", "pair_style gran model hertz tangential history rolling_friction cdt limitForce on",
        "fix floor beads wall/gran model hertz tangential history rolling_friction cdt primitive type 3 zplane 0.0 limitForce on",
        "fix cylinder beads wall/gran model hertz tangential history rolling_friction cdt primitive type 3 zcylinder 0.06 0.0 0.0 limitForce on",
        "fix integrate all nve/sphere", "write_restart bed.restart", "dump bed beads custom 1 bed.dump id type x y z radius",
        "fix m5 all property/global coefficientRollingFriction peratomtypepair 3 0.1"})
    EXPECT_NE(deck.find(cmd), std::string::npos) << cmd;
  EXPECT_NE(line_of(deck, "neighbor 0.001 bin"), std::string::npos);
  EXPECT_EQ(deck.find(" multi"), std::string::npos);   // multi finds no granular contacts in 3.8
  EXPECT_LT(line_of(deck, "processors * * 1"), line_of(deck, "create_box"));
  // 9.81 -> 0.1 in stages of at most 3: ceil(ln 98.1 / ln 3) = 5 relaxation stages after settling.
  std::size_t stages = 0;
  for (std::size_t p = deck.find("fix gravity all gravity"); p != std::string::npos;
       p = deck.find("fix gravity all gravity", p + 1))
    ++stages;
  EXPECT_EQ(stages, 6u);
  EXPECT_NE(deck.find("fix gravity all gravity 0.1 vector"), std::string::npos);
  // Every seed in the deck is a prime above 10000.
  const std::regex seed_re("(particletemplate/sphere|numberbased|insert/pack seed) ([0-9]+)");
  int seeds = 0;
  for (auto it = std::sregex_iterator(deck.begin(), deck.end(), seed_re); it != std::sregex_iterator(); ++it) {
    const std::uint64_t s = std::stoull((*it)[2]);
    EXPECT_TRUE(is_prime(s)) << s;
    EXPECT_GT(s, 10000u);
    ++seeds;
  }
  EXPECT_EQ(seeds, 7);   // five size classes, the distribution, the insertion
  // `run` takes steps: every run line carries an integer.
  const std::regex run_re("\nrun ([^ \n]+)");
  for (auto it = std::sregex_iterator(deck.begin(), deck.end(), run_re); it != std::sregex_iterator(); ++it)
    EXPECT_TRUE(std::regex_match((*it)[1].str(), std::regex("[0-9]+"))) << (*it)[1];
}

TEST(LiggghtsDeck, ImpactDeckFromDataAndTheRestartTraps) {
  const Bed bed = grid_bed();
  ImpactOptions o;
  o.velocity_mps = 1.0;
  const ImpactSetup u = impact_setup(bed, o);
  // A grid bed's first contact: the projectile centre sits above the bead tops by at most R + r.
  EXPECT_GT(u.centre_z_m, bed.scene.bead_diameter_m);
  EXPECT_LE(u.centre_z_m, bed.scene.bead_diameter_m + 0.5 * bed.scene.projectile_diameter_m);
  EXPECT_EQ(u.steps_per_sample, 12);   // dt 8.33 us fills the 0.1 ms sample 12 times (docs/dem.md)

  const std::string data = bed_data_file(bed, u);
  EXPECT_NE(data.find("122 atoms\n3 atom types"), std::string::npos);
  EXPECT_NE(data.find("\n122 2 0.04 "), std::string::npos);   // the projectile: its own type

  const std::string from_data = impact_deck(bed, u);
  EXPECT_LT(line_of(from_data, "newton off"), line_of(from_data, "read_data bed.data"));
  EXPECT_LT(line_of(from_data, "processors * * 1"), line_of(from_data, "read_data bed.data"));
  EXPECT_NE(from_data.find("velocity projectile set 0.0 0.0 -1 units box"), std::string::npos);
  EXPECT_NE(from_data.find("variable a equal -fcm(projectile,z)/mass(projectile)"), std::string::npos);
  EXPECT_NE(from_data.find("fix trajectory all print 12 "), std::string::npos);
  EXPECT_NE(from_data.find("\nrun 120 pre no post no"), std::string::npos);
  // The walls hold the projectile too, as in the embedded engine.
  EXPECT_NE(from_data.find("fix floor all wall/gran model hertz tangential history rolling_friction cdt "
                           "primitive type 3 zplane 0.0 limitForce on"), std::string::npos);

  // A deck continuing a bed from its restart: processors before read_restart (or every bead
  // can land on one rank), communicate and newton again after it (not restored).
  const std::string from_restart = liggghts_header(bed.scene, 0.1, u.time_step_s, "read_restart bed.restart");
  const std::size_t rr = line_of(from_restart, "read_restart bed.restart");
  ASSERT_NE(rr, std::string::npos);
  EXPECT_LT(line_of(from_restart, "processors * * 1"), rr);
  std::istringstream in(from_restart);
  std::string line;
  bool comm_after = false, newton_after = false;
  for (std::size_t n = 0; std::getline(in, line); ++n) {
    if (n > rr && line == "communicate single vel yes") comm_after = true;
    if (n > rr && line == "newton off") newton_after = true;
  }
  EXPECT_TRUE(comm_after);
  EXPECT_TRUE(newton_after);
  EXPECT_EQ(from_data.find("read_restart"), std::string::npos);   // an impact cannot add its projectile after one
}

TEST(LiggghtsRun, ParsersAndMissingTools) {
  const auto tr = parse_trajectory("# t z v a\n1e-4 1e-4 0.99 -50\n2e-4 2e-4 0.98 -60\n");
  ASSERT_EQ(tr.size(), 2u);
  EXPECT_EQ(tr[1].a, -60.0);
  EXPECT_THROW(parse_trajectory("# t z v a\n1e-4 1e-4 nan\n"), LiggghtsError);
  const Beads b = parse_bed_dump(
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id type x y z radius \n1 1 0 0 0.005 0.005\n2 1 0.01 0 0.005 0.0049\n");
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b.r[1], 0.0049);
  EXPECT_THROW(parse_bed_dump("ITEM: ATOMS id type x y z\n1 1 0 0 0\n"), LiggghtsError);
  LiggghtsRun r;
  parse_loop_lines("Loop time of 2.5 on 2 procs for 1000 steps with 777 atoms\nLoop time of 0.5 on 2 procs for 200 steps with 777 atoms, finish\n", r);
  EXPECT_DOUBLE_EQ(r.loop_s, 3.0);
  EXPECT_EQ(r.loop_particle_steps, 1200 * 777);

  LiggghtsOptions o;
  o.executable = "regolith-no-such-liggghts";
  try {
    check_tools(o);
    FAIL() << "a missing executable must be reported";
  } catch (const LiggghtsError& e) {
    EXPECT_NE(std::string(e.what()).find("apt-get install liggghts openmpi-bin"), std::string::npos) << e.what();
  }
  o.executable = "/bin/sh";
  o.mpirun = "regolith-no-such-mpirun -np 2";
  EXPECT_THROW(check_tools(o), LiggghtsError);
  EXPECT_EQ(default_launcher(4), "mpirun --allow-run-as-root --oversubscribe -np 4");
}

TEST(LiggghtsRun, AFailedRunReportsTheLogsLastLines) {
  // A stand-in executable that writes a LIGGGHTS-like log and fails.
  const fs::path dir = scratch("failed");
  const fs::path exe = dir / "fake_liggghts";
  {
    std::ofstream f(exe);
    f << "#!/bin/sh\nprintf 'LIGGGHTS (fake)\\nline two\\nERROR: Illegal fix wall/gran command\\n' > log.liggghts\nexit 1\n";
  }
  fs::permissions(exe, fs::perms::owner_all);
  LiggghtsOptions o;
  o.executable = exe.string();
  o.mpirun = "none";
  o.directory = dir.string();
  try {
    run_deck(o, "impact.in");
    FAIL() << "a failed run must throw";
  } catch (const LiggghtsError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("exit 1"), std::string::npos) << m;
    EXPECT_NE(m.find("ERROR: Illegal fix wall/gran command"), std::string::npos) << m;
  }
}

// --- both engines on the same scene (runs where LIGGGHTS and mpirun are installed) ---------------

bool liggghts_installed() { return !find_in_path("liggghts").empty() && !find_in_path("mpirun").empty(); }

TEST(LiggghtsBridge, SameSceneBothEnginesAgree) {
  if (!liggghts_installed()) GTEST_SKIP() << "liggghts or mpirun not installed (apt-get install liggghts openmpi-bin)";
#if defined(__SANITIZE_ADDRESS__)
  // About 25 s of CPU in Release, several minutes instrumented: CI runs it in the Release pass only.
  GTEST_SKIP() << "not under the sanitizers";
#endif
  // A 1,232-bead bed (a 14 cm container, 7 cm of beads, the small scene's 4 cm sphere) at 1 g,
  // prepared once by the embedded DEM with the default contact parameters (rolling friction 0.1);
  // the same impacts (1 m/s, five impact points) in both engines, which run one contact law
  // (Hertz with the damping converted and never pulling, Mindlin with history as LIGGGHTS applies
  // it, cdt rolling resistance: docs/dem.md "Contact law").
  static Bed bed = [] {
    Scene s = small_scene();
    s.container_diameter_m = 0.14;
    s.bed_depth_m = 0.07;
    PrepareOptions o;
    o.seed = 5;
    o.threads = 2;
    return prepare_bed(s, o);
  }();
  double z_e = 0, z_l = 0, t_e = 0, t_l = 0;
  const int n = 5;
  for (int k = 0; k < n; ++k) {
    ImpactOptions o;
    o.velocity_mps = 1.0;
    o.seed = 1 + k;
    o.threads = 2;
    const ImpactResult e = run_impact(bed, o);
    LiggghtsOptions lo;
    lo.ranks = 1;
    lo.directory = scratch("impact" + std::to_string(k)).string();
    const ImpactResult l = liggghts_impact(bed, o, lo);
    ASSERT_EQ(e.status, ImpactStatus::stopped);
    ASSERT_EQ(l.status, ImpactStatus::stopped);
    // The same start: the set-up is made the same way (bitwise) and the first millisecond, one or
    // two bead contacts, follows the same law: speeds within 1 % of v_c there.
    EXPECT_EQ(l.first_contact_z_m, e.first_contact_z_m);
    ASSERT_GT(l.trace.size(), 11u);
    EXPECT_NEAR(l.trace[10].v, e.trace[10].v, 0.01 * o.velocity_mps);
    std::cout << "impact " << k << ": embedded z_stop " << e.summary.z_stop_m << " m t_stop " << e.summary.t_stop_s
              << " s; LIGGGHTS z_stop " << l.summary.z_stop_m << " m t_stop " << l.summary.t_stop_s << " s\n";
    z_e += e.summary.z_stop_m / n, z_l += l.summary.z_stop_m / n;
    t_e += e.summary.t_stop_s / n, t_l += l.summary.t_stop_s / n;
  }
  // The acceptance bands (a bed of granular contacts is chaotic: the two engines' round-off
  // makes each impact's later contacts differ; five are averaged).
  EXPECT_NEAR(z_e, z_l, 0.10 * z_l) << "z_stop embedded " << z_e << " m, LIGGGHTS " << z_l << " m";
  EXPECT_NEAR(t_e, t_l, 0.15 * t_l) << "t_stop embedded " << t_e << " s, LIGGGHTS " << t_l << " s";
}

TEST(LiggghtsBridge, PrepareSettlesABed) {
  if (!liggghts_installed()) GTEST_SKIP() << "liggghts or mpirun not installed (apt-get install liggghts openmpi-bin)";
  // The 230-bead scene of the CI impact tests (8 cm container, 4 cm of beads), at 1 g.
  Scene s = small_scene();
  s.container_diameter_m = 0.08;
  s.bed_depth_m = 0.04;
  PrepareOptions o;
  o.seed = 3;
  LiggghtsOptions lo;
  lo.directory = scratch("prepare").string();
  const Bed bed = liggghts_prepare(s, o, lo);
  EXPECT_TRUE(bed.settled);
  EXPECT_EQ(bed.beads.size(), s.bead_count());   // insert/pack placed every bead
  const double rc = 0.5 * s.container_diameter_m;
  for (std::size_t i = 0; i < bed.beads.size(); ++i) {
    // Inside the walls up to a Hertz overlap (a bead carries a few of its weights: microns).
    EXPECT_LT(std::hypot(bed.beads.x[i], bed.beads.y[i]) + bed.beads.r[i], rc + 1e-4);
    EXPECT_GT(bed.beads.z[i] - bed.beads.r[i], -1e-4);
    EXPECT_GE(bed.beads.r[i], 0.5 * s.bead_diameter_m * (1.0 - s.bead_size_spread) - 1e-12);
    EXPECT_LE(bed.beads.r[i], 0.5 * s.bead_diameter_m * (1.0 + s.bead_size_spread) + 1e-12);
  }
  // The fill height the bead count was computed for (packing guess 0.6), within a bead diameter.
  EXPECT_NEAR(bed.measures.surface_mean_m, s.bed_depth_m, s.bead_diameter_m);
  // The bed file round trip: the CLI writes exactly this.
  EXPECT_EQ(parse_bed(serialize_bed(bed)).beads.z, bed.beads.z);
}

}  // namespace
}  // namespace regolith::dem
