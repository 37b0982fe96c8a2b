#include "regolith/dem/impact.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <cstdlib>
#include <sstream>


namespace regolith::dem {
namespace {

TEST(SummarizeTrace, VstarCriterionAfterThePeakOnASyntheticTrace) {
  // Speeds up under gravity, then decelerates linearly: v = 1 + 10 t up to t = 0.1, then 2 - 20 (t - 0.1).
  std::vector<TraceRow> tr;
  const double g = 9.81, D = 0.1, scale = std::sqrt(g * D);
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * 1e-4;
    const double v = t <= 0.1 ? 1.0 + 10.0 * t : std::max(0.0, 2.0 - 20.0 * (t - 0.1));
    const double a = t <= 0.1 ? 10.0 : (v > 0 ? -20.0 : 0.0);
    tr.push_back({t, 0.5 * t, v, a});
  }
  const TraceSummary s = summarize_trace(tr, g, D);
  ASSERT_TRUE(s.stopped);
  // First sample with v < 1e-2 sqrt(g D) after the peak: v = 2 - 20 (t - 0.1) < 0.00990 at
  // t > 0.19950...; samples every 1e-4 s, so t = 0.1996 (exact up to the sample grid's rounding).
  EXPECT_NEAR(s.t_stop_s, 0.1996, 1e-12);
  EXPECT_LT(2.0 - 20.0 * (s.t_stop_s - 0.1), 1e-2 * scale);
  EXPECT_NEAR(s.z_stop_m, 0.5 * 0.1996, 1e-12);
  EXPECT_EQ(s.a_peak_mps2, 20.0);   // the largest deceleration, exactly
  // A trace that never slows enough is not stopped: its last sample is reported.
  tr.resize(1500);
  const TraceSummary u = summarize_trace(tr, g, D);
  EXPECT_FALSE(u.stopped);
  EXPECT_EQ(u.t_stop_s, tr.back().t);
}

TEST(SummarizeTrace, ATurnBetweenTwoSamplesStopsAtTheTurn) {
  // Decelerating by 400 m/s^2 (0.04 m/s a sample, four times the v* band of 0.0099 m/s) from
  // 1 m/s, then rebounding: v = 0.02 m/s at t = 2.4 ms, -0.02 m/s at 2.5 ms. No sample has
  // |v| inside the band, so a criterion on |v| would run on to the rebound's top.
  std::vector<TraceRow> tr;
  const double g = 9.81, D = 0.1;
  for (int k = 0; k <= 100; ++k) {
    const double t = k * 1e-4, v = 1.0 - 400.0 * (t + 0.5e-4);
    tr.push_back({t, t - 200.0 * t * t, v, -400.0});
  }
  const TraceSummary s = summarize_trace(tr, g, D);
  ASSERT_TRUE(s.stopped);
  EXPECT_NEAR(s.t_stop_s, 0.0025, 1e-12);   // the first sample past the turn (grid rounding only)
  EXPECT_NEAR(s.z_stop_m, 0.0025 - 200.0 * 0.0025 * 0.0025, 1e-15);
}

const Bed& tiny_bed() {
  static const Bed bed = [] {
    Scene s = small_scene();
    s.container_diameter_m = 0.08;
    s.bed_depth_m = 0.04;
    PrepareOptions o;
    o.seed = 11;
    return prepare_bed(s, o);
  }();
  return bed;
}

TEST(Impact, StopsInsideTheBedAndWritesTraceV1) {
  ImpactOptions o;
  o.velocity_mps = 0.6;
  const ImpactResult r = run_impact(tiny_bed(), o);
  EXPECT_EQ(r.status, ImpactStatus::stopped);
  EXPECT_TRUE(r.summary.stopped);
  EXPECT_GT(r.summary.z_stop_m, 0.0);
  EXPECT_LT(r.summary.z_stop_m, tiny_bed().scene.bed_depth_m);
  EXPECT_GT(r.summary.a_peak_mps2, 9.81);   // a bed stops a falling sphere harder than gravity
  EXPECT_EQ(r.particles, tiny_bed().beads.size() + 1);
  // Released exactly touching the bed: z = 0 and v = v_c at t = 0, samples at 10 kHz.
  EXPECT_EQ(r.trace.front().z, 0.0);
  EXPECT_EQ(r.trace.front().v, 0.6);
  EXPECT_DOUBLE_EQ(r.trace[1].t, 1e-4);
  const std::string csv = trace_csv(r);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "# regolith trace v1");
  std::vector<std::string> keys;
  while (std::getline(in, line) && line[0] == '#') keys.push_back(line.substr(2, line.find(" = ") - 2));
  EXPECT_EQ(keys, (std::vector<std::string>{"source", "gravity_mps2", "diameter_m", "mass_kg", "froude", "signal"}));
  EXPECT_EQ(line, "t,z,v,a");
  // The first contact lies above the mean surface (DESIGN.md conventions), by less than a bead.
  const double above = r.first_contact_z_m - r.surface_mean_m;
  EXPECT_GT(above, 0.0);
  EXPECT_LT(above, tiny_bed().scene.bead_diameter_m);
}

