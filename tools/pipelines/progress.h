// How a pipeline reports progress and remarks, without knowing who listens: the CLI draws a bar
// (tools/cli/progress_bar.h); tests and library callers pass SilentProgress().
#pragma once

#include <string>

namespace gtforge {

class ProgressReporter {
 public:
  virtual ~ProgressReporter() = default;
  // A task of `total` steps begins; tasks of one reporter come one after another.
  virtual void Begin(const std::string& task, long long total) = 0;
  virtual void Advance(long long steps = 1) = 0;  // called from worker threads
  virtual void End() = 0;
  // A one-line warning or remark for the user ("model X is open; sliced with --open-mesh drop").
  virtual void Note(const std::string& message) = 0;
};

// Ignores everything.
ProgressReporter& SilentProgress();

// Begin() now, End() when it goes out of scope (or at Finish()).
class ProgressTask {
 public:
  ProgressTask(ProgressReporter& reporter, const std::string& task, long long total) : reporter_(reporter) {
    reporter_.Begin(task, total);
  }
  ~ProgressTask() { Finish(); }
  ProgressTask(const ProgressTask&) = delete;
  ProgressTask& operator=(const ProgressTask&) = delete;
  void Advance(long long steps = 1) { reporter_.Advance(steps); }
  void Finish() {
    if (!ended_) reporter_.End();
    ended_ = true;
  }

 private:
  ProgressReporter& reporter_;
  bool ended_ = false;
};

}  // namespace gtforge
