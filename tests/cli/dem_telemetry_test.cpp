// dem impact and dem sweep report z_stop, t_stop and a_peak as the telemetry layer measures the
// run's trace: the numbers `regolith telemetry` prints for the written --trace file.
#include "regolith/cli/dem_telemetry.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "cli/command_outcome.h"
#include "regolith/cli/csv.h"
#include "regolith/cli/dem_command.h"
#include "regolith/cli/errors.h"
#include "regolith/cli/telemetry_command.h"
#include "regolith/dem/bed.h"
#include "regolith/dem/impact.h"
#include "regolith/dem/scene.h"
#include "regolith/telemetry/measure.h"
#include "regolith/telemetry/trace.h"

namespace regolith::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using test::Outcome;
using test::run_command;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("regolith_dem_telemetry_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string slurp(const fs::path& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

fs::path bed_dir() {
  return fs::temp_directory_path() / ("regolith_dem_telemetry_test_" + std::to_string(::getpid()) + "_bed");
}
// The shared bed goes when the test program ends.
struct RemoveBed : ::testing::Environment {
  void TearDown() override { fs::remove_all(bed_dir()); }
};
[[maybe_unused]] ::testing::Environment* const kRemoveBed = ::testing::AddGlobalTestEnvironment(new RemoveBed);

// The 230-bead bed of the CI tests (8 cm container, 4 cm fill, 4 cm sphere), prepared once.
const std::string& tiny_bed() {
  static const std::string path = [] {
    const std::string p = (scratch("bed") / "tiny.bed").string();
    const Outcome o = run_command(dem_command, {"prepare", "--gravity", "9.81", "--scene", "small",
                                                "--container-diameter", "0.08", "--bed-depth", "0.04",
                                                "--out", p, "--quiet"});
    EXPECT_EQ(o.rc, 0) << o.err;
    return p;
  }();
  return path;
}

Json dem_json(const std::vector<std::string>& args) {
  const Outcome o = run_command(dem_command, args);
  EXPECT_EQ(o.rc, 0) << o.err;
  return Json::parse(o.out);
}

Json telemetry_json(const fs::path& trace) {
  const Outcome o = run_command(telemetry_command, {trace.string(), "--format", "json"});
  EXPECT_EQ(o.rc, 0) << o.err;
  return Json::parse(o.out);
}

struct Rows {
  std::vector<double> t, z;
};
Rows rows_of(const std::string& trace_v1) {
  Rows r;
  std::istringstream in(trace_v1);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    std::istringstream w(line);
    double t, z;
    char comma;
    w >> t >> comma >> z;
    r.t.push_back(t), r.z.push_back(z);
  }
  return r;
}

TEST(DemTelemetry, ImpactReportsWhatRegolithTelemetryMeasuresOfItsTrace) {
  const fs::path trace = scratch("impact") / "impact.csv";
  const Json j = dem_json({"impact", "--bed", tiny_bed(), "--froude", "1", "--trace", trace.string(), "--format",
                           "json", "--quiet"});
  const Json m = telemetry_json(trace);
  ASSERT_EQ(j["status"], "stopped");
  // The same numbers, to the digit: the JSON carries shortest round-trip doubles.
  for (const char* k : {"z_stop", "t_stop", "a_peak"}) {
    ASSERT_TRUE(j[k].is_number()) << k;
    EXPECT_EQ(j[k].get<double>(), m[k].get<double>()) << k;
  }
  EXPECT_EQ(j["flags"], m["flags"]);
  EXPECT_TRUE(j["flags"].empty()) << j["flags"];
  EXPECT_EQ(j["z_stop_over_d"].get<double>(), j["z_stop"].get<double>() / 0.04);
  // The method, in the telemetry layer's own words.
  const std::string extraction = j["extraction"].get<std::string>();
  EXPECT_EQ(extraction.rfind("regolith telemetry", 0), 0u) << extraction;
  EXPECT_NE(extraction.find(m["method"]["end"].get<std::string>()), std::string::npos) << extraction;
  EXPECT_NE(extraction.find(m["method"]["filter"].get<std::string>()), std::string::npos) << extraction;

  // Against the DEM's own stop (the trace's last row is the first sample with v* < 1e-2): the
  // telemetry layer interpolates the crossing inside the last sample interval.
  const Rows r = rows_of(slurp(trace));
  ASSERT_GE(r.t.size(), 2u);
  const std::size_t n = r.t.size();
  EXPECT_GT(j["t_stop"].get<double>(), r.t[n - 2]);
  EXPECT_LE(j["t_stop"].get<double>(), r.t[n - 1]);
  EXPECT_GE(j["z_stop"].get<double>(), std::min(r.z[n - 2], r.z[n - 1]));
  EXPECT_LE(j["z_stop"].get<double>(), std::max(r.z[n - 2], r.z[n - 1]));
  // a_peak is filtered (Appendix B); the raw samples' largest deceleration is reported beside it.
  EXPECT_GT(j["a_peak_unfiltered"].get<double>(), 0.0);
  fs::remove_all(trace.parent_path());
}

