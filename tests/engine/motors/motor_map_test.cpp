// Contracted length -> encoder counts: within one count of u / r, and nothing
// beyond a motor's limits ever becomes a count, however wild the input.
#include "motors/motor_map.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace sinew {
namespace {

TEST(MotorMap, CountsFollowUOverR) {
  MotorHardware m;
  for (double u : {-0.005, -0.001, 0.0, 0.0042, 0.01, 0.03}) {
    auto c = contraction_to_counts(m, u, "m");
    ASSERT_TRUE(c.ok()) << c.error().message;
    const double exact = u / m.spool_radius / (2 * M_PI) * m.counts_per_revolution;
    EXPECT_LE(std::abs(*c - exact), 0.5 + 1e-9);
    EXPECT_NEAR(counts_to_contraction(m, *c), u, m.spool_radius * 2 * M_PI / m.counts_per_revolution);
  }
  m.direction = -1;
  EXPECT_EQ(*contraction_to_counts(m, 0.01, "m"), -*contraction_to_counts(MotorHardware{}, 0.01, "m"));
}

TEST(MotorMap, NoValueBeyondTheLimitsEverBecomesACount) {
  const MotorHardware m;
  const int lo = *contraction_to_counts(m, m.min_contraction, "m"), hi = *contraction_to_counts(m, m.max_contraction, "m");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> wide(-1.0, 1.0);
  const double specials[] = {std::nan(""), std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(), 1e300, -1e300, m.max_contraction + 1e-12};
  int accepted = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = i < 6 ? specials[i] : wide(rng) * (i % 2 ? 0.05 : 1e3);
    auto c = contraction_to_counts(m, u, "m");
    if (!c.ok()) {
      EXPECT_NE(c.error().message.find("nothing sent"), std::string::npos);
      continue;
    }
    ++accepted;
    EXPECT_GE(*c, lo);
    EXPECT_LE(*c, hi);
  }
  EXPECT_GT(accepted, 1000);
}

TEST(MotorMap, SpeedLimit) {
  const MotorHardware m;
  EXPECT_TRUE(check_speed(m, 0.0, 0.001, 0.033, "m").ok());
  EXPECT_FALSE(check_speed(m, 0.0, 0.01, 0.033, "m").ok());
  EXPECT_FALSE(check_speed(m, 0.0, std::nan(""), 0.033, "m").ok());
  EXPECT_FALSE(check_speed(m, 0.0, 0.001, 0.0, "m").ok());
}

}  // namespace
}  // namespace sinew
