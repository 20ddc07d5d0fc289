// The error of a command line that cannot be run as given: options that exclude or need each other,
// an option value out of its range. Pipelines throw it while checking their options, before they
// read or write anything; the CLI prints it as one line and exits with 2 (DESIGN.md §2). Bad input
// files are std::runtime_error (exit 1).
#pragma once

#include <stdexcept>

namespace gtforge {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gtforge