TEST(DemTelemetry, TimeCappedRunIsReportedTruncatedWithoutAStop) {
  // At 10 ms the sphere still decelerates hard (tens of m/s^2, at a few dm/s): no arrest yet.
  const fs::path trace = scratch("capped") / "capped.csv";
  const Outcome o = run_command(dem_command, {"impact", "--bed", tiny_bed(), "--froude", "1", "--time-cap", "0.01",
                                              "--trace", trace.string(), "--format", "json", "--quiet"});
  ASSERT_EQ(o.rc, 0) << o.err;
  const Json j = Json::parse(o.out);
  EXPECT_EQ(j["status"], "time_cap");
  EXPECT_EQ(j["flags"], Json::array({"truncated"}));
  for (const char* k : {"z_stop", "t_stop", "z_stop_over_d", "t_stop_scaled"}) EXPECT_TRUE(j[k].is_null()) << k;
  ASSERT_EQ(j["messages"].size(), 1u);
  EXPECT_EQ(j["messages"][0].get<std::string>().rfind("truncated:", 0), 0u) << j["messages"];
  EXPECT_NE(o.err.find("warning: truncated:"), std::string::npos) << o.err;
  const Json m = telemetry_json(trace);
  EXPECT_EQ(m["flags"], j["flags"]);
  EXPECT_TRUE(m["z_stop"].is_null());
  EXPECT_EQ(j["a_peak"].get<double>(), m["a_peak"].get<double>());   // the peak so far
  fs::remove_all(trace.parent_path());
}

TEST(DemTelemetry, TraceTooShortToMeasureIsUnmeasuredNotInvented) {
  // A 1 ms cap gives 11 samples after the release; the telemetry layer needs 16 rows.
  const fs::path trace = scratch("short") / "short.csv";
  const Json j = dem_json({"impact", "--bed", tiny_bed(), "--froude", "1", "--time-cap", "0.001", "--trace",
                           trace.string(), "--format", "json", "--quiet"});
  EXPECT_EQ(j["flags"], Json::array({"unmeasured"}));
  for (const char* k : {"z_stop", "t_stop", "a_peak"}) EXPECT_TRUE(j[k].is_null()) << k;
  EXPECT_NE(j["messages"][0].get<std::string>().find("at least 16 are needed"), std::string::npos) << j["messages"];
  const Outcome t = run_command(telemetry_command, {trace.string()});   // which rejects it as well
  EXPECT_EQ(t.rc, kExitBadInput);
  EXPECT_NE(t.err.find("at least 16 are needed"), std::string::npos) << t.err;
  fs::remove_all(trace.parent_path());
}

TEST(DemTelemetry, SweepRowIsTheImpactOnItsBed) {
  const fs::path dir = scratch("sweep");
  const Outcome s = run_command(dem_command, {"sweep", "--froude", "1:1:1", "--gravity", "9.81", "--scene", "small",
                                              "--container-diameter", "0.08", "--bed-depth", "0.04", "--bed-dir",
                                              dir.string(), "--out", (dir / "sweep.csv").string(), "--quiet"});
  ASSERT_EQ(s.rc, 0) << s.err;
  const CsvTable t = read_csv_file((dir / "sweep.csv").string());
  ASSERT_EQ(t.lines.size(), 1u);
  std::vector<std::string_view> cells;
  std::vector<std::string> scratch_cells;
  t.cells(0, cells, scratch_cells);
  auto cell = [&](const std::string& name) { return std::string(cells.at(t.column(name))); };
  // The same bed and impact seed through dem impact give the same trace, so the same numbers.
  const fs::path trace = dir / "impact.csv";
  const Json j = dem_json({"impact", "--bed", (dir / "bed_g9.81.bed").string(), "--froude", "1", "--seed", "1",
                           "--trace", trace.string(), "--format", "json", "--quiet"});
  for (const char* k : {"z_stop", "t_stop", "a_peak"})
    EXPECT_EQ(parse_number_cell(t, 0, t.column(k), cell(k)), j[k].get<double>()) << k;
  EXPECT_EQ(cell("flags"), "");
  EXPECT_EQ(cell("extraction"), j["extraction"].get<std::string>());
  fs::remove_all(dir);
}

