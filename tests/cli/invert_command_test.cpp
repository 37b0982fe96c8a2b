#include "regolith/cli/invert_command.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace regolith::cli {
namespace {

struct Outcome {
  int rc;
  std::string out, err;
};

Outcome invert(std::vector<std::string> args) {
  std::ostringstream out, err;
  const int rc = invert_command(args, out, err);
  return {rc, out.str(), err.str()};
}

// The paper's sphere at 0.1 m/s on Phobos; 0.0739 m is the model's depth at 22 deg, 1400 kg/m^3.
const std::vector<std::string> kBase{"--mass", "1", "--diameter", "0.1", "--gravity", "0.006",
                                     "--velocity", "0.1", "--depth", "0.07389602834437785",
                                     "--depth-sigma", "0.005"};

std::vector<std::string> with(std::vector<std::string> base, std::vector<std::string> extra) {
  base.insert(base.end(), extra.begin(), extra.end());
  return base;
}

std::string temp_path(const std::string& name) {
  return "/tmp/regolith_test_" + std::to_string(::getpid()) + "_" + name;
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

TEST(InvertCommand, JsonHasEveryDesignKey) {
  const Outcome r = invert(with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400",
                                        "--format", "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"solve_for", "median", "map", "ci68", "ci95", "method", "flags", "unit",
                        "nuisance", "reachable_depth"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["solve_for"], "friction-angle");
  EXPECT_EQ(j["method"], "grid");
  EXPECT_EQ(j["nuisance"], "none");
  EXPECT_EQ(j["ci68"].size(), 2u);
  // 0.5 deg: a 7 % depth sigma gives a posterior about 1.5 deg wide around the 22 deg truth.
  EXPECT_NEAR(j["median"].get<double>(), 22.0, 0.5);
  EXPECT_LT(j["ci95"][0].get<double>(), j["ci68"][0].get<double>());
  EXPECT_GT(j["ci95"][1].get<double>(), j["ci68"][1].get<double>());
}

TEST(InvertCommand, NuisanceIsStatedAndCsvHasTheKeys) {
  const Outcome r = invert(with(kBase, {"--velocity-sigma", "0.005", "--solve-for",
                                        "friction-angle", "--bulk-density", "1400",
                                        "--bulk-density-sigma", "100", "--format", "csv"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')),
            "solve_for,unit,median,map,ci68_lo,ci68_hi,ci95_lo,ci95_hi,method,nuisance,flags");
  EXPECT_NE(r.out.find("gauss-hermite"), std::string::npos);
  EXPECT_NE(r.out.find("(bulk-density)"), std::string::npos);
}

TEST(InvertCommand, TableNamesTheMethodAndFlags) {
  const Outcome r = invert({"--mass", "1", "--diameter", "0.1", "--gravity", "9.81", "--froude",
                            "3", "--depth", "0.0001", "--depth-sigma", "0.00001", "--solve-for",
                            "friction-angle", "--bulk-density", "1400"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("method grid"), std::string::npos);
  EXPECT_NE(r.out.find("observation_outside_model_range"), std::string::npos);
  EXPECT_NE(r.out.find("note: observation_outside_model_range: depth 0.0001 m"), std::string::npos);
}

TEST(InvertCommand, MarkdownTable) {
  const Outcome r = invert(with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400",
                                        "--format", "markdown"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("| median"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| 95 % interval"), std::string::npos) << r.out;
}

TEST(InvertCommand, PosteriorFileIsWrittenAndNothingOnError) {
  const std::string path = temp_path("posterior.csv");
  std::remove(path.c_str());
  const Outcome r = invert(with(kBase, {"--solve-for", "bulk-density", "--friction-angle", "22",
                                        "--posterior", path, "--format", "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  std::ifstream f(path);
  std::string line, header;
  int rows = 0;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) header = line;
    else ++rows;
  }
  std::remove(path.c_str());
  EXPECT_EQ(header, "bulk_density,density,cdf");
  EXPECT_EQ(rows, 401);
  const Outcome bad = invert(with(kBase, {"--solve-for", "bulk-density", "--friction-angle", "95",
                                          "--posterior", path}));
  EXPECT_EQ(bad.rc, 2);
  EXPECT_FALSE(exists(path));
}

TEST(InvertCommand, BadInputIsOneLineNamingTheFieldAndExit2) {
  struct Bad {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<std::string> phi{"--solve-for", "friction-angle", "--bulk-density", "1400"};
  auto base_with = [&](std::vector<std::string> a) { return with(with(kBase, phi), a); };
  const std::vector<Bad> cases{
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "0.006", "--velocity", "0.1", "--depth",
        "0.07", "--depth-sigma", "0", "--solve-for", "friction-angle", "--bulk-density", "1400"},
       "--depth-sigma = 0 is out of range: must be a finite number > 0 (m)"},
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "0.006", "--velocity", "0.1", "--depth",
        "0", "--depth-sigma", "0.005", "--solve-for", "friction-angle", "--bulk-density", "1400"},
       "--depth = 0 is out of range: must be a finite number > 0 (m)"},
      {base_with({"--velocity-sigma=-0.1"}),
       "--velocity-sigma = -0.1 is out of range: must be a finite number > 0 (m/s)"},
      {base_with({"--friction-angle-range", "40:30"}),
       "--friction-angle-range = 40:30 is out of range: must be LO:HI with 0 < LO < HI < 90 (degrees)"},
      {base_with({"--friction-angle-range", "30:30"}),
       "--friction-angle-range = 30:30 is out of range: must be LO:HI with 0 < LO < HI < 90 (degrees)"},
      {base_with({"--friction-angle-range", "10:95"}),
       "--friction-angle-range = 10:95 is out of range: must be LO:HI with 0 < LO < HI < 90 (degrees)"},
      {base_with({"--friction-angle-range", "ten"}),
       "--friction-angle-range = 'ten' is not LO:HI (0 < LO < HI < 90 (degrees))"},
      {base_with({"--bulk-density-range", "300:3500"}),
       "--bulk-density-range applies only with --solve-for bulk-density"},
      {base_with({"--friction-angle", "22"}),
       "--friction-angle cannot be given with --solve-for friction-angle: it is the unknown (its "
       "prior is --friction-angle-range)"},
      {base_with({"--duration", "2.3"}), "--duration-sigma is required with --duration (s)"},
      {base_with({"--duration", "2.3", "--duration-sigma", "0"}),
       "--duration-sigma = 0 is out of range: must be a finite number > 0 (s)"},
      {base_with({"--method", "anneal"}), "--method = anneal is not accepted: use grid, mcmc or lsq"},
      {base_with({"--format", "xml"}), "--format = xml is not accepted"},
      {with(kBase, {"--solve-for", "both", "--bulk-density", "1400"}),
       "--bulk-density cannot be given with --solve-for both: it is an unknown"},
      {with(kBase, {"--solve-for", "porosity"}),
       "--solve-for = porosity is not accepted: use friction-angle, bulk-density or both"},
      {kBase, "--solve-for is required: friction-angle, bulk-density or both"},
      {with(kBase, {"--solve-for", "friction-angle"}),
       "--bulk-density is required with --solve-for friction-angle (kg/m^3)"},
      {with(kBase, {"--solve-for", "bulk-density", "--friction-angle", "90"}),
       "--friction-angle = 90 is out of range: must lie in (0, 90) degrees"},
      {with(kBase, {"--solve-for", "bulk-density", "--friction-angle", "22", "--bulk-density-range",
                    "0:3000"}),
       "--bulk-density-range = 0:3000 is out of range: must be LO:HI with 0 < LO < HI, finite (kg/m^3)"},
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "0.006", "--froude", "4", "--depth",
        "0.07", "--depth-sigma", "0.005", "--velocity-sigma", "0.01", "--solve-for",
        "friction-angle", "--bulk-density", "1400"},
       "--velocity-sigma needs --velocity"},
      {base_with({"--bulk-density-sigma", "abc"}), "--bulk-density-sigma = 'abc' is not a number"},
      {base_with({"--nuisance-points", "0"}),
       "--nuisance-points = 0 is out of range: must be an integer in [1, 64]"},
      {{"--mass", "1000", "--diameter", "0.1", "--gravity", "1.62", "--froude", "2", "--depth",
        "0.1", "--depth-sigma", "0.01", "--solve-for", "friction-angle", "--bulk-density", "50",
        "--friction-angle-range", "10:20"},
       "no friction-angle in the prior range 10:20 deg stops the projectile"},
  };
  for (const auto& b : cases) {
    const Outcome r = invert(b.args);
    EXPECT_EQ(r.rc, 2) << b.message;
    EXPECT_EQ(r.out, "");
    EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) out.push_back(l);
  return out;
}

TEST(InvertCommand, BothFromOneDepthIsFlaggedDegenerate) {
  const Outcome r = invert(with(kBase, {"--solve-for", "both", "--format", "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["solve_for"], "both");
  for (const char* k : {"friction_angle_median", "friction_angle_ci95", "bulk_density_median",
                        "bulk_density_ci68"})
    EXPECT_TRUE(j.contains(k)) << k;
  const auto flags = j["flags"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(flags.begin(), flags.end(), "degenerate"), flags.end()) << r.out;
}

TEST(InvertCommand, ExtraNuisanceGoesToTheSiteGridAndIsStated) {
  const Outcome r = invert(with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400",
                                        "--gravity-sigma", "0.0003", "--alpha-sigma", "1",
                                        "--format", "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const std::string n = j["nuisance"];
  EXPECT_NE(n.find("(gravity)"), std::string::npos) << n;
  EXPECT_NE(n.find("(alpha)"), std::string::npos) << n;
}

TEST(InvertCommand, BatchRowsAppendTheResultColumns) {
  const std::string path = temp_path("obs.csv");
  write_text(path,
             "id,mass,diameter,velocity,depth,depth_sigma\n"
             "a,1,0.1,0.1,0.07389602834437785,0.005\n"
             "b,1,0.1,0.1,0.07389602834437785,0.010\n");
  const Outcome r = invert({"--batch", path, "--gravity", "0.006", "--solve-for", "friction-angle",
                            "--bulk-density", "1400", "--format", "csv"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto l = lines_of(r.out);
  ASSERT_EQ(l.size(), 3u) << r.out;
  EXPECT_EQ(l[0], "id,mass,diameter,velocity,depth,depth_sigma,median,map,ci68_lo,ci68_hi,"
                  "ci95_lo,ci95_hi,method,flags");
  EXPECT_EQ(l[1].rfind("a,1,0.1,0.1,0.07389602834437785,0.005,", 0), 0u) << l[1];
  // The same row inverted alone gives the same numbers.
  const Outcome one = invert(with(kBase, {"--solve-for", "friction-angle", "--bulk-density",
                                          "1400", "--format", "csv"}));
  const auto lo = lines_of(one.out);
  const std::string median_alone = lo[1].substr(lo[1].find("deg,") + 4);
  const std::string tail = l[1].substr(std::string("a,1,0.1,0.1,0.07389602834437785,0.005,").size());
  EXPECT_EQ(tail.substr(0, tail.find(',')), median_alone.substr(0, median_alone.find(',')));
  std::remove(path.c_str());
}

TEST(InvertCommand, BatchSitesCombineImpactsIntoOnePosterior) {
  const std::string path = temp_path("site.csv");
  write_text(path,
             "site,mass,diameter,velocity,depth,depth_sigma\n"
             "north,1,0.1,0.05,0.03,0.004\n"
             "north,1,0.1,0.3,0.12,0.004\n"
             "south,1,0.1,0.1,0.06,0.004\n");
  const Outcome r = invert({"--batch", path, "--gravity", "0.0057", "--solve-for",
                            "friction-angle", "--bulk-density", "1400"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto l = lines_of(r.out);
  ASSERT_EQ(l.size(), 3u) << r.out;
  EXPECT_EQ(l[0].rfind("site,impacts,lines,median,", 0), 0u) << l[0];
  EXPECT_EQ(l[1].rfind("north,2,2;3,", 0), 0u) << l[1];
  EXPECT_EQ(l[2].rfind("south,1,4,", 0), 0u) << l[2];

  // A site whose rows disagree on gravity is rejected, naming the line and column.
  write_text(path,
             "site,gravity,mass,diameter,velocity,depth,depth_sigma\n"
             "x,0.0057,1,0.1,0.05,0.03,0.004\n"
             "x,0.006,1,0.1,0.3,0.12,0.004\n");
  const Outcome bad = invert({"--batch", path, "--solve-for", "friction-angle", "--bulk-density",
                              "1400"});
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.err.find("line 3: gravity = '0.006' differs from '0.0057'"), std::string::npos)
      << bad.err;
  EXPECT_EQ(bad.out, "");
  std::remove(path.c_str());
}

TEST(InvertCommand, BatchBadRowNamesItsLineOrIsReportedWithKeepGoing) {
  const std::string path = temp_path("badrow.csv");
  write_text(path,
             "mass,diameter,velocity,depth,depth_sigma\n"
             "1,0.1,0.1,0.0739,0.005\n"
             "1,0.1,0.1,0.0739,-1\n");
  const std::vector<std::string> common{"--batch", path, "--gravity", "0.006", "--solve-for",
                                        "friction-angle", "--bulk-density", "1400"};
  const Outcome r = invert(common);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("line 3: depth_sigma = -1 is out of range"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  const Outcome k = invert(with(common, {"--keep-going"}));
  ASSERT_EQ(k.rc, 0) << k.err;
  const auto l = lines_of(k.out);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_NE(l[0].find(",error"), std::string::npos);
  EXPECT_NE(l[2].find("depth_sigma = -1 is out of range"), std::string::npos) << l[2];
  std::remove(path.c_str());
}

TEST(InvertCommand, PlotIsAPngOrAClearError) {
  const std::string png = temp_path("post.png");
  std::remove(png.c_str());
  const Outcome r = invert(with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400",
                                        "--plot", png}));
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    EXPECT_EQ(r.rc, 2);
    EXPECT_NE(r.err.find("needs gnuplot"), std::string::npos);
    return;
  }
  ASSERT_EQ(r.rc, 0) << r.err;
  std::ifstream f(png, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  std::remove(png.c_str());
  const std::string png2 = temp_path("post2.png");
  const Outcome two = invert(with(kBase, {"--solve-for", "both", "--duration", "2.31",
                                          "--duration-sigma", "0.05", "--plot", png2}));
  ASSERT_EQ(two.rc, 0) << two.err;
  EXPECT_TRUE(exists(png2));
  std::remove(png2.c_str());
}

TEST(InvertCommand, McmcIsReproducibleForASeedAndWritesItsSamples) {
  const std::string samples = temp_path("samples.csv");
  const auto args = with(kBase, {"--velocity-sigma", "0.005", "--solve-for", "friction-angle",
                                 "--bulk-density", "1400", "--method", "mcmc", "--seed", "7",
                                 "--format", "json"});
  const Outcome a = invert(with(args, {"--samples", samples}));
  const Outcome b = invert(args);
  ASSERT_EQ(a.rc, 0) << a.err;
  EXPECT_EQ(a.out.substr(0, a.out.find("\"evaluations\"")),
            b.out.substr(0, b.out.find("\"evaluations\"")));   // same seed, same chain
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["method"], "mcmc");
  for (const char* k : {"acceptance_fraction", "autocorrelation_time_steps",
                        "friction_angle_effective_sample_size", "friction_angle_split_rhat"})
    EXPECT_TRUE(j.contains(k)) << k;
  // Against the grid: the same posterior; 0.3 deg is several Monte Carlo errors of a median from
  // ~2,000 effective samples of a posterior ~1.5 deg wide (sd/sqrt(ESS) ~ 0.03 deg).
  const Outcome g = invert(with(kBase, {"--velocity-sigma", "0.005", "--solve-for",
                                        "friction-angle", "--bulk-density", "1400", "--format",
                                        "json"}));
  const auto jg = nlohmann::json::parse(g.out);
  EXPECT_NEAR(j["median"].get<double>(), jg["median"].get<double>(), 0.3);
  const auto rows = lines_of([&] {
    std::ifstream f(samples);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }());
  ASSERT_GT(rows.size(), 100u);
  EXPECT_EQ(rows[2], "friction_angle_deg,u_velocity[0],log_density");
  std::remove(samples.c_str());
  const Outcome other = invert(with(kBase, {"--velocity-sigma", "0.005", "--solve-for",
                                            "friction-angle", "--bulk-density", "1400", "--method",
                                            "mcmc", "--seed", "8", "--format", "json"}));
  EXPECT_NE(other.out, a.out);
}

TEST(InvertCommand, LsqReportsItsBandAndChecks) {
  const Outcome r = invert(with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400",
                                        "--method", "lsq", "--format", "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "lsq");
  EXPECT_EQ(j["median"], j["map"]);
  EXPECT_TRUE(j.contains("condition_number"));
  // One depth, both free: the fit's covariance is rank-deficient and the pair degenerate.
  const Outcome both = invert(with(kBase, {"--solve-for", "both", "--method", "lsq", "--format",
                                           "json"}));
  ASSERT_EQ(both.rc, 0) << both.err;
  const auto flags = nlohmann::json::parse(both.out)["flags"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(flags.begin(), flags.end(), "degenerate"), flags.end()) << both.out;
}

TEST(InvertCommand, MethodOptionsAreCheckedAndNamed) {
  const auto base = with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400"});
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {with(base, {"--seed", "3"}), "--seed applies only with --method mcmc"},
      {with(base, {"--method", "mcmc", "--walkers", "5"}), "walkers"},
      {with(base, {"--method", "mcmc", "--steps", "10"}),
       "--steps = 10 is out of range: must be an integer in [100, 1e+08]"},
      {with(base, {"--method", "mcmc", "--seed", "-1"}),
       "--seed = -1 is out of range: must be an integer in [0, 9e+15]"},
      {with(kBase, {"--solve-for", "both", "--method", "mcmc", "--plot", "x.png"}),
       "--plot and --posterior with --solve-for both need --method grid"},
  };
  for (const auto& [args, msg] : cases) {
    const Outcome r = invert(args);
    EXPECT_EQ(r.rc, 2) << msg;
    EXPECT_NE(r.err.find(msg), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(InvertCommand, ConstantsFileCovarianceWidensTheBand) {
  const std::string path = temp_path("constants.toml");
  write_text(path,
             "schema = \"regolith-constants-1\"\nmethod = \"test\"\nsource = \"test\"\n"
             "[scaling]\nalpha = 19.6\neta = 3.7\nz1_ratio = 0.4\n"
             "covariance = [[4.0, 0.3, 0.0], [0.3, 0.25, 0.0], [0.0, 0.0, 0.0]]\n");
  const auto args = with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400",
                                 "--format", "json"});
  const Outcome exact = invert(args);
  const Outcome cov = invert(with(args, {"--constants", path}));
  ASSERT_EQ(cov.rc, 0) << cov.err;
  const auto je = nlohmann::json::parse(exact.out), jc = nlohmann::json::parse(cov.out);
  auto width = [](const nlohmann::json& j) {
    return j["ci68"][1].get<double>() - j["ci68"][0].get<double>();
  };
  EXPECT_GT(width(jc), 1.05 * width(je));
  const std::string n = jc["nuisance"];
  EXPECT_NE(n.find("(alpha)"), std::string::npos) << n;
  EXPECT_NE(n.find("(eta)"), std::string::npos) << n;
  const Outcome both = invert(with(args, {"--constants", path, "--alpha", "20"}));
  EXPECT_EQ(both.rc, 2);
  EXPECT_NE(both.err.find("--alpha cannot be combined with --constants"), std::string::npos);
  const Outcome missing = invert(with(args, {"--constants", path + ".none"}));
  EXPECT_EQ(missing.rc, 2);
  EXPECT_NE(missing.err.find("--constants"), std::string::npos) << missing.err;
  std::remove(path.c_str());
}

TEST(InvertCommand, HelpHasAnExample) {
  const Outcome r = invert({"--help"});
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("regolith invert --mass 1"), std::string::npos);
}

}  // namespace
}  // namespace regolith::cli
