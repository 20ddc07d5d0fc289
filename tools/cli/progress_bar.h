// Progress reporting on stderr (DESIGN.md §2): a redrawn bar with rate and ETA on a terminal,
// a one-line report every few seconds otherwise, nothing with quiet.
#pragma once

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "tools/pipelines/progress.h"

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

// A pipeline's ProgressReporter on stderr: one Progress bar per task (none with quiet), and
// notes as "gtforge COMMAND: ..." lines (always: they are warnings and remarks, not progress).
class ProgressBar : public ProgressReporter {
 public:
  ProgressBar(std::string command, bool quiet) : command_(std::move(command)), quiet_(quiet) {}
  void Begin(const std::string& task, long long total) override;
  void Advance(long long steps = 1) override;
  void End() override;
  void Note(const std::string& message) override;

 private:
  std::string command_;
  bool quiet_;
  std::unique_ptr<Progress> bar_;
};

}  // namespace gtforge
