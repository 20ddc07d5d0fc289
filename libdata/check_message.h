// The one-line messages of the dataset checks (libdata/bop_checks, scannet_checks): a printf
// format with up to two numbers.
#pragma once

#include <cstdio>
#include <string>

namespace gtforge {

inline std::string CheckMessage(const char* fmt, double a, double b = 0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

}  // namespace gtforge