TEST(Impact, InvalidOptionsAreRefusedBeforeAnyStep) {
  ImpactOptions o;
  o.vstar_stop = 0.0;
  EXPECT_THROW(run_impact(tiny_bed(), o), std::invalid_argument);
  EXPECT_NE(o.check(), "");
  o = ImpactOptions{};
  o.time_cap_s = -1.0;
  EXPECT_THROW(run_impact(tiny_bed(), o), std::invalid_argument);
  PrepareOptions p;
  p.stage_factor = 1.0;
  EXPECT_NE(p.check().find("stage_factor"), std::string::npos);
  EXPECT_THROW(prepare_bed(small_scene(), p), std::invalid_argument);
}

TEST(Impact, SameSeedAndThreadsGiveABitwiseIdenticalTrace) {
  ImpactOptions o;
  o.velocity_mps = 0.8;
  o.seed = 4;
  o.threads = 2;
  o.time_cap_s = 0.02;
  const std::string a = trace_csv(run_impact(tiny_bed(), o));
  const std::string b = trace_csv(run_impact(tiny_bed(), o));
  EXPECT_EQ(a, b);
  o.seed = 5;   // another impact point
  EXPECT_NE(trace_csv(run_impact(tiny_bed(), o)), a);
}

TEST(Impact, InterruptStopsAtASampleWithAConsistentCheckpoint) {
  Bed quick;   // a few beads on a grid: enough for a first contact, no preparation needed
  quick.scene = small_scene();
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j) quick.beads.add({0.011 * i, 0.011 * j, 0.005}, 0.005);
  std::atomic<bool> stop{true};
  ImpactOptions o;
  o.velocity_mps = 0.6;
  o.interrupt = &stop;
  const ImpactResult r = run_impact(quick, o);
  EXPECT_EQ(r.status, ImpactStatus::interrupted);
  EXPECT_EQ(r.trace.size(), 2u);   // t = 0 and the first sample
  ASSERT_TRUE(r.checkpoint.has_value());
  // The checkpoint is a bed file that reads back to the same state.
  const ImpactCheckpoint back = parse_checkpoint(serialize_checkpoint(*r.checkpoint));
  EXPECT_EQ(back.projectile.pos.z, r.checkpoint->projectile.pos.z);
  EXPECT_EQ(back.bed.beads.z, r.checkpoint->bed.beads.z);
  EXPECT_EQ(back.time_s, r.checkpoint->time_s);
}

// An impact (new or resumed by `run`) interrupted after `samples` more samples, as SIGINT does it.
ImpactResult interrupted_after(int samples, ImpactOptions o,
                               const std::function<ImpactResult(const ImpactOptions&)>& run) {
  std::atomic<bool> stop{false};
  int seen = 0;
  o.interrupt = &stop;
  o.progress = [&](double, double, double, double) {
    if (++seen == samples) stop.store(true);
  };
  return run(o);
}

