#include "regolith/util/input_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "regolith/util/errors.h"

namespace fs = std::filesystem;
using regolith::util::InputError;
using regolith::util::read_input_file;

namespace {

// A private folder per test, removed afterwards.
struct Scratch {
  fs::path dir = fs::temp_directory_path() /
                 ("regolith-input-" + std::to_string(::getpid()) + "-" +
                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
};

std::string message_of(const std::string& path, const std::string& field) {
  try {
    read_input_file(path, field);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(InputFile, ReadsAWholeFileByteForByte) {
  Scratch s;
  const std::string text("a,b\n1,2\r\n\0tail", 14);
  std::ofstream(s.dir / "x.csv", std::ios::binary) << text;
  EXPECT_EQ(read_input_file((s.dir / "x.csv").string(), "--batch"), text);
}

TEST(InputFile, AFolderIsNamedAsAFolder) {
  Scratch s;
  EXPECT_EQ(message_of(s.dir.string(), "--batch"),
            "--batch = " + s.dir.string() + " is a directory, not a file");
}

TEST(InputFile, AMissingFileIsNamed) {
  Scratch s;
  const std::string p = (s.dir / "none.csv").string();
  EXPECT_EQ(message_of(p, "--material"), "--material = " + p + " does not exist");
  EXPECT_EQ(message_of(p + "/deeper", "--material"),
            "--material = " + p + "/deeper does not exist");
  EXPECT_EQ(message_of("", "--constants"), "--constants is empty: expected a file path");
}

TEST(InputFile, AnUnreadableFileGivesTheReason) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads any file";
  Scratch s;
  const fs::path p = s.dir / "locked.csv";
  std::ofstream(p) << "x\n";
  fs::permissions(p, fs::perms::none);
  EXPECT_NE(message_of(p.string(), "--batch").find("cannot be read (Permission denied)"),
            std::string::npos);
}

TEST(InputFile, ADeviceIsReadAsAStream) {
  EXPECT_EQ(read_input_file("/dev/null", "--batch"), "");
}

TEST(InputFile, AFifoIsReadAsAStream) {
  Scratch s;
  const fs::path p = s.dir / "pipe";
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  const pid_t child = ::fork();
  if (child == 0) {
    std::ofstream(p) << "a\n1\n";
    ::_exit(0);
  }
  EXPECT_EQ(read_input_file(p.string(), "--batch"), "a\n1\n");
  ::waitpid(child, nullptr, 0);
}

TEST(InputFile, ADashIsAFileNameUnlessStandardInputIsAllowed) {
  EXPECT_EQ(message_of("-", "--constants"), "--constants = - does not exist");
}

TEST(InputFile, WithoutAFieldThePathAloneIsNamed) {
  Scratch s;
  EXPECT_EQ(message_of(s.dir.string(), ""), s.dir.string() + " is a directory, not a file");
  EXPECT_EQ(message_of("", ""), "the file name is empty: expected a file path");
}

TEST(InputFile, ADashIsStandardInputWhenAllowed) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const int saved = ::dup(STDIN_FILENO);
  ASSERT_EQ(::dup2(fds[0], STDIN_FILENO), STDIN_FILENO);
  ::close(fds[0]);
  ASSERT_EQ(::write(fds[1], "a,b\n1,2\n", 8), 8);
  ::close(fds[1]);
  const std::string got = read_input_file("-", "--batch", true);
  ::dup2(saved, STDIN_FILENO);
  ::close(saved);
  EXPECT_EQ(got, "a,b\n1,2\n");
}
