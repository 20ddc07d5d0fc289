// Timing helpers shared by the `gtforge bench ...` commands: medians of repeated runs.
#pragma once

#include <algorithm>
#include <chrono>
#include <functional>
#include <utility>
#include <vector>

namespace gtforge {

// Seconds one call of fn takes.
inline double SecondsOf(const std::function<void()>& fn) {
  const auto start = std::chrono::steady_clock::now();
  fn();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

inline double Median(std::vector<double> t) {
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

// Median seconds of `repeats` calls of fn, after `warmup` untimed calls.
inline double MedianSeconds(int repeats, const std::function<void()>& fn, int warmup = 1) {
  for (int i = 0; i < warmup; ++i) fn();
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) t.push_back(SecondsOf(fn));
  return Median(t);
}

// Medians of a and b timed alternately, so drift (clock boost, other load) hits both alike.
inline std::pair<double, double> MedianSecondsInterleaved(int repeats, const std::function<void()>& a,
                                                          const std::function<void()>& b) {
  a();  // warm-up
  b();
  std::vector<double> ta, tb;
  for (int i = 0; i < repeats; ++i) {
    ta.push_back(SecondsOf(a));
    tb.push_back(SecondsOf(b));
  }
  return {Median(ta), Median(tb)};
}

}  // namespace gtforge
