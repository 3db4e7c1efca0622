// ParaView animations: a VTU file per state and the PVD collection that times them.
#include "io/vtu_io.hpp"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/atomic_file.hpp"
#include "io_test_support.hpp"

namespace sinew {
namespace {

using io_test::contains;
using io_test::error_of;
using io_test::simulate_box;
using io_test::Simulated;
using io_test::TempDir;
namespace fs = std::filesystem;

TEST(VtuAnimation, WritesOneFramePerStateAndACollection) {
  const Simulated s = simulate_box(3);
  ASSERT_TRUE(s.model);
  TempDir dir;
  ASSERT_TRUE(write_vtu_animation(dir.file(""), s.model->mesh, s.trajectory.states, 0.5).ok());
  for (int k = 0; k <= 3; ++k) EXPECT_TRUE(fs::exists(dir.file(vtu_frame_name(k)))) << k;
  EXPECT_EQ(vtu_frame_name(12), "frame_0012.vtu");
  auto pvd = read_file(dir.file("motion.pvd"));
  ASSERT_TRUE(pvd.ok());
  EXPECT_TRUE(contains(*pvd, "type=\"Collection\""));
  EXPECT_TRUE(contains(*pvd, "timestep=\"1.5\" group=\"\" part=\"0\" file=\"frame_0003.vtu\""));
  auto frame = read_file(dir.file("frame_0001.vtu"));
  ASSERT_TRUE(frame.ok());
  EXPECT_TRUE(contains(*frame, "Name=\"displacement\""));

  EXPECT_TRUE(contains(error_of(write_vtu_animation(dir.file("no/such"), s.model->mesh, s.trajectory.states, 0.5)),
                       "does not exist"));
  std::vector<Eigen::VectorXd> wrong = {Eigen::VectorXd::Zero(6)};
  EXPECT_TRUE(contains(error_of(write_vtu_animation(dir.file(""), s.model->mesh, wrong, 0.5)), "nodes"));
}

}  // namespace
}  // namespace sinew
