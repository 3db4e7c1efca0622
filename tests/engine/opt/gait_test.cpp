// The targets' turn and the partly turned targets of the continuation towards a sharp
// turn (opt/gait.hpp), against paths whose answer is known by hand: an arc sweeps s / r
// radians, and an arc turned half-way is the arc of twice its radius.
#include "opt/gait.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace sinew {
namespace {

GaitTiming timing() {
  GaitTiming t;
  t.prep_steps = 10;
  t.cycle_steps = 60;
  return t;
}
constexpr double kStep = 0.05;  // [s]

// a right arc that sweeps `deg` over the two cycles at 20 mm/s
TargetPath arc(double deg) {
  TargetPath p;
  p.kind = TargetPath::Kind::kArc;
  p.speed = 0.02;
  p.turn_left = false;
  p.radius = p.speed * 2 * timing().cycle_steps * kStep / (deg * M_PI / 180);
  return p;
}

// the turn between the first move and the last: on an arc of n equal chords, the swept
// angle less one chord's
TEST(GaitTargets, TurnOfAnArcIsItsSweptAngleAndOfALineZero) {
  const Eigen::Vector3d rest(0.1, 0.03, -0.2);
  const double chords = 2 * timing().cycle_steps;
  EXPECT_NEAR(target_turn_deg(target_com(arc(90), rest, timing(), kStep)), -90 * (chords - 1) / chords, 1e-9);
  EXPECT_NEAR(target_turn_deg(target_com(arc(200), rest, timing(), kStep)), -200 * (chords - 1) / chords,
              1e-9);  // past 180: not wrapped
  TargetPath left = arc(60);
  left.turn_left = true;
  EXPECT_NEAR(target_turn_deg(target_com(left, rest, timing(), kStep)), 60 * (chords - 1) / chords, 1e-9);
  TargetPath line;
  line.speed = 0.02;
  line.heading_deg = 30;
  EXPECT_NEAR(target_turn_deg(target_com(line, rest, timing(), kStep)), 0, 1e-9);
  EXPECT_EQ(target_turn_deg(std::vector<Eigen::Vector3d>(20, rest)), 0);  // never moves
}

TEST(GaitTargets, PartlyTurnedTargetsScaleThePathsTurns) {
  const Eigen::Vector3d rest(0.1, 0.03, -0.2);
  const std::vector<Eigen::Vector3d> path = target_com(arc(90), rest, timing(), kStep);
  const double turn = target_turn_deg(path);
  // all the way: the path itself
  const auto full = partly_turned_targets(path, 1);
  ASSERT_EQ(full.size(), path.size());
  for (size_t k = 0; k < path.size(); ++k) EXPECT_LT((full[k] - path[k]).norm(), 1e-12) << "step " << k + 1;
  // none of the way: the straight line along the first move, covering the path's length by
  // each step, at the path's height; still during the preparatory phase
  const auto none = partly_turned_targets(path, 0);
  const Eigen::Vector3d first = (path[timing().prep_steps] - path[timing().prep_steps - 1]).normalized();
  double walked = 0;
  for (size_t k = 1; k < path.size(); ++k) {
    walked += (path[k] - path[k - 1]).norm();
    EXPECT_LT((none[k] - (rest + walked * first)).norm(), 1e-12) << "step " << k + 1;
  }
  for (int k = 0; k < timing().prep_steps; ++k) EXPECT_EQ(none[k], rest);
  // a fraction of the way turns that fraction of the path's turn
  for (double f : {0.0, 0.25, 0.5, 0.75, 1.0})
    EXPECT_NEAR(target_turn_deg(partly_turned_targets(path, f)), f * turn, 1e-9) << "fraction " << f;
  // half-way on a quarter circle: the arc of twice the radius (to within the half chord
  // angle its first move starts off: 0.19 degrees over 120 mm here)
  TargetPath wide = arc(45);
  const auto half = partly_turned_targets(path, 0.5), arc45 = target_com(wide, rest, timing(), kStep);
  double worst = 0;
  for (size_t k = 0; k < path.size(); ++k) worst = std::max(worst, (half[k] - arc45[k]).norm());
  EXPECT_LT(worst, 1e-3);
  // a turn past 180 degrees scales the same way (a U-turn and more)
  const auto u = target_com(arc(270), rest, timing(), kStep);
  EXPECT_NEAR(target_turn_deg(partly_turned_targets(u, 1.0 / 3)), target_turn_deg(u) / 3, 1e-9);
}

}  // namespace
}  // namespace sinew
