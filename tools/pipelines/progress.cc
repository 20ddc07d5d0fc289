#include "tools/pipelines/progress.h"

namespace gtforge {

namespace {
class Silent : public ProgressReporter {
 public:
  void Begin(const std::string&, long long) override {}
  void Advance(long long) override {}
  void End() override {}
  void Note(const std::string&) override {}
};
}  // namespace

ProgressReporter& SilentProgress() {
  static Silent silent;
  return silent;
}

}  // namespace gtforge