void expect_same_impact(const ImpactResult& a, const ImpactResult& b) {
  EXPECT_EQ(a.status, b.status);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t k = 0; k < a.trace.size(); ++k) {
    EXPECT_EQ(a.trace[k].t, b.trace[k].t) << "row " << k;
    EXPECT_EQ(a.trace[k].z, b.trace[k].z) << "row " << k;
    EXPECT_EQ(a.trace[k].v, b.trace[k].v) << "row " << k;
    EXPECT_EQ(a.trace[k].a, b.trace[k].a) << "row " << k;
  }
  EXPECT_EQ(a.summary.z_stop_m, b.summary.z_stop_m);
  EXPECT_EQ(a.summary.t_stop_s, b.summary.t_stop_s);
  EXPECT_EQ(a.summary.a_peak_mps2, b.summary.a_peak_mps2);
  EXPECT_EQ(a.summary.stopped, b.summary.stopped);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.froude, b.froude);
  EXPECT_EQ(a.first_contact_z_m, b.first_contact_z_m);
  EXPECT_EQ(a.impact_x_m, b.impact_x_m);
  EXPECT_EQ(a.time_cap_s, b.time_cap_s);
  EXPECT_EQ(trace_csv(a), trace_csv(b));   // the written text too (signs of zeros included)
  ASSERT_TRUE(a.checkpoint && b.checkpoint);
  EXPECT_EQ(a.checkpoint->bed.beads.z, b.checkpoint->bed.beads.z);
  EXPECT_EQ(a.checkpoint->bed.beads.wx, b.checkpoint->bed.beads.wx);
}

TEST(Resume, AnImpactInterruptedTwiceEndsBitwiseAsTheUninterruptedOne) {
  for (int threads : {1, 2}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    ImpactOptions o;
    o.velocity_mps = 0.6;
    o.seed = 2;
    o.threads = threads;
    o.parallel_min_beads = 0;   // every loop on `threads` threads, however small the bed
    const ImpactResult full = run_impact(tiny_bed(), o);
    ASSERT_EQ(full.status, ImpactStatus::stopped);
    ASSERT_GT(full.trace.size(), 50u);   // both interruptions fall inside the impact (66 samples)
    const ImpactResult first = interrupted_after(20, o, [](const ImpactOptions& q) { return run_impact(tiny_bed(), q); });
    ASSERT_EQ(first.status, ImpactStatus::interrupted);
    ASSERT_EQ(first.trace.size(), 21u);   // t = 0 and 20 samples
    // Through the file text, as the command does it.
    const ImpactCheckpoint cp1 = parse_checkpoint(serialize_checkpoint(*first.checkpoint));
    EXPECT_FALSE(cp1.contacts.bead_bead.empty());
    EXPECT_FALSE(cp1.contacts.projectile_bead.empty());   // the sphere is in the bed
    const ImpactResult second = interrupted_after(20, o, [&](const ImpactOptions& q) { return resume_impact(cp1, q); });
    ASSERT_EQ(second.status, ImpactStatus::interrupted);
    EXPECT_EQ(second.trace.size(), 41u);   // the whole trace so far, from t = 0
    // The last segment at the other thread count: the bits do not depend on it.
    ImpactOptions other = o;
    other.threads = 3 - threads;
    const ImpactResult last = resume_impact(parse_checkpoint(serialize_checkpoint(*second.checkpoint)), other);
    expect_same_impact(last, full);
    // A finished impact's checkpoint resumes to its own result, without a step.
    expect_same_impact(resume_impact(parse_checkpoint(serialize_checkpoint(*full.checkpoint)), o), full);
  }
}

