// Settling under gravity (sim/rollout.cpp) of soft and small bodies, and the designer's
// message when a body truly cannot carry itself (issue 13, item 7).
#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "sim/stand_check.hpp"

namespace sinew {
namespace {

SettleResult settle_box(const Eigen::Vector3d& size, double youngs_modulus, double motor_mass, std::shared_ptr<const Model>* out) {
  auto box = testing::make_box_robot(size, 6, 3, 3, true);
  box.spec.material.youngs_modulus = youngs_modulus;
  box.spec.motor_mass.mass = motor_mass;
  auto model = testing::compile_or_die(box.spec, box.mesh);
  if (out) *out = model;
  Simulator sim(model);
  return settle(sim, model->rest_positions());
}

TEST(Settle, SoftAndSmallBodiesComeToRest) {
  for (double e : {5e3, 15e3}) {
    for (double length : {0.13, 0.01}) {
      std::shared_ptr<const Model> m;
      const SettleResult r = settle_box({length, 0.3 * length, 0.3 * length}, e, 0.0, &m);
      EXPECT_TRUE(succeeded(r.status)) << length * 100 << " cm at " << e * 1e-3 << " kPa: " << to_string(r.status)
                                       << " at step " << r.steps << ": " << settle_failure_message(*m, r);
      EXPECT_LT(r.max_speed, 1e-4);
      const LoadReport load = load_report(*m, r.x);
      EXPECT_FALSE(load.too_soft()) << load.squash;
      EXPECT_LT(load.sag, 0.05 * load.height);
      std::printf("%.0f cm box at %.0f kPa: settled in %d steps, sag %.3g mm of %.3g mm\n", length * 100, e * 1e-3, r.steps,
                  load.sag * 1e3, load.height * 1e3);
    }
  }
}

TEST(Settle, ABodyTooSoftForItsLoadIsToldItSquashes) {
  // 140 g of motors on a 1 cm foam block of 5 kPa
  std::shared_ptr<const Model> m;
  const SettleResult r = settle_box({0.01, 0.003, 0.003}, 5e3, 0.14, &m);
  const LoadReport load = load_report(*m, r.x);
  EXPECT_TRUE(load.too_soft());
  // whether the solver stops or it comes to rest squashed, it has not stood up
  EXPECT_TRUE(!succeeded(r.status) || load.sag > 0.3 * load.height) << load.sag << " of " << load.height;
  EXPECT_GT(load.squash, 1.0);
  EXPECT_NEAR(load.support_area, 0.01 * 0.003, 1e-9) << "its bottom face";
  EXPECT_NEAR(load.pressure, m->total_mass() * 9.81 / (0.01 * 0.003), 1e-6 * load.pressure);
  const StandReport stand = classify_settling(*m, r);
  EXPECT_TRUE(stand.verdict == Stance::kSquashes || stand.verdict == Stance::kUnsettled) << stand.description;
  EXPECT_FALSE(stood_enough(stand));
  const std::string msg = settle_failure_message(*m, r);
  if (stand.verdict == Stance::kSquashes) {
    EXPECT_NE(msg.find("squashes: its centre of mass sank"), std::string::npos) << msg;
    EXPECT_NE(msg.find("140 g of it the motor assembly"), std::string::npos) << msg;
    EXPECT_NE(msg.find("a stiffer material"), std::string::npos) << msg;
  }
  EXPECT_NE(msg.find("sinew --headless check"), std::string::npos) << msg;
  std::printf("settle: %s after %d steps; %s\n", to_string(r.status), r.steps, msg.c_str());
}

}  // namespace
}  // namespace sinew
