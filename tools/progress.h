// Progress reporting on stderr (DESIGN.md §2): a redrawn bar with rate and ETA on a terminal,
// a one-line report every few seconds otherwise, nothing with quiet.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace gtforge {

class Progress {
 public:
  Progress(std::string label, long long total, bool quiet);
  ~Progress();  // finishes the line
  void Advance(long long n = 1);  // thread-safe
  void Finish();

 private:
  void Draw(bool final);
  std::string label_;
  long long total_, done_ = 0, drawn_ = -1;  // drawn_: done_ at the last report
  bool quiet_, tty_, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mutex_;
};

}  // namespace gtforge