TEST(Resume, WhatCannotBeResumedIsRefused) {
  // A prepared bed is not a checkpoint: its file says so, and why.
  try {
    parse_checkpoint(serialize_bed(tiny_bed()));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a resumable checkpoint: a prepared bed"), std::string::npos) << e.what();
  }
  ImpactOptions o;
  o.velocity_mps = 0.6;
  ImpactResult r = interrupted_after(3, o, [](const ImpactOptions& q) { return run_impact(tiny_bed(), q); });
  ASSERT_TRUE(r.checkpoint.has_value());
  ImpactCheckpoint edited = *r.checkpoint;
  edited.impact.time_step_s *= 2.0;   // another step is another physics
  EXPECT_THROW(resume_impact(edited, {}), std::invalid_argument);
  edited = *r.checkpoint;
  edited.impact.trace.clear();
  EXPECT_THROW(resume_impact(edited, {}), std::invalid_argument);
}

// The checksum line recomputed, as a deliberate edit would leave it.
std::string rechecksummed(const std::string& text) {
  const std::size_t l1 = text.find('\n'), l2 = text.find('\n', l1 + 1);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(text.substr(l2 + 1))));
  return text.substr(0, l1 + 1) + "# checksum = fnv1a64:" + hex + text.substr(l2);
}

TEST(Checkpoint, CarriesVelocitiesSpringsForcesAndTraceAndRoundTripsBitwise) {
  ImpactOptions o;
  o.velocity_mps = 0.6;
  const ImpactResult r = interrupted_after(30, o, [](const ImpactOptions& q) { return run_impact(tiny_bed(), q); });
  ASSERT_TRUE(r.checkpoint.has_value());
  const std::string text = serialize_checkpoint(*r.checkpoint);
  EXPECT_EQ(text.rfind("# regolith dem bed v4\n", 0), 0u);
  EXPECT_EQ(bed_file_version(text), 4);
  const ImpactCheckpoint back = parse_checkpoint(text);
  // Every number is written in shortest round-trip form: writing the parsed file again gives the
  // same text, so every bit came back.
  EXPECT_EQ(serialize_checkpoint(back), text);
  const ContactState &c = r.checkpoint->contacts, &d = back.contacts;
  EXPECT_EQ(d.steps, c.steps);
  ASSERT_EQ(d.bead_bead.size(), c.bead_bead.size());
  ASSERT_FALSE(c.bead_bead.empty());
  EXPECT_EQ(d.bead_bead.back().j, c.bead_bead.back().j);
  EXPECT_EQ(d.bead_bead.back().xi.z, c.bead_bead.back().xi.z);
  EXPECT_FALSE(c.bead_floor.empty());   // the bottom layer rests on the floor
  EXPECT_FALSE(c.bead_wall.empty());    // and the outer beads on the wall
  EXPECT_EQ(d.bead_wall.size(), c.bead_wall.size());
  EXPECT_EQ(d.projectile_bead.size(), c.projectile_bead.size());
  EXPECT_EQ(d.force[7].z, c.force[7].z);
  EXPECT_EQ(d.projectile_force.z, c.projectile_force.z);
  EXPECT_EQ(back.impact.trace.size(), 31u);
  EXPECT_EQ(back.impact.trace.back().a, r.trace.back().a);
  EXPECT_EQ(back.impact.v_peak_mps, r.checkpoint->impact.v_peak_mps);
  EXPECT_EQ(back.impact.release_z_m, r.checkpoint->impact.release_z_m);
  EXPECT_EQ(back.impact.status, ImpactStatus::interrupted);
  // A checkpoint keeps the bead velocities (a prepared bed has them zeroed).
  double v2 = 0.0;
  for (std::size_t i = 0; i < back.bed.beads.size(); ++i)
    v2 = std::max(v2, back.bed.beads.vz[i] * back.bed.beads.vz[i]);
  EXPECT_GT(v2, 0.0);
  EXPECT_EQ(back.bed.beads.vz, r.checkpoint->bed.beads.vz);
  // A prepared bed is written as before (version 3: 1 with the corrected checksum), no resume sections.
  const std::string bed_text = serialize_bed(tiny_bed());
  EXPECT_EQ(bed_text.rfind("# regolith dem bed v3\n", 0), 0u);
  EXPECT_EQ(bed_text.find("springs_"), std::string::npos);
  EXPECT_EQ(bed_file_version(bed_text), 3);
  EXPECT_EQ(parse_bed(bed_text).beads.z, tiny_bed().beads.z);
  // And the checkpoint is not a prepared bed: parse_bed says what it is.
  try {
    parse_bed(text);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("is an impact checkpoint, not a prepared bed"), std::string::npos) << e.what();
  }
}

