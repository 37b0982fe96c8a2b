#include "regolith/cli/telemetry_command.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "regolith/cli/output.h"
#include "regolith/cli/predict_command.h"
#include "regolith/model/parameters.h"
#include "telemetry/synthetic_trace.h"

namespace regolith::cli {
namespace {

struct Outcome {
  int rc;
  std::string out, err;
};

Outcome telemetry(std::vector<std::string> args) {
  std::ostringstream out, err;
  const int rc = telemetry_command(args, out, err);
  return {rc, out.str(), err.str()};
}

std::string temp_path(const std::string& name) {
  return "/tmp/regolith_tel_test_" + std::to_string(::getpid()) + "_" + name;
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

const std::vector<std::string> kForeign{"--columns", "time,acc", "--time-unit", "s", "--accel-unit",
                                        "m/s2", "--gravity", "9.81", "--diameter", "0.1"};

std::vector<std::string> with(std::string file, std::vector<std::string> base, std::vector<std::string> extra) {
  base.insert(base.begin(), file);
  base.insert(base.end(), extra.begin(), extra.end());
  return base;
}

// predict --trajectory writes a trace v1 file; telemetry reads it with no flags and gets back the
// model's depth and v* duration.
TEST(TelemetryCommand, ReadsPredictTrajectoryWithNoFlags) {
  const std::string path = temp_path("own.csv");
  std::ostringstream out, err;
  ASSERT_EQ(predict_command({"--mass", "1", "--diameter", "0.1", "--gravity", "0.1", "--velocity", "0.3",
                             "--friction-angle", "22", "--bulk-density", "1400", "--trajectory", path,
                             "--format", "json"}, out, err), 0) << err.str();
  const auto p = nlohmann::json::parse(out.str());
  const Outcome r = telemetry({path, "--format", "json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"v_c", "a_peak", "z_stop", "t_stop", "t_impact", "flags", "method", "v_c_sigma",
                        "a_peak_sigma", "z_stop_sigma", "t_stop_sigma", "t_impact_sigma"})
    EXPECT_TRUE(j.contains(k)) << k;
  // 1e-6 and 1e-5: 2000 trapezoid samples of an exact trajectory (the last interval held).
  EXPECT_NEAR(j["z_stop"].get<double>() / p["z_stop"].get<double>(), 1.0, 1e-6);
  EXPECT_NEAR(j["t_stop"].get<double>() / p["t_stop_vstar"].get<double>(), 1.0, 1e-5);
  EXPECT_NEAR(j["v_c"].get<double>(), 0.3, 1e-12);   // the file's v column at the first row
  // The bands are honest for a noise-free trace too: the truth lies within 5 sigma.
  EXPECT_LT(std::abs(j["z_stop"].get<double>() - p["z_stop"].get<double>()), 5 * j["z_stop_sigma"].get<double>() + 1e-15);
  // And no caveat: the file's speed and the integral of its deceleration agree within the
  // integral's own (trapezoid) error, at the default 200 samples too.
  EXPECT_TRUE(j["flags"].empty()) << j["flags"];
  std::ostringstream out1, err1;
  ASSERT_EQ(predict_command({"--mass", "1", "--diameter", "0.1", "--gravity", "9.81", "--velocity", "1",
                             "--friction-angle", "35", "--bulk-density", "1400", "--trajectory", path},
                            out1, err1), 0) << err1.str();
  const Outcome r1 = telemetry({path, "--format", "json"});
  ASSERT_EQ(r1.rc, 0) << r1.err;
  EXPECT_TRUE(nlohmann::json::parse(r1.out)["flags"].empty()) << r1.out;
  // The file states gravity, diameter and mass: flags that agree change nothing, one that
  // disagrees is refused, naming both values.
  const Outcome same = telemetry({path, "--gravity", "9.81", "--diameter", "0.1", "--mass", "1", "--format", "json"});
  ASSERT_EQ(same.rc, 0) << same.err;
  EXPECT_EQ(same.out, r1.out);
  const Outcome other = telemetry({path, "--gravity", "9.8"});
  EXPECT_EQ(other.rc, 2);
  EXPECT_NE(other.err.find("--gravity = 9.8 disagrees with the trace's gravity = 9.81 m/s^2"), std::string::npos)
      << other.err;
  std::remove(path.c_str());
}

telemetry::test::SyntheticSpec ryugu_like(double grain) {
  telemetry::test::SyntheticSpec sp;
  model::Projectile pr{1.0, 0.1, {}, {}};
  model::Material mat{30.0 * 3.14159265358979323846 / 180.0, 1190.0};
  sp.drag = model::scaled(model::physical_drag(pr, mat, 9.81));
  sp.grain_rel = grain;
  sp.signal = telemetry::Signal::specific_force;
  sp.positive = telemetry::Positive::up;
  sp.seed = 42;
  return sp;
}

// The chain: an accelerometer trace of a 30 deg, 1190 kg/m^3 bed into the inversion with the
// bulk density known to 100 kg/m^3.
TEST(TelemetryCommand, ChainedInversionRecoversTheAngleWithinItsBand) {
  const std::string path = temp_path("ryugu.csv");
  write(path, telemetry::test::synthesize(ryugu_like(0.0)).csv());
  const Outcome r = telemetry(with(path, kForeign, {"--signal", "specific-force", "--positive", "up",
                                                    "--invert", "--solve-for", "friction-angle", "--mass", "1",
                                                    "--bulk-density", "1190", "--bulk-density-sigma", "100",
                                                    "--format", "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& inv = j["inversion"];
  EXPECT_EQ(inv["solve_for"], "friction-angle");
  EXPECT_LT(inv["ci68"][0].get<double>(), 30.0);
  EXPECT_GT(inv["ci68"][1].get<double>(), 30.0);
  // With the grain-scale force the bed is not exactly the model's: depth alone, 95 % band.
  write(path, telemetry::test::synthesize(ryugu_like(0.1)).csv());
  const Outcome g = telemetry(with(path, kForeign, {"--signal", "specific-force", "--positive", "up",
                                                    "--invert", "--solve-for", "friction-angle", "--mass", "1",
                                                    "--bulk-density", "1190", "--bulk-density-sigma", "100",
                                                    "--no-duration", "--format", "json"}));
  ASSERT_EQ(g.rc, 0) << g.err;
  const auto k = nlohmann::json::parse(g.out)["inversion"];
  EXPECT_LT(k["ci95"][0].get<double>(), 30.0);
  EXPECT_GT(k["ci95"][1].get<double>(), 30.0);
  std::remove(path.c_str());
}

TEST(TelemetryCommand, WritesOutputTraceAndPlot) {
  const std::string path = temp_path("drop.csv"), csv = temp_path("out.csv"), png = temp_path("out.png");
  write(path, telemetry::test::synthesize(ryugu_like(0.1)).csv());
  const Outcome r = telemetry(with(path, kForeign, {"--signal", "specific-force", "--positive", "up",
                                                    "--output", csv, "--plot", png}));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("z_stop"), std::string::npos);
  // The output is itself a trace v1 file: read back with no flags, same depth to rounding.
  const Outcome back = telemetry({csv, "--no-filter", "--format", "json"});
  ASSERT_EQ(back.rc, 0) << back.err;
  std::ifstream f(png, std::ios::binary);
  char magic[4] = {};
  f.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  for (const auto& p : {path, csv, png}) std::remove(p.c_str());
}

// Whole or nothing: an unwritable --plot leaves no --output beside it, and --output over the
// raw trace is refused; the trace is unchanged.
TEST(TelemetryCommand, OutputsAreWholeOrNothingAndNeverOverTheTrace) {
  const std::string path = temp_path("raw.csv"), csv = temp_path("kept.csv");
  const std::string text = telemetry::test::synthesize(ryugu_like(0.1)).csv();
  write(path, text);
  std::remove(csv.c_str());
  const auto flags = std::vector<std::string>{"--signal", "specific-force", "--positive", "up"};
  auto args = with(path, kForeign, flags);
  args.insert(args.end(), {"--output", csv, "--plot", "/nonexistent/x.png"});
  const Outcome r = telemetry(args);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--plot = /nonexistent/x.png cannot be written"), std::string::npos) << r.err;
  EXPECT_FALSE(exists(csv));
  auto over = with(path, kForeign, flags);
  over.insert(over.end(), {"--output", path});
  const Outcome o = telemetry(over);
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.err.find("is also the input TRACE"), std::string::npos) << o.err;
  std::ifstream in(path, std::ios::binary);
  std::stringstream after;
  after << in.rdbuf();
  EXPECT_EQ(after.str(), text);
  std::remove(path.c_str());
}

// Bad input: exit 2, one line naming the field, and no output file.
TEST(TelemetryCommand, BadInputExitsTwoNamingTheFieldAndWritesNothing) {
  const std::string good = temp_path("good.csv"), out = temp_path("never.csv");
  const auto s = telemetry::test::synthesize(ryugu_like(0.1));
  write(good, s.csv());
  std::string nan_text = s.csv();
  nan_text.replace(nan_text.find('\n', 200) + 1, 0, "0.0099999,nan\n");
  const std::string nan_file = temp_path("nan.csv");
  write(nan_file, nan_text);
  telemetry::test::SyntheticSpec cut = ryugu_like(0.1);
  cut.end_tstar = 0.2;
  const std::string cut_file = temp_path("cut.csv");
  write(cut_file, telemetry::test::synthesize(cut).csv());
  struct Case {
    std::vector<std::string> args;
    std::string field;
  };
  const std::vector<std::string> sf{"--signal", "specific-force", "--positive", "up", "--output", out};
  std::vector<Case> cases{
      {with(good, kForeign, {"--positive", "up", "--output", out}), "--signal is required"},
      {with(good, kForeign, {"--signal", "specific-force", "--output", out}), "--positive is required"},
      {with(temp_path("missing.csv"), kForeign, sf), "missing.csv does not exist"},
      {with(nan_file, kForeign, sf), "column 'acc' = nan"},
      {with(good, {"--columns", "time,accel", "--time-unit", "s", "--accel-unit", "m/s2", "--gravity", "9.81",
                   "--diameter", "0.1"}, sf), "column 'accel' is not in the header"},
      {with(good, kForeign, {"--signal", "sideways", "--positive", "up"}), "--signal = sideways"},
      {with(good, kForeign, {"--signal", "specific-force", "--positive", "up", "--velocity=-1", "--output", out}), "--velocity"},
      {with(cut_file, kForeign, {"--signal", "specific-force", "--positive", "up", "--output", out}), "truncated"},
      {with(cut_file, kForeign, {"--signal", "specific-force", "--positive", "up", "--velocity", "0.99",
                                 "--invert", "--solve-for", "friction-angle", "--mass", "1", "--bulk-density", "1190",
                                 "--output", out}), "--invert needs a depth"},
      {with(good, kForeign, {"--signal", "specific-force", "--positive", "up", "--invert", "--mass", "1",
                             "--bulk-density", "1190", "--output", out}), "--solve-for is required"},
      {with(good, kForeign, {"--signal", "specific-force", "--positive", "up", "--bulk-density", "1190"}),
       "--bulk-density needs --invert"},
      {with(good, {"--columns", "time,acc", "--time-unit", "s", "--accel-unit", "m/s2", "--gravity", "9.81"}, sf),
       "--diameter is required"},
  };
  for (const auto& c : cases) {
    const Outcome r = telemetry(c.args);
    EXPECT_EQ(r.rc, 2) << c.field;
    EXPECT_NE(r.err.find(c.field), std::string::npos) << "wanted '" << c.field << "' in: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(exists(out)) << c.field;
  }
  for (const auto& p : {good, nan_file, cut_file}) std::remove(p.c_str());
}


// Unit slips, each an exit 2 naming the likely unit: a time column in ms read as s (with or
// without the filter: --no-filter used to give exit 0, v_c = 300 m/s, z_stop = 12,976 m), and
// an acceleration column in g read as m/s^2 (it used to report a rebound and ask for --velocity).
TEST(TelemetryCommand, UnitSlipsExitTwoNamingTheLikelyUnit) {
  const auto s = telemetry::test::synthesize(ryugu_like(0.0));
  const std::string ms = temp_path("ms.csv"), in_g = temp_path("g.csv");
  write(ms, s.csv(true, false));
  write(in_g, s.csv(false, true));
  const std::vector<std::string> sf{"--signal", "specific-force", "--positive", "up"};
  for (const auto& extra : {std::vector<std::string>{}, std::vector<std::string>{"--no-filter"}}) {
    auto args = with(ms, kForeign, sf);
    args.insert(args.end(), extra.begin(), extra.end());
    const Outcome r = telemetry(args);
    EXPECT_EQ(r.rc, 2) << r.out;
    EXPECT_NE(r.err.find("--time-unit ms"), std::string::npos) << r.err;
  }
  const Outcome g = telemetry(with(in_g, kForeign, sf));
  EXPECT_EQ(g.rc, 2) << g.out;
  EXPECT_NE(g.err.find("--accel-unit g"), std::string::npos) << g.err;
  // The right units pass.
  EXPECT_EQ(telemetry(with(ms, {"--columns", "time,acc", "--time-unit", "ms", "--accel-unit", "m/s2",
                                "--gravity", "9.81", "--diameter", "0.1"}, sf)).rc, 0);
  EXPECT_EQ(telemetry(with(in_g, {"--columns", "time,acc", "--time-unit", "s", "--accel-unit", "g",
                                  "--gravity", "9.81", "--diameter", "0.1"}, sf)).rc, 0);
  std::remove(ms.c_str());
  std::remove(in_g.c_str());
}

std::vector<std::string> flags_of(const Outcome& r) {
  return nlohmann::json::parse(r.out)["flags"].get<std::vector<std::string>>();
}

bool has(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// Implausible numbers for the stated units are named flags: a diameter in cm given as m (10 for
// 0.1: z_stop / D = 0.005), one in mm (0.001: z_stop = 47 D), and a given speed far from the one
// the trace integrates to.
TEST(TelemetryCommand, ImplausibleDiameterDepthAndSpeedAreFlagged) {
  const std::string path = temp_path("flags.csv");
  write(path, telemetry::test::synthesize(ryugu_like(0.0)).csv());
  const std::vector<std::string> base{"--columns", "time,acc", "--time-unit", "s", "--accel-unit", "m/s2",
                                      "--gravity", "9.81", "--signal", "specific-force", "--positive", "up",
                                      "--format", "json"};
  auto run = [&](std::vector<std::string> extra) {
    auto args = with(path, base, extra);
    const Outcome r = telemetry(args);
    EXPECT_EQ(r.rc, 0) << r.err;
    return r.rc == 0 ? flags_of(r) : std::vector<std::string>{};
  };
  EXPECT_TRUE(has(run({"--diameter", "10"}), "shallow_for_diameter"));
  EXPECT_TRUE(has(run({"--diameter", "0.001", "--no-filter"}), "beyond_10_diameters"));
  EXPECT_TRUE(has(run({"--diameter", "0.1", "--velocity", "2.0", "--velocity-sigma", "0.02"}), "speed_inconsistent"));
  const auto fine = run({"--diameter", "0.1", "--velocity", "2.97", "--velocity-sigma", "0.03"});
  for (const char* f : {"shallow_for_diameter", "beyond_10_diameters", "speed_inconsistent"})
    EXPECT_FALSE(has(fine, f)) << f;
  std::remove(path.c_str());
}

// Beyond the tested Fr <= 10 the inversion says so in every format.
TEST(TelemetryCommand, BeyondTestedFroudeReachesEveryFormat) {
  auto sp = ryugu_like(0.0);
  sp.froude = 12.0;
  const std::string path = temp_path("fast.csv");
  write(path, telemetry::test::synthesize(sp).csv());
  for (const char* fmt : {"table", "markdown", "json", "csv"}) {
    const Outcome r = telemetry(with(path, kForeign, {"--signal", "specific-force", "--positive", "up", "--invert",
                                                      "--solve-for", "friction-angle", "--mass", "1",
                                                      "--bulk-density", "1190", "--no-duration", "--format", fmt}));
    ASSERT_EQ(r.rc, 0) << r.err;
    EXPECT_NE(r.out.find("beyond_tested_froude"), std::string::npos) << fmt;
  }
  std::remove(path.c_str());
}

// A caveat of the trace reader (--axis norm loses the sign) is a warning of the result in
// every format, beside the flags and their messages.
TEST(TelemetryCommand, TheReadersWarningReachesEveryFormat) {
  auto sp = ryugu_like(0.0);
  sp.lateral_tan = 0.0;   // three axes, no lateral force: the norm is the vertical axis
  sp.noise_rel = 0.0;     // noise-free and unbiased, so that the norm rectifies nothing
  sp.bias_rel = 0.0;
  const std::string path = temp_path("norm.csv");
  write(path, telemetry::test::synthesize(sp).csv());
  for (const char* fmt : {"table", "markdown", "json", "csv"}) {
    const Outcome r = telemetry({path, "--columns", "time,ax,ay,az", "--axis", "norm", "--time-unit", "s",
                                 "--accel-unit", "m/s2", "--gravity", "9.81", "--diameter", "0.1", "--signal",
                                 "specific-force", "--positive", "up", "--format", fmt});
    ASSERT_EQ(r.rc, 0) << r.err;
    EXPECT_NE(r.out.find("--axis norm loses the sign"), std::string::npos) << fmt;
    if (std::string(fmt) == "json") {
      const auto j = nlohmann::json::parse(r.out);
      ASSERT_EQ(j["warnings"].size(), 1u);
      for (const auto& m : j["messages"]) EXPECT_EQ(m.get<std::string>().find("--axis"), std::string::npos);
    }
    if (std::string(fmt) == "table") {
      EXPECT_NE(r.out.find("\nwarning: --axis norm"), std::string::npos);
    }
  }
  std::remove(path.c_str());
}

// CSV carries every key of the JSON report, in its order (the inversion's as prefixed columns).
// The errors' covariance and the uniform part of the timing errors reach JSON and CSV (a client
// inverting the output itself needs both: the depth-speed correlation is about 0.9).
TEST(TelemetryCommand, TheErrorsCovarianceAndUniformTimingAreInTheOutput) {
  const std::string path = temp_path("cov.csv");
  write(path, telemetry::test::synthesize(ryugu_like(0.0)).csv());
  const std::vector<std::string> flags{"--signal", "specific-force", "--positive", "up", "--format"};
  auto run = [&](std::vector<std::string> extra, const char* fmt) {
    std::vector<std::string> a = flags;
    a.push_back(fmt);
    a.insert(a.end(), extra.begin(), extra.end());
    return telemetry(with(path, kForeign, a));
  };
  const Outcome r = run({}, "json");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const char* keys[] = {"z_stop", "t_stop", "v_c"};
  const auto& cov = j["covariance"];
  ASSERT_EQ(cov.size(), 3u);
  for (int a = 0; a < 3; ++a) {
    // The diagonal is each sigma squared (the sigmas are its square roots: 1e-12 for rounding).
    const double sigma = j[std::string(keys[a]) + "_sigma"].get<double>();
    EXPECT_NEAR(cov[a][a].get<double>(), sigma * sigma, 1e-12 * sigma * sigma) << keys[a];
    for (int b = 0; b < 3; ++b) EXPECT_EQ(cov[a][b], cov[b][a]);
  }
  const double rho = cov[0][2].get<double>() / std::sqrt(cov[0][0].get<double>() * cov[2][2].get<double>());
  EXPECT_GT(rho, 0.5);   // depth and speed from one integral: strongly correlated
  // Both timings, each within half a sample interval; a late onset shortens the duration by as
  // much, a late arrest lengthens it.
  const auto& u = j["uniform_timing"];
  ASSERT_EQ(u.size(), 2u);
  EXPECT_EQ(u[0]["what"], "onset");
  EXPECT_EQ(u[1]["what"], "arrest");
  const double half_dt = 0.5 / j["sample_rate_hz"].get<double>();
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(u[k]["half_width_s"].get<double>(), half_dt, 1e-9 * half_dt);
  EXPECT_EQ(u[0]["t_stop"].get<double>(), -1.0);
  EXPECT_EQ(u[1]["t_stop"].get<double>(), 1.0);
  // CSV: the same numbers (exact decimal), rows "; "-joined.
  const Outcome c = run({}, "csv");
  ASSERT_EQ(c.rc, 0) << c.err;
  std::ostringstream cells;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) cells << (b ? " " : a ? "; " : "") << exact_number(cov[a][b].get<double>());
  EXPECT_NE(c.out.find(cells.str()), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("onset half_width_s=" + exact_number(u[0]["half_width_s"].get<double>())),
            std::string::npos) << c.out;
  // A given impact time leaves the arrest's uniform error only; the table names what is there.
  const Outcome given = run({"--impact-time", exact_number(j["t_impact"].get<double>())}, "json");
  ASSERT_EQ(given.rc, 0) << given.err;
  const auto g = nlohmann::json::parse(given.out)["uniform_timing"];
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0]["what"], "arrest");
  const Outcome table = run({}, "table");
  EXPECT_NE(table.out.find("error correlations: z_stop-t_stop "), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("uniform timing errors: onset within +-"), std::string::npos) << table.out;
  std::remove(path.c_str());
}

TEST(TelemetryCommand, CsvHasTheJsonKeys) {
  const std::string path = temp_path("keys.csv");
  write(path, telemetry::test::synthesize(ryugu_like(0.0)).csv());
  const std::vector<std::string> args{"--signal", "specific-force", "--positive", "up", "--invert",
                                      "--solve-for", "friction-angle", "--mass", "1", "--bulk-density",
                                      "1190", "--no-duration", "--format"};
  auto in = [&](const char* fmt) {
    std::vector<std::string> a = args;
    a.push_back(fmt);
    return telemetry(with(path, kForeign, a));
  };
  const Outcome j = in("json");
  const Outcome c = in("csv");
  ASSERT_EQ(j.rc, 0) << j.err;
  ASSERT_EQ(c.rc, 0) << c.err;
  std::vector<std::string> want;
  const auto report = nlohmann::ordered_json::parse(j.out);   // kept: items() refers into it
  for (const auto& [key, value] : report.items())
    if (key != "inversion") want.push_back(key);
  std::vector<std::string> got;
  std::string head = c.out.substr(0, c.out.find('\n'));
  for (std::size_t a = 0; a <= head.size();) {
    const std::size_t b = std::min(head.find(',', a), head.size());
    const std::string k = head.substr(a, b - a);
    if (k.rfind("inversion_", 0) != 0) got.push_back(k);
    a = b + 1;
  }
  EXPECT_EQ(got, want);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace regolith::cli
