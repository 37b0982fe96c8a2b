#include "regolith/telemetry/trace.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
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

TEST(TraceReader, ReadingChoicesByNameAndOneLineForAnyOther) {
  ReadOptions o;
  set_reading_choice(o, "signal", "specific-force");
  EXPECT_EQ(o.signal, Signal::specific_force);
  set_reading_choice(o, "signal", "specific_force");   // Python's spelling
  EXPECT_EQ(o.signal, Signal::specific_force);
  set_reading_choice(o, "positive", "up");
  EXPECT_EQ(o.positive, Positive::up);
  set_reading_choice(o, "axis", "norm");
  EXPECT_EQ(o.axis, Axis::norm);
  set_reading_choice(o, "time-unit", "ms");
  EXPECT_EQ(o.time_scale_s, 1e-3);
  set_reading_choice(o, "accel-unit", "g");
  EXPECT_EQ(o.accel_scale_mps2, kStandardGravity);
  try {
    set_reading_choice(o, "accel-unit", "ft/s2");
    FAIL() << "accepted ft/s2";
  } catch (const TraceError& e) {
    EXPECT_STREQ(e.what(), "--accel-unit = ft/s2 is not accepted: use m/s2 or g (9.80665 m/s^2)");
  }
  EXPECT_THROW(set_reading_choice(o, "colour", "red"), std::invalid_argument);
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

// A trace v1 file with one header line replaced.
std::string own_with(const std::string& key, const std::string& value) {
  std::string s = "# regolith trace v1\n# gravity_mps2 = 9.81\n# diameter_m = 0.1\n# mass_kg = 1\n"
                  "# froude = 1\nt,z,v,a\n";
  for (int i = 0; i < 20; ++i) s += std::to_string(i * 1e-3) + ",0,1,-2\n";
  const std::size_t at = s.find("# " + key + " = ");
  return s.replace(at, s.find('\n', at) - at, "# " + key + " = " + value);
}

TEST(TraceReader, OwnFormatHeaderValuesAreNumbersInTheirRange) {
  // These gave "max_size()" or "bad_alloc" (exit 1) in the measurement, or were read as the
  // number before the garbage (exit 0).
  struct Case {
    std::string key, value, expected;
  };
  const std::vector<Case> cases{
      {"gravity_mps2", "1e-30", "own.csv line 2: gravity_mps2 = '1e-30' is out of range; accepted: 1e-06 m/s^2 to 1000 m/s^2"},
      {"diameter_m", "1e30", "own.csv line 3: diameter_m = '1e30' is out of range; accepted: 0.0001 m to 100 m"},
      {"mass_kg", "0", "own.csv line 4: mass_kg = '0' is out of range; accepted: 1e-09 kg to 1e+09 kg"},
      {"gravity_mps2", "9.81abc", "own.csv line 2: gravity_mps2 = '9.81abc' is not a number"},
      {"diameter_m", "0.1 mm", "own.csv line 3: diameter_m = '0.1 mm' is not a number"},
      {"mass_kg", "1_0", "own.csv line 4: mass_kg = '1_0' is not a number"},
      {"gravity_mps2", "1e999", "own.csv line 2: gravity_mps2 = '1e999' is out of range; accepted: 1e-06 m/s^2 to 1000 m/s^2"},
      {"gravity_mps2", "nan", "own.csv line 2: gravity_mps2 = 'nan' is out of range; accepted: 1e-06 m/s^2 to 1000 m/s^2"},
      {"froude", "-1", "own.csv line 5: froude = '-1' is out of range; accepted: finite and >= 0"},
      {"froude", "1x", "own.csv line 5: froude = '1x' is not a number"},
  };
  for (const auto& c : cases) {
    std::string e;
    try {
      parse_trace(own_with(c.key, c.value), "own.csv", ReadOptions{});
    } catch (const TraceError& x) {
      e = x.what();
    }
    EXPECT_EQ(e, c.expected) << c.key << " = " << c.value;
  }
  // The ends of each range are accepted.
  EXPECT_EQ(*parse_trace(own_with("gravity_mps2", "1e-6"), "own.csv", {}).gravity_mps2, 1e-6);
  EXPECT_EQ(*parse_trace(own_with("diameter_m", "100"), "own.csv", {}).diameter_m, 100.0);
  EXPECT_EQ(*parse_trace(own_with("froude", "0"), "own.csv", {}).froude, 0.0);
}

TEST(TraceReader, SpreadsheetDialects) {
  // A byte-order mark before the header (or before "# regolith trace v1") and CRLF line ends.
  std::string crlf = "\xEF\xBB\xBF";
  for (char c : rows(20)) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_EQ(parse_trace(crlf, "f.csv", foreign()).t_s.size(), 20u);
  EXPECT_TRUE(parse_trace("\xEF\xBB\xBF" + own_with("mass_kg", "1"), "own.csv", {}).own_format);
  // Semicolons or tabs: the separator is named, not a column reported missing.
  EXPECT_EQ(error_of("time;acc\n0;1\n", foreign()),
            "f.csv line 1: the header is read as one column; its names are separated by ';' "
            "(semicolon), but the file must be comma-separated (numbers with a decimal point)");
  EXPECT_NE(error_of("time\tacc\n0\t1\n", foreign()).find("separated by a tab"), std::string::npos);
}

TEST(TraceReader, CellsThatOverflowOnceConvertedAreNamed) {
  ReadOptions o = foreign();
  o.accel_scale_mps2 = kStandardGravity;
  std::string s = rows(20);
  s.replace(s.find("\n0.003000,1.000000"), 18, "\n0.003000,1e308");
  EXPECT_EQ(error_of(s, o), "f.csv line 5: column 'acc' is beyond the range of a double once converted to m/s^2");
}

TEST(TraceReader, AFolderOrAMissingFileIsNamed) {
  const std::string dir = ::testing::TempDir();
  try {
    read_trace_file(dir, foreign());
    ADD_FAILURE() << "a folder was read";
  } catch (const TraceError& e) {
    EXPECT_EQ(std::string(e.what()), "trace file = " + dir + " is a directory, not a file");
  }
  EXPECT_THROW(read_trace_file(dir + "/none-such.csv", foreign()), TraceError);
  EXPECT_NE(error_of("", foreign()).find("no header line"), std::string::npos);   // /dev/null, empty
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

// Samples in memory are read as the same samples in a CSV are: the same conversion, the same
// laterals, signal text, warnings and clipping count, to the bit.
TEST(TraceFromSamples, IsTheCsvReadingOfTheSameSamples) {
  std::vector<double> t, ax, ay, az;
  std::string csv = "time,ax,ay,az\n";
  for (int i = 0; i < 40; ++i) {
    t.push_back(i * 1.25e-4);
    ax.push_back(0.1 * std::sin(i));
    ay.push_back(i % 7 == 0 ? 2.0 : -0.05 * i);
    az.push_back(i < 20 ? 0.0 : 9.5 + 0.01 * i);
    char line[160];
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g\n", t.back(), ax.back(), ay.back(), az.back());
    csv += line;
  }
  for (Axis axis : {Axis::z, Axis::x, Axis::norm}) {
    ReadOptions o = foreign();
    o.columns = {"time", "ax", "ay", "az"};
    o.axis = axis;
    o.signal = Signal::specific_force;
    o.positive = Positive::up;
    const Trace a = parse_trace(csv, "f.csv", o);
    const Trace b = trace_from_samples(t, {ax, ay, az}, o, "arrays");
    EXPECT_EQ(a.t_s, b.t_s);
    EXPECT_EQ(a.a_mps2, b.a_mps2);
    EXPECT_EQ(a.lateral1_mps2, b.lateral1_mps2);
    EXPECT_EQ(a.lateral2_mps2, b.lateral2_mps2);
    EXPECT_EQ(a.signal_text, b.signal_text);
    EXPECT_EQ(a.warnings, b.warnings);
    EXPECT_EQ(a.clipped_runs, b.clipped_runs);
    EXPECT_FALSE(b.own_format);
  }
  ReadOptions o = foreign();
  const Trace one = trace_from_samples(t, {az}, o, "arrays");
  EXPECT_EQ(one.a_mps2, az);   // kinematic, positive down, m/s^2: as given
}

TEST(TraceFromSamples, BadSamplesAreNamedByElement) {
  const std::vector<double> t{0, 1e-3, 2e-3}, a{1, 2, 3};
  auto error = [](const std::vector<double>& tt, const std::vector<std::vector<double>>& axes,
                  const ReadOptions& o) -> std::string {
    try {
      trace_from_samples(tt, axes, o, "arrays");
    } catch (const TraceError& e) {
      return e.what();
    }
    return "";
  };
  std::vector<double> t20, a20(20, 1.0);
  for (int i = 0; i < 20; ++i) t20.push_back(i * 1e-3);
  EXPECT_NE(error(t, {a}, foreign()).find("has 3 data rows; at least 16"), std::string::npos);
  EXPECT_NE(error(t20, {a}, foreign()).find("a has 3 samples and t has 20"), std::string::npos);
  EXPECT_NE(error(t20, {a20, a20}, foreign()).find("not 2"), std::string::npos);
  std::vector<double> bad = a20;
  bad[5] = std::nan("");
  EXPECT_NE(error(t20, {bad}, foreign()).find("arrays element 5: a = nan is not a finite number"),
            std::string::npos);
  std::vector<double> back = t20;
  back[9] = back[8];
  EXPECT_NE(error(back, {a20}, foreign()).find("arrays element 9: time t"), std::string::npos);
  ReadOptions no_signal = foreign();
  no_signal.signal.reset();
  EXPECT_NE(error(t20, {a20}, no_signal).find("--signal is required"), std::string::npos);
}

TEST(GivenOrStated, TakesEitherAloneAndRefusesADisagreement) {
  EXPECT_EQ(given_or_stated("--gravity", 9.81, std::nullopt, "m/s^2", true), 9.81);
  EXPECT_EQ(given_or_stated("--gravity", std::nullopt, 0.1, "m/s^2", true), 0.1);
  EXPECT_EQ(given_or_stated("--gravity", 0.1 * (1 + 1e-13), 0.1, "m/s^2", true), 0.1 * (1 + 1e-13));   // agrees
  EXPECT_FALSE(given_or_stated("--mass", std::nullopt, std::nullopt, "kg", false));
  auto message = [](const std::string& field, std::optional<double> given, std::optional<double> stated) {
    try {
      given_or_stated(field, given, stated, "m", true);
    } catch (const TraceError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("--diameter", 0.1, 0.04),
            "--diameter = 0.1 disagrees with the trace's diameter = 0.04 m (leave it out: the trace v1 file states it)");
  EXPECT_EQ(message("diameter=", 0.1, 0.04),
            "diameter=0.1 disagrees with the trace's diameter = 0.04 m (leave it out: the trace v1 file states it)");
  EXPECT_EQ(message("--diameter", std::nullopt, std::nullopt), "--diameter is required (m): the trace does not give it");
  EXPECT_NE(message("--diameter", -1.0, std::nullopt).find("--diameter = -1 is out of range"), std::string::npos);
  EXPECT_NE(message("--diameter", std::numeric_limits<double>::infinity(), 0.1).find("out of range"), std::string::npos);
}

}  // namespace
}  // namespace regolith::telemetry