TEST(DemTelemetry, LiggghtsReadBackGoesThroughTheTelemetryLayer) {
  // A finished LIGGGHTS run as --read-back finds it (no LIGGGHTS needed): its log's end marker and
  // a trajectory of constant deceleration A from v0, for which the v* crossing is known exactly.
  const fs::path dir = scratch("readback");
  dem::Bed bed;
  bed.scene = dem::small_scene();
  bed.scene.container_diameter_m = 0.16;   // the 11 x 11 grid's corners inside the wall
  bed.gravity_mps2 = 9.81;
  const double d = bed.scene.bead_diameter_m;
  for (int i = -5; i <= 5; ++i)
    for (int k = -5; k <= 5; ++k) bed.beads.add({i * d, k * d, 0.5 * d}, 0.5 * d);
  bed.measures = dem::measure_bed(bed.scene, bed.beads);
  std::ofstream(dir / "grid.bed") << dem::serialize_bed(bed);
  fs::create_directories(dir / "run");
  std::ofstream(dir / "run" / "log.liggghts") << "LIGGGHTS (synthetic)\nregolith: impact done\n";
  const double v0 = 0.5, A = 20.0;
  {
    std::ofstream f(dir / "run" / "trajectory.txt");
    f.precision(17);
    f << "# t z v a\n";
    for (int k = 1; k <= 400; ++k) {
      const double tk = k / 1e4;
      f << tk << ' ' << v0 * tk - 0.5 * A * tk * tk << ' ' << v0 - A * tk << ' ' << -A << '\n';
    }
  }
  const fs::path trace = dir / "lig.csv";
  const Json j = dem_json({"impact", "--bed", (dir / "grid.bed").string(), "--velocity", "0.5", "--engine",
                           "liggghts", "--read-back", (dir / "run").string(), "--trace", trace.string(),
                           "--format", "json", "--quiet"});
  EXPECT_EQ(j["engine"], "liggghts");
  const Json m = telemetry_json(trace);
  for (const char* k : {"z_stop", "t_stop", "a_peak"}) EXPECT_EQ(j[k].get<double>(), m[k].get<double>()) << k;
  EXPECT_TRUE(j["flags"].empty()) << j["flags"];
  // v is linear in t, so the interpolated crossing of v = 1e-2 sqrt(g D) is exact up to rounding
  // (1e-12 s); z is quadratic, so its linear interpolation misses by at most A dt^2 / 8 = 2.5e-8 m.
  const double thr = 1e-2 * std::sqrt(9.81 * bed.scene.projectile_diameter_m);
  const double ts = (v0 - thr) / A;
  EXPECT_NEAR(j["t_stop"].get<double>(), ts, 1e-12);
  EXPECT_NEAR(j["z_stop"].get<double>(), v0 * ts - 0.5 * A * ts * ts, 2.5e-8);
  fs::remove_all(dir);
}

// The 230-bead scene of the DEM's own impact tests (8 cm container, 4 cm of beads), at 1 g.
const dem::Bed& tiny_dem_bed() {
  static const dem::Bed bed = [] {
    dem::Scene s = dem::small_scene();
    s.container_diameter_m = 0.08;
    s.bed_depth_m = 0.04;
    dem::PrepareOptions o;
    o.seed = 11;
    return dem::prepare_bed(s, o);
  }();
  return bed;
}

TEST(DemTelemetry, AnImpactsTraceGoesThroughTheTelemetryLayerUnchanged) {
  // The contract: a DEM trace is read by the telemetry layer with no flags, and gives the
  // DEM's own depth and duration back.
  dem::ImpactOptions o;
  o.velocity_mps = 0.6;
  const dem::ImpactResult r = dem::run_impact(tiny_dem_bed(), o);
  const telemetry::Trace tr = telemetry::parse_trace(dem::trace_csv(r), "dem trace", {});
  ASSERT_TRUE(tr.own_format);
  telemetry::MeasureOptions mo;
  mo.gravity_mps2 = *tr.gravity_mps2;
  mo.diameter_m = *tr.diameter_m;
  const telemetry::Measurement m = telemetry::measure(tr, mo);
  ASSERT_TRUE(m.z_stop_m && m.t_stop_s) << m.end_method << " flags " << m.caveats.flags().size()
                                        << (m.caveats.messages().empty() ? "" : m.caveats.messages()[0]);
  // The DEM reports the first 0.1 ms sample past v* < 1e-2, telemetry the interpolated crossing:
  // they differ by at most one sample step in time and the depth covered in it.
  const double dt = r.trace[1].t - r.trace[0].t;
  EXPECT_NEAR(*m.t_stop_s, r.summary.t_stop_s, dt);
  EXPECT_NEAR(*m.z_stop_m, r.summary.z_stop_m, 2.0 * dt * 1e-2 * std::sqrt(mo.gravity_mps2 * mo.diameter_m));
  EXPECT_DOUBLE_EQ(m.v_c_mps, 0.6);
}

}  // namespace
}  // namespace regolith::cli
