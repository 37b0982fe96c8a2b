// `regolith sensitivity`: the CSV files it writes, the PNGs with --plot, and bad input answered
// with exit 2 and nothing written.
#include "regolith/cli/sensitivity_command.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace regolith::cli {
namespace {

struct Outcome {
  int rc;
  std::string out, err;
};

Outcome sensitivity(std::vector<std::string> args) {
  std::ostringstream out, err;
  const int rc = sensitivity_command(args, out, err);
  return {rc, out.str(), err.str()};
}

const std::string kMaterials = std::string(REGOLITH_SOURCE_DIR) + "/mission_cases/materials/";

std::string prefix(const std::string& name) {
  return ::testing::TempDir() + "regolith_sens_" + std::to_string(::getpid()) + "_" + name;
}

std::vector<std::string> base(const std::string& p) {
  return {"--material", kMaterials + "glass-beads.toml", "--material", kMaterials + "phobos.toml",
          "--out", p, "--samples", "21"};
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(SensitivityCommand, WritesTheCsvFilesAndReadsTheObservation) {
  const std::string p = prefix("csv");
  auto args = base(p);
  args.insert(args.end(), {"--observed-depth", "0.03"});
  const Outcome r = sensitivity(args);
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string fig11 = slurp(p + "-fig11.csv"), fig12 = slurp(p + "-fig12.csv");
  EXPECT_EQ(fig11.rfind("curve,froude,friction_angle_deg,bulk_density_kgpm3,z_stop_m,regime\n", 0), 0u);
  EXPECT_EQ(fig12.rfind("material,froude,z_stop_over_d_lo,z_stop_over_d_hi\n", 0), 0u);
  // 2 curves x 3 Froude numbers x 21 points, plus the header.
  EXPECT_EQ(std::count(fig11.begin(), fig11.end(), '\n'), 2 * 3 * 21 + 1);
  EXPECT_EQ(std::count(fig12.begin(), fig12.end(), '\n'), 2 * 21 + 1);
  EXPECT_EQ(fig11.find("nan"), std::string::npos);
  EXPECT_NE(r.out.find("Observed depth 0.03 m read off the curves"), std::string::npos);
}

TEST(SensitivityCommand, PlotWritesPngFiles) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot not installed";
  const std::string p = prefix("png");
  auto args = base(p);
  args.insert(args.end(), {"--plot", "--observed-depth", "0.05"});
  const Outcome r = sensitivity(args);
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const char* f : {"-fig11.png", "-fig12.png"}) {
    const std::string png = slurp(p + f);
    ASSERT_GT(png.size(), 1000u) << f;
    EXPECT_EQ(png.substr(1, 3), "PNG") << f;
  }
}

TEST(SensitivityCommand, BadInputIsExitTwoAndWritesNothing) {
  const std::string p = prefix("bad");
  auto with = [&](std::vector<std::string> extra) {
    auto a = base(p);
    a.insert(a.end(), extra.begin(), extra.end());
    return sensitivity(a);
  };
  const Outcome range = with({"--friction-angle-range", "40:20"});
  EXPECT_EQ(range.rc, 2);
  EXPECT_EQ(range.err, "regolith sensitivity: --friction-angle-range = 40:20 is out of range: need 0 < LO < HI, finite\n");
  EXPECT_EQ(with({"--froude", "1,x"}).rc, 2);
  EXPECT_EQ(with({"--observed-depth", "-1"}).rc, 2);
  EXPECT_EQ(with({"--material", "/no/such.toml"}).rc, 2);
  EXPECT_FALSE(std::filesystem::exists(p + "-fig11.csv"));
}

}  // namespace
}  // namespace regolith::cli
