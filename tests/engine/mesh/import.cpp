#include <gtest/gtest.h>

#include "mesh/mesh_io.hpp"
#include "test_meshes.hpp"

namespace sinew {
namespace {

using test::box_surface;
using test::TempDir;

TEST(ImportSurface, ObjCubeCountsAndVolume) {
  TempDir dir;
  auto s = import_surface(dir.write("cube.obj", test::to_obj(box_surface())));
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->vertices.rows(), 8);
  EXPECT_EQ(s->triangles.rows(), 12);
  const auto r = analyze_surface(*s);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.outward);
  EXPECT_NEAR(r.signed_volume, 1.0, 1e-12);
}

// a unit-less file fitted to a length and put on the ground (the editor's import, mesh --fit-length)
TEST(ImportSurface, FitToLengthScalesTheLongestHorizontalExtentAndOnGroundPlacesIt) {
  TempDir dir;
  const std::string path = dir.write("long.obj", test::to_obj(box_surface(Eigen::Vector3d(-1, -0.5, 0), Eigen::Vector3d(1, 0.5, 3))));
  ImportOptions o;
  o.unit_scale = 0.001;  // ignored with fit_length
  o.fit_length = 0.13;
  o.on_ground = true;
  auto s = import_surface(path, o);
  ASSERT_TRUE(s.ok()) << s.error().message;
  const Eigen::RowVector3d lo = s->vertices.colwise().minCoeff(), hi = s->vertices.colwise().maxCoeff();
  EXPECT_NEAR(hi.z() - lo.z(), 0.13, 1e-12) << "z is the longest horizontal axis";
  EXPECT_NEAR(hi.x() - lo.x(), 0.13 * 2 / 3, 1e-12);
  EXPECT_NEAR(lo.y(), 0.0, 1e-12);
  EXPECT_NEAR(hi.y(), 0.13 / 3, 1e-12);
  EXPECT_NEAR(lo.x() + hi.x(), 0.0, 1e-12);
  EXPECT_NEAR(lo.z() + hi.z(), 0.0, 1e-12);
  EXPECT_NEAR(horizontal_extent(*s), 0.13, 1e-12);
  // the placement maps file points and back
  const SurfacePlacement p = place_surface(box_surface(), 2.0, true);
  EXPECT_NEAR((p.invert(p.apply(Eigen::Vector3d(0.3, 0.2, 0.1))) - Eigen::Vector3d(0.3, 0.2, 0.1)).norm(), 0, 1e-15);
  EXPECT_NEAR(p.apply(Eigen::Vector3d(0, 0, 0)).y(), 0.0, 1e-15);
}

TEST(ImportSurface, ObjQuadsWithTexcoordsAndNormalsAreTriangulatedAndWelded) {
  // every corner has its own texture coordinate and normal, which would split vertices
  std::string obj;
  const auto cube = box_surface();
  for (int i = 0; i < 8; ++i)
    obj += "v " + std::to_string(cube.vertices(i, 0)) + " " + std::to_string(cube.vertices(i, 1)) + " " +
           std::to_string(cube.vertices(i, 2)) + "\n";
  for (int i = 0; i < 24; ++i) obj += "vt " + std::to_string(i / 24.0) + " " + std::to_string(1 - i / 24.0) + "\n";
  obj += "vn 0 0 -1\nvn 0 0 1\nvn 0 -1 0\nvn 0 1 0\nvn -1 0 0\nvn 1 0 0\n";
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int q = 0; q < 6; ++q) {
    obj += "f";
    for (int k = 0; k < 4; ++k)
      obj += std::string(" ") + std::to_string(quads[q][k] + 1) + "/" + std::to_string(4 * q + k + 1) + "/" +
             std::to_string(q + 1);
    obj += "\n";
  }
  TempDir dir;
  auto s = import_surface(dir.write("cube_uv.obj", obj));
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->vertices.rows(), 8);
  EXPECT_EQ(s->triangles.rows(), 12);
  const auto r = analyze_surface(*s);
  EXPECT_EQ(r.open_edges, 0);
  EXPECT_TRUE(r.outward);
  EXPECT_NEAR(r.signed_volume, 1.0, 1e-12);
}

TEST(ImportSurface, OffCube) {
  TempDir dir;
  auto s = import_surface(dir.write("cube.off", test::to_off(box_surface())));
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->vertices.rows(), 8);
  EXPECT_EQ(s->triangles.rows(), 12);
  const auto r = analyze_surface(*s);
  EXPECT_TRUE(r.outward);
  EXPECT_NEAR(r.signed_volume, 1.0, 1e-12);
}

TEST(ImportSurface, AsciiStlCubeIsWelded) {
  TempDir dir;
  auto s = import_surface(dir.write("cube.stl", test::to_ascii_stl(box_surface())));
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->vertices.rows(), 8);
  EXPECT_EQ(s->triangles.rows(), 12);
  const auto r = analyze_surface(*s);
  EXPECT_EQ(r.open_edges, 0);
  EXPECT_EQ(r.non_manifold_edges, 0);
  EXPECT_EQ(r.inconsistent_edges, 0);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.outward);
  EXPECT_NEAR(r.signed_volume, 1.0, 1e-12);
}

TEST(ImportSurface, BinaryStlSphereIsWelded) {
  const auto sphere = test::icosphere(2);
  TempDir dir;
  auto s = import_surface(dir.write("sphere.stl", test::to_binary_stl(sphere)));
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->vertices.rows(), sphere.vertices.rows());
  EXPECT_EQ(s->triangles.rows(), sphere.triangles.rows());
  const auto r = analyze_surface(*s);
  EXPECT_EQ(r.open_edges, 0);
  EXPECT_TRUE(r.outward);
  EXPECT_NEAR(r.signed_volume, analyze_surface(sphere).signed_volume, 1e-5);
}

