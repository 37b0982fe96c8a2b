// A progress counter for long commands: "regolith sbc: draws 1200/40000" redrawn in place on a
// terminal's stderr, so that a run of seconds or minutes is not mistaken for a hang. Nothing is
// drawn when stderr is not a terminal (a pipe, a file, a test's string stream) or with --quiet,
// so scripts and logs see only the command's own output.
//
// Library code never sees this class: it takes a plain callback (done, total) and the command
// passes `Progress::callback()`.
#pragma once

#include <chrono>
#include <functional>
#include <iosfwd>
#include <mutex>
#include <string>

namespace regolith::cli {

// True when progress belongs on `err`: it is the process's std::cerr, file descriptor 2 is a
// terminal (isatty), and `quiet` is off.
bool progress_wanted(const std::ostream& err, bool quiet);

class Progress {
 public:
  struct Timing {
    std::chrono::milliseconds delay{500};      // nothing is drawn before this much time has passed
    std::chrono::milliseconds interval{100};   // at most one redraw per interval
  };

  // `what` names the command and the unit counted ("regolith sbc: draws"). Draws only when
  // `enabled`; a disabled Progress costs one branch per update.
  Progress(std::ostream& err, std::string what, long total, bool enabled);
  Progress(std::ostream& err, std::string what, long total, bool enabled, Timing timing);
  ~Progress();   // finish()
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Sets the count done (and the total, when it changes mid-run, e.g. a chain extended).
  // Thread-safe; redraws at most once per interval.
  void update(long done);
  void update(long done, long total);
  // Adds one to the count (worker threads).
  void step();
  // Erases the line, so that what follows on the terminal starts clean. Idempotent.
  void finish();

  long done() const;   // the count so far

  // A callback for library code: (done, total).
  std::function<void(long, long)> callback();

 private:
  void draw_locked(bool force);

  std::ostream& err_;
  std::string what_;
  long total_ = 0;
  long done_ = 0;
  bool enabled_ = false;
  bool finished_ = false;
  Timing timing_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::size_t drawn_width_ = 0;   // characters of the last line drawn (0: nothing on screen)
  mutable std::mutex mutex_;
};

}  // namespace regolith::cli
