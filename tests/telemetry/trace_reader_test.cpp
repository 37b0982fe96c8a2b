#include "regolith/telemetry/trace.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "regolith/telemetry/butterworth.h"

namespace regolith::telemetry {
namespace {

ReadOptions foreign() {
  ReadOptions o;
  o.columns = {"time", "acc"};
  o.time_scale_s = 1.0;
  o.accel_scale_mps2 = 1.0;
  o.signal = Signal::kinematic;
  o.positive = Positive::down;
  o.gravity_mps2 = 9.81;
  return o;
}

std::string rows(int n, double dt = 1e-3, double a = 1.0) {
  std::string s = "time,acc\n";
  for (int i = 0; i < n; ++i) s += std::to_string(i * dt) + "," + std::to_string(a) + "\n";
  return s;
}

std::string error_of(const std::string& text, const ReadOptions& o) {
  try {
    parse_trace(text, "f.csv", o);
  } catch (const TraceError& e) {
    return e.what();
  }
  return "";
}

TEST(TraceReader, SpecificForceOnAnUpAxisAtRestIsZeroKinematic) {
  ReadOptions o = foreign();
  o.signal = Signal::specific_force;
  o.positive = Positive::up;
  o.accel_scale_mps2 = kStandardGravity;   // column in g
  o.time_scale_s = 1e-3;                    // column in ms
  const Trace t = parse_trace(rows(20, 1.0, 9.81 / kStandardGravity), "f.csv", o);
  // +g on an up axis at rest: kinematic 0 (to the 6 digits of the cells).
  for (double a : t.a_mps2) EXPECT_NEAR(a, 0.0, 1e-5);
  EXPECT_NEAR(t.t_s[1], 1e-3, 1e-15);
  // In free fall an accelerometer reads 0: kinematic +g downward.
  const Trace f = parse_trace(rows(20, 1.0, 0.0), "f.csv", o);
  EXPECT_DOUBLE_EQ(f.a_mps2[5], 9.81);
}

TEST(TraceReader, ADecelerationIsPositiveOnAnUpAxis) {
  ReadOptions o = foreign();
  o.positive = Positive::up;
  const Trace t = parse_trace(rows(20, 1e-3, 50.0), "f.csv", o);
  EXPECT_DOUBLE_EQ(t.a_mps2[0], -50.0);   // kinematic, positive down: decelerating
}

TEST(TraceReader, OwnFormatNeedsNoFlagsAndRefusesThem) {
  std::string s = "# regolith trace v1\n# gravity_mps2 = 0.1\n# diameter_m = 0.1\n# mass_kg = 1\nt,z,v,a\n";
  for (int i = 0; i < 20; ++i) s += std::to_string(i * 1e-3) + ",0,1,-2\n";
  const Trace t = parse_trace(s, "own.csv", ReadOptions{});
  EXPECT_TRUE(t.own_format);
  EXPECT_EQ(*t.gravity_mps2, 0.1);
  EXPECT_EQ(t.a_mps2[3], -2.0);
  // Twenty equal samples at the column's maximum would read as a clipped sensor in a foreign
  // file; in a simulation's record (a free flight reads a = g exactly) they are not.
  EXPECT_EQ(t.clipped_runs, 0u);
  EXPECT_NE(error_of(s, foreign()).find("do not apply"), std::string::npos);
}

TEST(TraceReader, BadInputNamesTheLineAndField) {
  const std::string base = rows(20);
  struct Case {
    std::string text, expected;
  };
  std::vector<Case> cases{
      {"time,acc\n0,1\n0.001,\n" + base.substr(9), "line 3: column 'acc' is empty"},
      {"time,acc\n0,1\n0.001,nan\n" + base.substr(9), "line 3: column 'acc' = nan is not a finite number"},
      {"time,acc\n0,1\n0.001,abc\n" + base.substr(9), "'abc' is not a number"},
      {"time,acc\n0,1\n0,1\n" + base.substr(9), "line 3: time time = 0 is not after the previous 0"},
      {"time,acc\n0.002,1\n0.001,1\n" + base.substr(9), "must increase strictly"},
      {"time,acc\n0,1\n0.001\n" + base.substr(9), "line 3: column 'acc' is missing"},
      {rows(20) + "0.1,1\n", "gap of"},
      {rows(5), "at least 16"},
      {"t,acc\n" + base.substr(9), "column 'time' is not in the header"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of(c.text, foreign());
    EXPECT_NE(e.find(c.expected), std::string::npos) << "got: " << e << "\nwanted: " << c.expected;
  }
}

TEST(TraceReader, ForeignFileNeedsSignalAndPositive) {
  ReadOptions o = foreign();
  o.signal.reset();
  EXPECT_NE(error_of(rows(20), o).find("--signal is required"), std::string::npos);
  o = foreign();
  o.positive.reset();
  EXPECT_NE(error_of(rows(20), o).find("--positive is required"), std::string::npos);
  o = foreign();
  o.columns = {"time", "ax", "ay", "az"};
  EXPECT_NE(error_of(rows(20), o).find("--axis is required"), std::string::npos);
}

TEST(TraceReader, NormWarnsThatItLosesTheSign) {
  ReadOptions o = foreign();
  o.columns = {"time", "ax", "ay", "az"};
  o.axis = Axis::norm;
  std::string s = "time,ax,ay,az\n";
  for (int i = 0; i < 20; ++i) s += std::to_string(i * 1e-3) + ",3,0,4\n";
  EXPECT_NE(error_of(s, o).find("--positive = down is not accepted with --axis norm"), std::string::npos);
  o.positive = Positive::up;
  const Trace t = parse_trace(s, "f.csv", o);
  EXPECT_DOUBLE_EQ(t.a_mps2[0], -5.0);
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_NE(t.warnings[0].find("loses the sign"), std::string::npos);
}

// The filter: |H|^2 = 1/2 at the cut-off after the two passes, unit gain at DC, zero phase.
TEST(Butterworth, HalfAmplitudeAtCutoffUnitDcAndZeroPhase) {
  const double fs = 1e4, fc = 500.0, kPi = 3.14159265358979323846;
  const Biquad q = butterworth_lowpass(fc, fs);
  std::vector<double> x(20000), c(20000, 3.0);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::cos(2 * kPi * fc * i / fs);
  const auto y = filtfilt(q, x, default_pad(fc, fs));
  // Mid-record, away from the ends: amplitude 0.5 to 1e-6 (pre-warped design), peaks in place.
  for (std::size_t i = 10000; i < 10020; i += 20) EXPECT_NEAR(y[i], 0.5 * x[i], 1e-6);
  const auto yc = filtfilt(q, c, default_pad(fc, fs));
  for (double v : yc) EXPECT_NEAR(v, 3.0, 1e-12);   // rounding only
  // Nine times the cut-off: 1 / (1 + 9^4) per pass in amplitude squared, so 1.5e-4 after both.
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::cos(2 * kPi * 10 * fc * i / fs * 0.9);
  const auto yh = filtfilt(q, x, default_pad(fc, fs));
  EXPECT_LT(std::abs(yh[10000]), 2e-3);
}

}  // namespace
}  // namespace regolith::telemetry