TEST(Checkpoint, DamagedIncompleteOrNewerIsRejectedWithTheReason) {
  ImpactOptions o;
  o.velocity_mps = 0.6;
  const ImpactResult r = interrupted_after(5, o, [](const ImpactOptions& q) { return run_impact(tiny_bed(), q); });
  ASSERT_TRUE(r.checkpoint.has_value());
  const std::string text = serialize_checkpoint(*r.checkpoint);
  auto reason = [](const std::string& t) {
    try {
      parse_checkpoint(t);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  std::string damaged = text;
  const std::size_t at = damaged.find("springs_bead_bead = ");
  damaged[damaged.find_first_of("123456789", damaged.find('\n', damaged.find('\n', at) + 1))] ^= 1;
  EXPECT_NE(reason(damaged).find("checksum mismatch"), std::string::npos) << reason(damaged);
  // A section removed, the checksum made to match: the missing section is named.
  const std::size_t w0 = text.find("springs_bead_wall = "), w1 = text.find("springs_projectile_bead = ");
  const std::string cut = rechecksummed(text.substr(0, w0) + text.substr(w1));
  EXPECT_NE(reason(cut).find("springs_bead_wall = N' missing"), std::string::npos) << reason(cut);
  // A row too many in the trace.
  EXPECT_NE(reason(rechecksummed(text + "1,2,3,4\n")).find("unexpected line after the trace"), std::string::npos);
  std::string v6 = text;
  v6.replace(v6.find("bed v4"), 6, "bed v6");
  EXPECT_NE(reason(v6).find("version 6 is not supported"), std::string::npos) << reason(v6);
  // Relabelled a preparation checkpoint (version 5), an impact's file is named by what it has.
  std::string v5 = text;
  v5.replace(v5.find("bed v4"), 6, "bed v5");
  EXPECT_NE(reason(v5).find("a version 5 file (a bed being prepared) has no projectile"), std::string::npos) << reason(v5);
  // What a build that reads older versions only says: the version line stops it.
  EXPECT_EQ(text.substr(0, text.find('\n')), "# regolith dem bed v4");
}

TEST(Impact, FroudeCollapseBetweenEarthAndLowGravity) {
  // Two beds of ~800 beads and six impacts, a quarter of an hour of CPU: REGOLITH_DEM_FULL=1.
  if (!std::getenv("REGOLITH_DEM_FULL")) GTEST_SKIP() << "set REGOLITH_DEM_FULL=1";
  double depth[2] = {0.0, 0.0};
  const double gs[2] = {9.81, 0.1};
  const int points = 3;   // single impacts on the small scene scatter by 10-30 %: average
  for (int i = 0; i < 2; ++i) {
    PrepareOptions p;
    p.gravity_mps2 = gs[i];
    p.seed = 2;
    const Bed bed = prepare_bed(small_scene(), p);
    for (int k = 0; k < points; ++k) {
      ImpactOptions o;
      o.velocity_mps = 1.0 * std::sqrt(gs[i] * bed.scene.projectile_diameter_m);
      o.seed = 1 + k;
      const ImpactResult r = run_impact(bed, o);
      ASSERT_EQ(r.status, ImpactStatus::stopped);
      depth[i] += r.summary.z_stop_m / bed.scene.projectile_diameter_m / points;
    }
  }
  // The required bound: z_stop / D at equal Fr within 10 % across gravities.
  EXPECT_NEAR(depth[1] / depth[0], 1.0, 0.10) << depth[0] << " " << depth[1];
}

}  // namespace
}  // namespace regolith::dem
