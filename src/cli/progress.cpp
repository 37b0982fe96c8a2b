#include "regolith/cli/progress.h"

#include <unistd.h>

#include <iostream>

namespace regolith::cli {

bool progress_wanted(const std::ostream& err, bool quiet) {
  if (quiet) return false;
  // Only the real stderr: a command run with a string stream (tests, a composing command) must
  // not draw on the terminal behind it.
  if (err.rdbuf() != std::cerr.rdbuf()) return false;
  return ::isatty(STDERR_FILENO) == 1;
}

Progress::Progress(std::ostream& err, std::string what, long total, bool enabled)
    : Progress(err, std::move(what), total, enabled, Timing{}) {}

Progress::Progress(std::ostream& err, std::string what, long total, bool enabled, Timing timing)
    : err_(err), what_(std::move(what)), total_(total), enabled_(enabled), timing_(timing),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

Progress::~Progress() { finish(); }

void Progress::update(long done) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  done_ = done;
  draw_locked(false);
}

void Progress::update(long done, long total) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  done_ = done;
  total_ = total;
  draw_locked(false);
}

void Progress::step() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  draw_locked(false);
}

void Progress::draw_locked(bool force) {
  if (finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force) {
    if (now - start_ < timing_.delay) return;
    if (drawn_width_ > 0 && now - last_draw_ < timing_.interval) return;
  }
  last_draw_ = now;
  std::string line = what_ + " " + std::to_string(done_) + "/" + std::to_string(total_);
  const std::size_t width = line.size();
  // Overwrite a longer previous line completely.
  if (width < drawn_width_) line.append(drawn_width_ - width, ' ');
  err_ << '\r' << line << std::flush;
  drawn_width_ = width;
}

void Progress::finish() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (drawn_width_ == 0) return;   // nothing on screen: leave the terminal alone
  err_ << '\r' << std::string(drawn_width_, ' ') << '\r' << std::flush;
  drawn_width_ = 0;
}

long Progress::done() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return done_;
}

std::function<void(long, long)> Progress::callback() {
  return [this](long done, long total) { update(done, total); };
}

}  // namespace regolith::cli
