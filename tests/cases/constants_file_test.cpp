// Constants files: what is written reads back bit for bit; bad files are rejected with file, line
// and field.
#include "regolith/cases/constants_file.h"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <unistd.h>

namespace regolith::cases {
namespace {

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "regolith_constants_" + std::to_string(::getpid()) + "_" + name;
}

ConstantsFile example() {
  ConstantsFile c;
  c.method = "regolith calibrate (Ceres)";
  c.scaling.source = "data \"lab\".csv";
  c.scaling.value = {19.612345678901234, 3.7371, 0.4012};
  const double cs[3][3] = {{0.25, 0.01, -1e-4}, {0.01, 0.0049, 2e-5}, {-1e-4, 2e-5, 1e-6}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c.scaling.covariance[i][j] = cs[i][j];
  FitConstantsWithCovariance f;
  f.value = {4.0712, 1.6634, 0.4012};
  f.covariance[0][0] = 1e-3;
  f.covariance[1][1] = 4e-4;
  f.covariance[2][2] = 1e-6;
  f.covariance[0][1] = f.covariance[1][0] = 3e-4;
  c.fit = f;
  c.derived_at = DerivedAt{22.0, 1400.0, 1.0, 0.1, 1909.8593171027442};
  c.summary = FitSummary{40, 3.0, 10.0, 0.0123};
  return c;
}

TEST(ConstantsFile, RoundTripIsExact) {
  const std::string path = temp_path("round.toml");
  const ConstantsFile c = example();
  write_constants_file(path, c);
  const ConstantsFile r = read_constants_file(path);
  EXPECT_EQ(r.method, c.method);
  EXPECT_EQ(r.scaling.source, c.scaling.source);
  EXPECT_EQ(r.scaling.value.alpha, c.scaling.value.alpha);
  EXPECT_EQ(r.scaling.value.eta, c.scaling.value.eta);
  EXPECT_EQ(r.scaling.value.z1_ratio, c.scaling.value.z1_ratio);
  ASSERT_TRUE(r.fit && r.derived_at && r.summary);
  EXPECT_EQ(r.fit->value.f0_prime_kg, c.fit->value.f0_prime_kg);
  EXPECT_EQ(r.derived_at->projectile_density_kgpm3, c.derived_at->projectile_density_kgpm3);
  EXPECT_EQ(r.summary->points, 40);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(r.scaling.covariance[i][j], c.scaling.covariance[i][j]);
      EXPECT_EQ(r.fit->covariance[i][j], c.fit->covariance[i][j]);
    }
}

TEST(ConstantsFile, ShippedPaperFileReads) {
  const ConstantsFile c = read_constants_file(std::string(REGOLITH_SOURCE_DIR) + "/constants/sunday2022-eq12.toml");
  EXPECT_EQ(c.scaling.value.alpha, 19.6);
  EXPECT_EQ(c.scaling.value.eta, 3.7);
  EXPECT_EQ(c.scaling.value.z1_ratio, 0.4);
  EXPECT_FALSE(c.fit);
}

std::string rejection(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  try {
    read_constants_file(path);
  } catch (const CaseFileError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(path + " line ", 0), 0u) << m;
    return m.substr(path.size() + 1);
  }
  ADD_FAILURE() << name << " was accepted";
  return "";
}

const std::string kHead = "schema = \"regolith-constants-1\"\n[scaling]\nalpha = 19.6\neta = 3.7\nz1_ratio = 0.4\n";

TEST(ConstantsFile, BadFilesRejected) {
  EXPECT_EQ(rejection("neg.toml", "schema = \"regolith-constants-1\"\n[scaling]\nalpha = -1\neta = 3.7\nz1_ratio = 0.4\n"),
            "line 3: scaling.alpha: alpha = -1 is out of range: must be > 0");
  EXPECT_EQ(rejection("key.toml", kHead + "beta = 2\n"),
            "line 6: scaling.beta: is not a known key; accepted: alpha, eta, z1_ratio, covariance");
  EXPECT_EQ(rejection("asym.toml", kHead + "covariance = [[1, 0.5, 0], [0.4, 1, 0], [0, 0, 1]]\n"),
            "line 6: scaling.covariance: is not symmetric (element 2,1)");
  EXPECT_EQ(rejection("corr.toml", kHead + "covariance = [[1, 2, 0], [2, 1, 0], [0, 0, 1]]\n"),
            "line 6: scaling.covariance: element 2,1 exceeds the product of the standard "
            "deviations (correlation beyond 1)");
  EXPECT_EQ(rejection("shape.toml", kHead + "covariance = [[1, 0], [0, 1]]\n"),
            "line 6: scaling.covariance: must be an array of 3 rows of 3 numbers");
  EXPECT_EQ(rejection("fit.toml", kHead + "[fit]\nf0_prime_kg = 4.07\nh_prime_kg = 1.66\nz1_ratio = 0.4\n"),
            "line 1: derived_at: is required with [fit]");
  EXPECT_EQ(rejection("schema.toml", "schema = \"regolith-case-1\"\n"),
            "line 1: schema: schema = 'regolith-case-1' is not accepted here; expected "
            "'regolith-constants-1'");
}

