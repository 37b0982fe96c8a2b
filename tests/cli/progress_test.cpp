#include "regolith/cli/progress.h"

#include <gtest/gtest.h>

#include <sstream>
#include <thread>
#include <vector>

namespace regolith::cli {
namespace {

const Progress::Timing kImmediate{std::chrono::milliseconds(0), std::chrono::milliseconds(0)};

TEST(Progress, DrawsDoneOverTotalInPlaceAndErasesItAtTheEnd) {
  std::ostringstream err;
  {
    Progress p(err, "regolith sbc: draws", 40, true, kImmediate);
    p.update(3);
    p.update(12);
    p.finish();
    p.finish();   // idempotent
  }
  EXPECT_EQ(err.str(), "\rregolith sbc: draws 3/40\rregolith sbc: draws 12/40"
                       "\r                         \r");
}

TEST(Progress, AShorterLineOverwritesTheLongerOne) {
  std::ostringstream err;
  Progress p(err, "x", 100, true, kImmediate);
  p.update(100);
  p.update(5, 9);
  EXPECT_EQ(err.str(), "\rx 100/100\rx 5/9    ");
}

TEST(Progress, DisabledOrBeforeItsDelayDrawsNothing) {
  std::ostringstream off, early;
  {
    Progress p(off, "x", 10, false, kImmediate);
    p.update(5);
    p.step();
  }
  {
    Progress p(early, "x", 10, true, {std::chrono::hours(1), std::chrono::milliseconds(0)});
    p.update(5);
  }
  EXPECT_EQ(off.str(), "");
  EXPECT_EQ(early.str(), "");   // a run shorter than the delay leaves the terminal untouched
}

TEST(Progress, ThrottledToOneRedrawPerInterval) {
  std::ostringstream err;
  Progress p(err, "x", 1000, true, {std::chrono::milliseconds(0), std::chrono::hours(1)});
  for (long i = 1; i <= 1000; ++i) p.update(i);
  EXPECT_EQ(err.str(), "\rx 1/1000");   // the first draw only, then nothing within the hour
}

TEST(Progress, StepsFromWorkerThreadsAllCount) {
  std::ostringstream err;
  Progress p(err, "x", 4000, true, {std::chrono::milliseconds(0), std::chrono::hours(1)});
  std::vector<std::thread> pool;
  for (int t = 0; t < 4; ++t)
    pool.emplace_back([&] {
      for (int i = 0; i < 1000; ++i) p.step();
    });
  for (auto& t : pool) t.join();
  EXPECT_EQ(p.done(), 4000);
  p.finish();
  // The library's callback form sets the count and the total.
  std::ostringstream err2;
  Progress q(err2, "y", 1, true, kImmediate);
  q.callback()(7, 9);
  EXPECT_EQ(err2.str(), "\ry 7/9");
}

TEST(Progress, OnlyTheRealStderrOfATerminalGetsIt) {
  std::ostringstream s;
  EXPECT_FALSE(progress_wanted(s, false));   // a string stream is never a terminal
  EXPECT_FALSE(progress_wanted(s, true));
}

}  // namespace
}  // namespace regolith::cli
