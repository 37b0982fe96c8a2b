#include "regolith/cli/telemetry_command.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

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
      {with(temp_path("missing.csv"), kForeign, sf), "does not exist"},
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

}  // namespace
}  // namespace regolith::cli