TEST(ImportSurface, MergesAllMeshesOfTheFile) {
  const auto a = box_surface();
  const auto b = box_surface(Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(5, 2, 2));
  std::string obj = "o first\n" + test::to_obj(a) + "o second\n";
  for (int i = 0; i < 8; ++i)
    obj += "v " + std::to_string(b.vertices(i, 0)) + " " + std::to_string(b.vertices(i, 1)) + " " +
           std::to_string(b.vertices(i, 2)) + "\n";
  for (int f = 0; f < 12; ++f)
    obj += "f " + std::to_string(b.triangles(f, 0) + 9) + " " + std::to_string(b.triangles(f, 1) + 9) + " " +
           std::to_string(b.triangles(f, 2) + 9) + "\n";
  TempDir dir;
  auto s = import_surface(dir.write("two.obj", obj));
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->vertices.rows(), 16);
  EXPECT_EQ(s->triangles.rows(), 24);
  const auto r = analyze_surface(*s);
  EXPECT_TRUE(r.outward);
  EXPECT_NEAR(r.signed_volume, 1.0 + 8.0, 1e-12);
  EXPECT_NEAR(r.bbox_max.x(), 5.0, 1e-12);
}

TEST(ImportSurface, UnitScaleConvertsMillimetres) {
  TempDir dir;
  auto cube = box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(10, 20, 30));
  auto s = import_surface(dir.write("cube_mm.obj", test::to_obj(cube)), {.unit_scale = 0.001});
  ASSERT_TRUE(s.ok()) << s.error().message;
  const auto r = analyze_surface(*s);
  EXPECT_NEAR(r.bbox_max.x(), 0.010, 1e-12);
  EXPECT_NEAR(r.bbox_max.y(), 0.020, 1e-12);
  EXPECT_NEAR(r.bbox_max.z(), 0.030, 1e-12);
  EXPECT_NEAR(r.signed_volume, 6e-6, 1e-15);
}

TEST(ImportSurface, UpAxisZBecomesY) {
  TempDir dir;
  // tall in file z
  auto cube = box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 2, 5));
  auto s = import_surface(dir.write("z_up.obj", test::to_obj(cube)), {.up_axis = UpAxis::kZ});
  ASSERT_TRUE(s.ok()) << s.error().message;
  const auto r = analyze_surface(*s);
  EXPECT_NEAR(r.bbox_max.y() - r.bbox_min.y(), 5.0, 1e-12);  // file z is now engine y
  EXPECT_NEAR(r.bbox_min.y(), 0.0, 1e-12);
  EXPECT_NEAR(r.bbox_min.z(), -2.0, 1e-12);  // file +y becomes engine -z
  EXPECT_NEAR(r.bbox_max.z(), 0.0, 1e-12);
  EXPECT_NEAR(r.bbox_max.x(), 1.0, 1e-12);
  EXPECT_TRUE(r.outward);  // a rotation, not a reflection
  EXPECT_NEAR(r.signed_volume, 10.0, 1e-12);
}

TEST(ImportSurface, UpAxisXBecomesY) {
  TempDir dir;
  auto cube = box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(5, 2, 1));
  auto s = import_surface(dir.write("x_up.obj", test::to_obj(cube)), {.up_axis = UpAxis::kX});
  ASSERT_TRUE(s.ok()) << s.error().message;
  const auto r = analyze_surface(*s);
  EXPECT_NEAR(r.bbox_max.y(), 5.0, 1e-12);
  EXPECT_NEAR(r.bbox_min.y(), 0.0, 1e-12);
  EXPECT_NEAR(r.bbox_min.x(), -2.0, 1e-12);
  EXPECT_NEAR(r.bbox_max.z(), 1.0, 1e-12);
  EXPECT_TRUE(r.outward);
  EXPECT_NEAR(r.signed_volume, 10.0, 1e-12);
}

TEST(ImportSurface, MissingFileIsIoError) {
  TempDir dir;
  auto s = import_surface(dir.file("does_not_exist.stl"));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kIo);
  EXPECT_NE(s.error().message.find("does_not_exist.stl"), std::string::npos);
  EXPECT_NE(s.error().message.find("does not exist"), std::string::npos);
}

TEST(ImportSurface, UnreadableFileIsError) {
  TempDir dir;
  const char garbage[] = "\x01\x02\x03 this is not a mesh \xff\xfe";
  auto s = import_surface(dir.write("garbage.xyzzy", std::string(garbage, sizeof garbage - 1)));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidInput);
  EXPECT_NE(s.error().message.find("garbage.xyzzy"), std::string::npos);
}

TEST(ImportSurface, FolderIsIoError) {
  TempDir dir;
  std::filesystem::create_directory(dir.file("folder.obj"));
  auto s = import_surface(dir.file("folder.obj"));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kIo);
}

TEST(ImportSurface, NoTrianglesIsError) {
  TempDir dir;
  auto s = import_surface(dir.write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n"));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidInput);
  EXPECT_NE(s.error().message.find("triangles"), std::string::npos) << s.error().message;
}

TEST(ImportSurface, NanCoordinateIsError) {
  TempDir dir;
  auto s = import_surface(dir.write("nan.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\nnan 0 1\n"
                                               "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("NaN"), std::string::npos) << s.error().message;
}

TEST(ImportSurface, InvalidUnitScaleIsError) {
  TempDir dir;
  auto s = import_surface(dir.write("cube.obj", test::to_obj(box_surface())), {.unit_scale = -1.0});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidInput);
}

}  // namespace
}  // namespace sinew
