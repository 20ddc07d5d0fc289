#include "tools/cli/progress_bar.h"

#include <unistd.h>

#include <cstdio>

namespace gtforge {

Progress::Progress(std::string label, long long total, bool quiet)
    : label_(std::move(label)), total_(total), quiet_(quiet), tty_(isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

Progress::~Progress() { Finish(); }

void Progress::Advance(long long n) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += n;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  if (since >= (tty_ ? 0.1 : 5.0)) {
    last_draw_ = now;
    Draw(false);
  }
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  Draw(true);
}

void Progress::Draw(bool final) {
  if (quiet_ || (final && !tty_ && drawn_ == done_)) return;
  drawn_ = done_;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? done_ / elapsed : 0;
  const double eta = rate > 0 ? (total_ - done_) / rate : 0;
  char line[256];
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? static_cast<int>(kWidth * done_ / total_) : kWidth;
    std::string bar(filled, '#');
    bar.resize(kWidth, '.');
    std::snprintf(line, sizeof(line), "\r%s [%s] %lld/%lld  %.1f/s  ETA %.0fs ", label_.c_str(),
                  bar.c_str(), done_, total_, rate, eta);
    std::fputs(line, stderr);
    if (final) std::fputs("\n", stderr);
  } else {
    std::snprintf(line, sizeof(line), "%s: %lld/%lld (%.1f/s, ETA %.0fs)\n", label_.c_str(), done_,
                  total_, rate, eta);
    std::fputs(line, stderr);
  }
  std::fflush(stderr);
}

void ProgressBar::Begin(const std::string& task, long long total) {
  bar_ = std::make_unique<Progress>(task, total, quiet_);
}

void ProgressBar::Advance(long long steps) {
  if (bar_) bar_->Advance(steps);
}

void ProgressBar::End() {
  if (bar_) bar_->Finish();
  bar_.reset();
}

void ProgressBar::Note(const std::string& message) {
  std::fprintf(stderr, "gtforge %s: %s\n", command_.c_str(), message.c_str());
}

}  // namespace gtforge
