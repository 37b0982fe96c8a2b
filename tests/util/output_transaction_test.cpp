#include "regolith/util/output_transaction.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <iostream>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "regolith/util/errors.h"

namespace fs = std::filesystem;
using regolith::util::InputError;
using regolith::util::OutputTransaction;

namespace {

struct Scratch {
  fs::path dir = fs::temp_directory_path() /
                 ("regolith-out-" + std::to_string(::getpid()) + "-" +
                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
  std::string operator/(const std::string& name) const { return (dir / name).string(); }
  // Every name in the folder, sorted: what a user would see with ls -a.
  std::string listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    std::string s;
    for (const auto& n : names) s += n + " ";
    return s;
  }
};

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(OutputTransaction, NothingIsVisibleBeforeCommitAndEverythingAfter) {
  Scratch s;
  OutputTransaction tx;
  tx.declare("--output", s / "a.csv");
  tx.declare("--plot", s / "a.png");
  tx.stage(s / "a.csv", "t,z\n0,0\n");
  tx.stage(s / "a.png", "PNG");
  EXPECT_FALSE(fs::exists(s / "a.csv"));
  EXPECT_FALSE(fs::exists(s / "a.png"));
  tx.commit();
  EXPECT_EQ(contents(s / "a.csv"), "t,z\n0,0\n");
  EXPECT_EQ(contents(s / "a.png"), "PNG");
  EXPECT_EQ(s.listing(), "a.csv a.png ");   // no staging file left
}

TEST(OutputTransaction, ADroppedTransactionLeavesNoFile) {
  Scratch s;
  std::ofstream(s / "old.csv") << "kept";
  {
    OutputTransaction tx;
    tx.declare("--output", s / "old.csv");
    tx.declare("--plot", s / "new.png");
    tx.stage(s / "old.csv", "replacement");
    const std::string staged = tx.staging_path(s / "new.png");
    std::ofstream(staged) << "half a figure";
  }   // a later step failed: the command returns without committing
  EXPECT_EQ(s.listing(), "old.csv ");
  EXPECT_EQ(contents(s / "old.csv"), "kept");
}

TEST(OutputTransaction, AnOutputOverAnInputIsRefusedWhateverItsSpelling) {
  Scratch s;
  std::ofstream(s / "trace.csv") << "raw";
  fs::create_symlink(s / "trace.csv", s / "alias.csv");
  OutputTransaction tx;
  tx.add_input("TRACE", s / "trace.csv");
  EXPECT_EQ(error_of([&] { tx.declare("--output", s / "trace.csv"); }),
            "--output = " + (s / "trace.csv") + " is also the input TRACE: refusing to write over an input");
  const std::string dotted = s.dir.string() + "/./trace.csv";
  EXPECT_NE(error_of([&] { tx.declare("--output", dotted); }).find("is also the input TRACE"),
            std::string::npos);
  EXPECT_NE(error_of([&] { tx.declare("--output", s / "alias.csv"); }).find("is also the input"),
            std::string::npos);
  EXPECT_EQ(contents(s / "trace.csv"), "raw");
}

TEST(OutputTransaction, TwoOutputsOnOnePathAreRefused) {
  Scratch s;
  OutputTransaction tx;
  tx.declare("--posterior", s / "same.png");
  EXPECT_EQ(error_of([&] { tx.declare("--plot", s / "same.png"); }),
            "--plot = " + (s / "same.png") + " is also the output --posterior: give each output its own file");
}

TEST(OutputTransaction, AMissingOrReadOnlyFolderAndAFolderTargetAreRefusedUpFront) {
  Scratch s;
  OutputTransaction tx;
  EXPECT_EQ(error_of([&] { tx.declare("--plot", s / "nodir/x.png"); }),
            "--plot = " + (s / "nodir/x.png") + " cannot be written: folder " + (s / "nodir") +
                " does not exist");
  EXPECT_EQ(error_of([&] { tx.declare("--out", s.dir.string()); }),
            "--out = " + s.dir.string() + " is a directory: expected a file path");
  EXPECT_EQ(error_of([&] { tx.declare("--out", ""); }), "--out is empty: expected a file path");
  if (::geteuid() != 0) {   // root writes into any folder
    fs::create_directory(s / "ro");
    fs::permissions(s / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_NE(error_of([&] { tx.declare("--out", s / "ro/x.csv"); }).find("is not writable"),
              std::string::npos);
  }
}

TEST(OutputTransaction, ADeviceNodeIsWrittenThroughNotReplaced) {
  if (::geteuid() != 0) GTEST_SKIP() << "mknod of a character device needs root";
  Scratch s;
  // A private node with /dev/null's numbers (1, 3): never the system's own /dev/null.
  ASSERT_EQ(::mknod((s / "null").c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);
  OutputTransaction tx;
  tx.declare("--output", s / "null");
  tx.stage(s / "null", "discarded");
  tx.commit();
  struct stat st {};
  ASSERT_EQ(::stat((s / "null").c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_EQ(s.listing(), "null ");
}

TEST(OutputTransaction, AFifoIsWrittenThrough) {
  Scratch s;
  ASSERT_EQ(::mkfifo((s / "pipe").c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = contents(s / "pipe"); });
  OutputTransaction tx;
  tx.declare("--output", s / "pipe");
  tx.stage(s / "pipe", "through the pipe");
  tx.commit();
  reader.join();
  EXPECT_EQ(got, "through the pipe");
}

TEST(OutputTransaction, ASymlinkIsFollowedAndKept) {
  Scratch s;
  std::ofstream(s / "real.csv") << "old";
  fs::create_symlink("real.csv", s / "link.csv");
  OutputTransaction tx;
  tx.declare("--output", s / "link.csv");
  tx.stage(s / "link.csv", "new");
  tx.commit();
  EXPECT_TRUE(fs::is_symlink(s / "link.csv"));
  EXPECT_EQ(contents(s / "real.csv"), "new");
}

TEST(OutputTransaction, AFailedRenameRemovesWhatThisCommitPutInPlace) {
  Scratch s;
  OutputTransaction tx;
  tx.declare("--output", s / "first.csv");
  tx.declare("--plot", s / "second.png");
  tx.stage(s / "first.csv", "one");
  fs::remove(tx.staging_path(s / "second.png"));   // the staged figure vanished
  const std::string e = error_of([&] { tx.commit(); });
  EXPECT_EQ(e, "--plot = " + (s / "second.png") +
                   " cannot be written (No such file or directory); the outputs already put in "
                   "place were removed");
  EXPECT_EQ(s.listing(), "");
}

TEST(OutputTransaction, StagingFilesOfAKilledRunAreSweptButALiveOnesAreKept) {
  Scratch s;
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);   // its pid now names no process (reuse within the test is unlikely)
  const std::string stale = s / (".out.csv.regolith-" + std::to_string(dead) + "-0.tmp");
  const std::string live = s / (".out.csv.regolith-" + std::to_string(::getppid()) + "-0.tmp");
  std::ofstream(stale) << "x";
  std::ofstream(live) << "x";
  OutputTransaction tx;
  tx.declare("--output", s / "out.csv");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
}

TEST(OutputTransaction, SigtermRemovesStagedFilesAndExits143) {
  Scratch s;
  const pid_t child = ::fork();
  if (child == 0) {
    regolith::util::install_interrupt_cleanup();
    OutputTransaction tx;
    tx.declare("--trace", s / "tr.csv");
    tx.stage(s / "tr.csv", std::string(1 << 20, 'x'));
    ::raise(SIGTERM);
    ::_exit(0);   // not reached
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 143);
  EXPECT_EQ(s.listing(), "");
}

TEST(OutputTransaction, AFullDiskOnStandardOutputIsReported) {
  const pid_t child = ::fork();
  if (child == 0) {
    std::FILE* full = std::fopen("/dev/full", "w");
    if (!full) ::_exit(3);
    ::dup2(::fileno(full), STDOUT_FILENO);
    std::cout << "small";   // still in the buffer: the flush itself fails, with its reason
    const bool named = regolith::util::flush_stdout() == "No space left on device";
    std::cout << std::string(1 << 16, 'x');   // fails while writing, before any flush
    const bool noticed = !regolith::util::flush_stdout().empty();
    ::_exit(named && noticed ? 0 : 1);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

// /dev/stdout is a link through /proc to a pipe with no path: it is written through as given.
TEST(OutputTransaction, DevStdoutIsWrittenThrough) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t child = ::fork();
  if (child == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    ::close(fds[0]);
    try {
      OutputTransaction tx;
      tx.declare("--trace", "/dev/stdout");
      tx.stage("/dev/stdout", "through stdout");
      tx.commit();
    } catch (...) {
      ::_exit(1);
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string got;
  char buf[256];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) got.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(got, "through stdout");
}
