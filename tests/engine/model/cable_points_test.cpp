// Cable points by position (spec/robot_spec.hpp CablePoint::position, model/compile.cpp
// bind_cable_point): the Puppy's cables given by the positions of their points compile to
// the same cables as the triangle form; a point far off the body is refused with the
// distance and the nearest surface point; positions survive re-meshing a box.
#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "mesh/primitives.hpp"
#include "mesh/surface_query.hpp"
#include "model/compile.hpp"

namespace sinew {
namespace {

RobotSpec by_position(RobotSpec spec, const TetMesh& mesh) {
  const RowMatrixX3i surface = boundary_triangles(mesh);
  const Eigen::VectorXd X = Eigen::Map<const Eigen::VectorXd>(mesh.nodes.data(), mesh.nodes.size());  // row-major: x0 y0 z0 x1 ...
  for (CableSpec& c : spec.cables)
    for (CablePoint& p : c.points) {
      const Eigen::Vector3d at = surface_point_position(surface, p.triangle, p.barycentric, X);
      p = cable_point_at(at.x(), at.y(), at.z());
    }
  return spec;
}

TEST(CablePoints, ThePuppyByPositionIsThePuppy) {
  auto spec = load_robot(std::string(SINEW_SOURCE_DIR) + "/robots/puppy.json");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  auto mesh = load_body_mesh(*spec);
  ASSERT_TRUE(mesh.ok());
  const RobotSpec moved = by_position(*spec, *mesh);
  // and it survives the file
  auto reread = parse_robot_json(robot_to_json(moved));
  ASSERT_TRUE(reread.ok()) << reread.error().message;
  auto a = compile_model(*spec, *mesh), b = compile_model(*reread, *mesh);
  ASSERT_TRUE(a.ok() && b.ok());
  const Eigen::VectorXd X = (*a)->rest_positions();
  ASSERT_EQ((*a)->cables.size(), (*b)->cables.size());
  for (size_t c = 0; c < (*a)->cables.size(); ++c) {
    SCOPED_TRACE((*a)->cables[c].name);
    EXPECT_NEAR((*a)->cables[c].assembly_length, (*b)->cables[c].assembly_length, 1e-12);
    const auto pa = cable_point_positions(**a, static_cast<int>(c), X), pb = cable_point_positions(**b, static_cast<int>(c), X);
    ASSERT_EQ(pa.size(), pb.size());
    for (size_t i = 0; i < pa.size(); ++i) EXPECT_LT((pa[i] - pb[i]).norm(), 1e-12);
    // the deformed cable follows the same nodes: a rigid shift moves every point with it
    Eigen::VectorXd x = X;
    for (int n = 0; n < (*a)->num_nodes(); ++n) x.segment<3>(3 * n) += Eigen::Vector3d(0.01, 0.002, -0.003);
    EXPECT_NEAR(cable_length(**a, static_cast<int>(c), x), cable_length(**b, static_cast<int>(c), x), 1e-12);
  }
}

TEST(CablePoints, AFarPointIsRefusedWithWhereTheSurfaceIs) {
  auto robot = testing::make_box_robot();
  RobotSpec spec = robot.spec;
  spec.cables[0].points[0] = cable_point_at(0.02, 0.3, 0.01);  // 30 cm above a 4 cm box
  auto m = compile_model(spec, robot.mesh);
  ASSERT_FALSE(m.ok());
  const std::string e = m.error().message;
  EXPECT_EQ(e.rfind("cables[0].points[0].position (0.0200, 0.3000, 0.0100) is ", 0), 0u) << e;
  EXPECT_NE(e.find("mm from the body's surface (the closest surface point is at "), std::string::npos) << e;
  // a point a millimetre inside the surface binds to the surface
  spec.cables[0].points[0] = cable_point_at(0.02, 0.001, 0.01);
  EXPECT_TRUE(compile_model(spec, robot.mesh).ok());
}

TEST(CablePoints, PositionsSurviveReMeshing) {
  // the same box meshed coarse and fine: a cable by position binds to the same place on both
  auto coarse = testing::make_box_robot({0.04, 0.02, 0.02}, 2, 1, 1);
  auto fine = testing::make_box_robot({0.04, 0.02, 0.02}, 8, 4, 4);
  RobotSpec spec = coarse.spec;
  spec.cables[0].points = {cable_point_at(0.005, 0.02, 0.013), cable_point_at(0.0331, 0.02, 0.006)};  // on the top face
  spec.motors[0].max_contraction = 0.01;
  for (const TetMesh* mesh : {&coarse.mesh, &fine.mesh}) {
    auto m = compile_model(spec, *mesh);
    ASSERT_TRUE(m.ok()) << m.error().message;
    const auto p = cable_point_positions(**m, 0, (*m)->rest_positions());
    EXPECT_LT((p[0] - Eigen::Vector3d(0.005, 0.02, 0.013)).norm(), 1e-12);
    EXPECT_LT((p[1] - Eigen::Vector3d(0.0331, 0.02, 0.006)).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace sinew
