#pragma once
// Bounds on time in tests that scale with how fast this machine is right now: a busy 2-core
// runner, a sanitizer build and an idle workstation all get a bound that means the same
// thing ("bounded", not "fast": speed is the benchmark's). slowness() times a fixed piece of
// work like the code under test does (allocation, sorting, floating point) against what an
// idle Release build took here, at least 1.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

namespace sinew::testing {

// seconds for a fixed mix of work, the best of three (a moment's preemption is not slowness)
inline double reference_work_seconds() {
  double best = 1e9;
  for (int round = 0; round < 3; ++round) {
    const auto t0 = std::chrono::steady_clock::now();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<double> v(100000);
    for (double& x : v) x = u(rng);
    std::sort(v.begin(), v.end());
    std::vector<std::unique_ptr<std::vector<int>>> small;
    for (int i = 0; i < 20000; ++i) small.push_back(std::make_unique<std::vector<int>>(8, i));
    volatile double sum = 0;
    for (int i = 0; i < 1000000; ++i) sum = sum + v[i % v.size()] * 1.0000001;
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

// how many times slower than an idle Release build this machine is now (>= 1)
inline double slowness() {
  constexpr double kIdleRelease = 0.010;  // [s] reference_work_seconds(), idle, Release, 2026-12-22
  const double s = std::max(1.0, reference_work_seconds() / kIdleRelease);
  std::printf("time bounds scaled by %.2f (this machine's slowness now)\n", s);
  return s;
}

}  // namespace sinew::testing
