#include "regolith/dem/impact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "regolith/telemetry/measure.h"
#include "regolith/telemetry/trace.h"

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
  EXPECT_EQ(r.status, "stopped");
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

TEST(Impact, ItsTraceGoesThroughTheTelemetryLayerUnchanged) {
  // The contract: a DEM trace is read by the telemetry layer with no flags, and gives the
  // DEM's own depth and duration back.
  ImpactOptions o;
  o.velocity_mps = 0.6;
  const ImpactResult r = run_impact(tiny_bed(), o);
  const telemetry::Trace tr = telemetry::parse_trace(trace_csv(r), "dem trace", {});
  ASSERT_TRUE(tr.own_format);
  telemetry::MeasureOptions mo;
  mo.gravity_mps2 = *tr.gravity_mps2;
  mo.diameter_m = *tr.diameter_m;
  const telemetry::Measurement m = telemetry::measure(tr, mo);
  ASSERT_TRUE(m.z_stop_m && m.t_stop_s) << m.end_method << " flags " << m.flags.size()
                                        << (m.messages.empty() ? "" : m.messages[0]);
  // The DEM reports the first 0.1 ms sample past v* < 1e-2, telemetry the interpolated crossing:
  // they differ by at most one sample step in time and the depth covered in it.
  const double dt = r.trace[1].t - r.trace[0].t;
  EXPECT_NEAR(*m.t_stop_s, r.summary.t_stop_s, dt);
  EXPECT_NEAR(*m.z_stop_m, r.summary.z_stop_m, 2.0 * dt * 1e-2 * std::sqrt(mo.gravity_mps2 * mo.diameter_m));
  EXPECT_DOUBLE_EQ(m.v_c_mps, 0.6);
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
  EXPECT_EQ(r.status, "interrupted");
  EXPECT_EQ(r.trace.size(), 2u);   // t = 0 and the first sample
  ASSERT_TRUE(r.checkpoint.projectile.has_value());
  // The checkpoint is a bed file that reads back to the same state.
  const Bed back = parse_bed(serialize_bed(r.checkpoint));
  EXPECT_EQ(back.projectile->pos.z, r.checkpoint.projectile->pos.z);
  EXPECT_EQ(back.beads.z, r.checkpoint.beads.z);
  EXPECT_EQ(back.time_s, r.checkpoint.time_s);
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
      ASSERT_EQ(r.status, "stopped");
      depth[i] += r.summary.z_stop_m / bed.scene.projectile_diameter_m / points;
    }
  }
  // The required bound: z_stop / D at equal Fr within 10 % across gravities.
  EXPECT_NEAR(depth[1] / depth[0], 1.0, 0.10) << depth[0] << " " << depth[1];
}

}  // namespace
}  // namespace regolith::dem
