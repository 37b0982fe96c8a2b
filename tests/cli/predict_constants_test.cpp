// `predict --constants FILE`: the file's alpha, eta, z1' act exactly like the same flags.
#include "regolith/cli/predict_command.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <unistd.h>

#include "cli/command_outcome.h"

namespace regolith::cli {
namespace {

using test::Outcome;

Outcome predict(const std::vector<std::string>& args) { return test::run_command(predict_command, args); }

std::string constants_file() {
  const std::string path = ::testing::TempDir() + "regolith_predict_constants_" + std::to_string(::getpid()) + ".toml";
  std::ofstream(path) << "schema = \"regolith-constants-1\"\n[scaling]\nalpha = 12.5\neta = 2.25\nz1_ratio = 0.35\n";
  return path;
}

const std::vector<std::string> kCase{"--mass", "1", "--diameter", "0.1", "--gravity", "9.81",
                                     "--velocity", "3", "--friction-angle", "30",
                                     "--bulk-density", "1500", "--format", "csv"};

std::vector<std::string> with(std::vector<std::string> base, std::vector<std::string> extra) {
  base.insert(base.end(), extra.begin(), extra.end());
  return base;
}

TEST(PredictConstants, FileEqualsFlags) {
  const Outcome file = predict(with(kCase, {"--constants", constants_file()}));
  const Outcome flags = predict(with(kCase, {"--alpha", "12.5", "--eta", "2.25", "--z1-ratio", "0.35"}));
  const Outcome paper = predict(kCase);
  ASSERT_EQ(file.rc, 0) << file.err;
  ASSERT_EQ(flags.rc, 0) << flags.err;
  EXPECT_EQ(file.out, flags.out);
  EXPECT_NE(file.out, paper.out);
}

TEST(PredictConstants, ConflictsAndBadFilesAreExitTwo) {
  const Outcome both = predict(with(kCase, {"--constants", constants_file(), "--eta", "3"}));
  EXPECT_EQ(both.rc, 2);
  EXPECT_EQ(both.err, "regolith predict: give --constants or --alpha, --eta and --z1-ratio, not both\n");
  const Outcome law = predict(with(kCase, {"--constants", constants_file(), "--law", "lohse2004"}));
  EXPECT_EQ(law.rc, 2);
  const Outcome missing = predict(with(kCase, {"--constants", "/no/such.toml"}));
  EXPECT_EQ(missing.rc, 2);
  EXPECT_EQ(missing.err, "regolith predict: --constants: /no/such.toml does not exist\n");
}

}  // namespace
}  // namespace regolith::cli