TEST(ConstantsFile, UnwritableFolderIsAnError) {
  EXPECT_THROW(write_constants_file("/no/such/folder/c.toml", example()), CaseFileError);
}

TEST(ConstantsFile, HugeArraysAndNumbersAreRejectedAtOnce) {
  // A covariance of 250,000 values (1 MB on one line) took over 20 s to reject.
  std::string cov = "covariance = [";
  for (int i = 0; i < 250000; ++i) cov += "1.0,";
  const std::string path = temp_path("huge.toml");
  std::ofstream(path) << kHead << cov << "]\n";
  std::string m;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    read_constants_file(path);
  } catch (const CaseFileError& e) {
    m = e.what();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(m, path + " is 1000096 bytes; a file of this schema is a few kilobytes (at most 65536 accepted)");
  EXPECT_LT(s, 1.0);   // a read of 1 MB and a scan; 1 s leaves room for a loaded machine
  EXPECT_EQ(rejection("cov.toml", kHead + "covariance = [[1,0,0],[0,1,0],[0,0,1],[0,0,0],[0,0,0],[0,0,0]]\n"),
            "line 6: scaling.covariance: must be an array of 3 rows of 3 numbers");
  EXPECT_EQ(rejection("e309.toml", kHead + "covariance = [[1e309, 0, 0], [0, 1, 0], [0, 0, 1]]\n"),
            "line 6: scaling.covariance[0][0]: 1e309 is out of the range of a double (magnitude up to "
            "1.8e308, down to 4.9e-324, or 0)");
  EXPECT_EQ(rejection("alpha.toml", "schema = \"regolith-constants-1\"\n[scaling]\nalpha = 1e309\n"),
            "line 3: scaling.alpha: 1e309 is out of the range of a double (magnitude up to "
            "1.8e308, down to 4.9e-324, or 0)");
}

TEST(ConstantsFile, IntegersBeyondSixtyFourBitsInAnyBaseAreNamed) {
  // toml11 clamps them to the largest integer without a word.
  EXPECT_EQ(rejection("oct.toml", "schema = \"regolith-constants-1\"\n[scaling]\nalpha = 0o7777777777777777777777\n"),
            "line 3: scaling.alpha: 0o7777777777777777777777 is out of the range of a 64-bit integer (write it "
            "as a float, e.g. 1e19)");
  EXPECT_EQ(rejection("hex.toml", "schema = \"regolith-constants-1\"\n[scaling]\nalpha = 0x1_0000_0000_0000_0000\n"),
            "line 3: scaling.alpha: 0x10000000000000000 is out of the range of a 64-bit integer (write it "
            "as a float, e.g. 1e19)");
  // The largest one is a number.
  const std::string path = temp_path("max.toml");
  std::ofstream(path) << "schema = \"regolith-constants-1\"\n[scaling]\nalpha = 0x7fff_ffff_ffff_ffff\neta = 3.7\nz1_ratio = 0.4\n";
  EXPECT_EQ(read_constants_file(path).scaling.value.alpha, 9223372036854775807.0);
}

TEST(ConstantsFile, TextThatIsNotUtf8IsRejectedBeforeTheParser) {
  // Found by fuzzing: toml11 read past its buffer reporting an invalid sequence in a literal
  // string (fuzz/corpus/constants_file/crash-invalid-utf8-literal-string.toml).
  const std::string text = kHead + "note = 'h\xF7\xFF'\n";
  EXPECT_EQ(rejection("utf8.toml", text), "line 6: is not UTF-8 text (byte 0xF7); save the file as UTF-8");
  std::ifstream crash(std::string(REGOLITH_SOURCE_DIR) + "/fuzz/corpus/constants_file/crash-invalid-utf8-literal-string.toml",
                      std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(crash)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(bytes.empty());
  EXPECT_THROW(parse_constants_text(bytes, "crash.toml"), CaseFileError);
  // Multi-byte characters are text.
  const std::string path = temp_path("utf8ok.toml");
  std::ofstream(path) << "schema = \"regolith-constants-1\"\nmethod = \"\u00e9t\u00e9 \U0001F30D\"\n[scaling]\n"
                         "alpha = 19.6\neta = 3.7\nz1_ratio = 0.4\n";
  EXPECT_EQ(read_constants_file(path).method, "\u00e9t\u00e9 \U0001F30D");
}

TEST(ConstantsFile, AFolderIsNamed) {
  // A folder gave "TOML: std::bad_alloc".
  try {
    read_constants_file(::testing::TempDir());
    ADD_FAILURE() << "a folder was read";
  } catch (const CaseFileError& e) {
    EXPECT_EQ(std::string(e.what()), ::testing::TempDir() + " is a directory, not a file");
  }
}

TEST(ConstantsFile, SummaryPointsAreAWholeNumber) {
  const std::string text = kHead + "[summary]\npoints = 1e300\nfr_min = 3\nfr_max = 10\nresidual_sigma = 0.1\n";
  EXPECT_EQ(rejection("points.toml", text),
            "line 7: summary.points: points = 1e+300 is out of range: a whole number in [0, 1e9]");
}

}  // namespace
}  // namespace regolith::cases
