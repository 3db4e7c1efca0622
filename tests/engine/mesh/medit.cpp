#include <gtest/gtest.h>

#include "mesh/mesh_io.hpp"
#include "test_meshes.hpp"

namespace sinew {
namespace {

using test::TempDir;

void expect_error_at_line(const Result<TetMesh>& r, int line, const std::string& words) {
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput);
  EXPECT_NE(r.error().message.find("line " + std::to_string(line) + ":"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find(words), std::string::npos) << r.error().message;
}

TEST(Medit, RoundTripIsExact) {
  auto m = tetrahedralize(test::icosphere(1, 0.0123));
  ASSERT_TRUE(m.ok()) << m.error().message;
  m->nodes(0, 0) += 1e-17;  // a value that needs all digits
  TempDir dir;
  const std::string path = dir.file("sphere.mesh");
  auto w = write_medit(path, *m);
  ASSERT_TRUE(w.ok()) << w.error().message;
  const std::string text = test::read_text(path);
  EXPECT_EQ(text.rfind("MeshVersionFormatted 1\n", 0), 0u);
  EXPECT_NE(text.find("Dimension 3"), std::string::npos);
  EXPECT_NE(text.find("Tetrahedra\n" + std::to_string(m->tets.rows()) + "\n"), std::string::npos);
  auto r = read_medit(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->nodes, m->nodes);
  EXPECT_EQ(r->tets, m->tets);
}

TEST(Medit, WritesOneBasedIndices) {
  TempDir dir;
  const std::string path = dir.file("tet.mesh");
  ASSERT_TRUE(write_medit(path, test::corner_tet()).ok());
  EXPECT_NE(test::read_text(path).find("Tetrahedra\n1\n1 2 3 4 0\n"), std::string::npos) << test::read_text(path);
}

TEST(Medit, ReadsForeignLayoutAndSkipsUnknownSections) {
  TempDir dir;
  const std::string path = dir.write("foreign.mesh",
                                     "# written by another tool\n"
                                     "MeshVersionFormatted 2\n"
                                     "Dimension\n3\n"
                                     "Vertices 5\n"
                                     "0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1   # a comment\n1e0 1.0 +1 7\n"
                                     "Edges\n1\n1 2 0\n"
                                     "Triangles\n2\n1 2 3 0\n2 3 4 0\n"
                                     "Tetrahedra 2\n"
                                     "1 2 3 4 1\n"
                                     "2 3 5 4 2\n"
                                     "Corners\n2\n1\n2\n"
                                     "End\n");
  auto r = read_medit(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->nodes.rows(), 5);
  ASSERT_EQ(r->tets.rows(), 2);
  EXPECT_EQ(r->nodes.row(4), Eigen::RowVector3d(1, 1, 1));
  EXPECT_EQ(r->tets.row(0), Eigen::RowVector4i(0, 1, 2, 3));
  // the second tet was negative and is stored with two nodes swapped
  EXPECT_EQ(r->tets.row(1), Eigen::RowVector4i(1, 2, 3, 4));
  EXPECT_GT(test::tet_volume(*r, 1), 0.0);
}

TEST(Medit, MissingFileIsIoError) {
  TempDir dir;
  auto r = read_medit(dir.file("nothing.mesh"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kIo);
  EXPECT_NE(r.error().message.find("nothing.mesh"), std::string::npos);
}

const char* kHeader = "MeshVersionFormatted 1\nDimension 3\n";  // lines 1-2

TEST(Medit, MalformedCoordinateReportsLine) {
  TempDir dir;
  auto r = read_medit(dir.write("bad.mesh", std::string(kHeader) +
                                               "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1x 0 0\n0 0 1 0\n"
                                               "Tetrahedra\n1\n1 2 3 4 0\nEnd\n"));
  expect_error_at_line(r, 7, "'1x'");
}

TEST(Medit, NanCoordinateRejected) {
  TempDir dir;
  auto r = read_medit(dir.write("nan.mesh", std::string(kHeader) +
                                               "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 nan 0\n"
                                               "Tetrahedra\n1\n1 2 3 4 0\nEnd\n"));
  expect_error_at_line(r, 8, "not a finite number");
}

TEST(Medit, IndexOutOfRangeReportsLine) {
  TempDir dir;
  auto r = read_medit(dir.write("range.mesh", std::string(kHeader) +
                                                 "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n"
                                                 "Tetrahedra\n2\n1 2 3 4 0\n1 2 3 5 0\nEnd\n"));
  expect_error_at_line(r, 12, "refers to vertex 5");
  auto zero = read_medit(dir.write("zero.mesh", std::string(kHeader) +
                                                   "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n"
                                                   "Tetrahedra\n1\n0 1 2 3 0\nEnd\n"));
  expect_error_at_line(zero, 11, "indices start at 1");
}

TEST(Medit, TruncatedFileReportsEnd) {
  TempDir dir;
  auto r = read_medit(dir.write("short.mesh", std::string(kHeader) +
                                                 "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n"
                                                 "Tetrahedra\n2\n1 2 3 4 0\n1 2\n"));
  expect_error_at_line(r, 12, "truncated");
}

TEST(Medit, WrongDimensionRejected) {
  TempDir dir;
  auto r = read_medit(dir.write("2d.mesh", "MeshVersionFormatted 1\nDimension 2\nVertices\n0\nEnd\n"));
  expect_error_at_line(r, 2, "Dimension 2");
}

TEST(Medit, GarbageIsRejected) {
  TempDir dir;
  auto r = read_medit(dir.write("garbage.mesh", "solid cube\n  facet normal 0 0 1\n"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput);
  auto numbers = read_medit(dir.write("numbers.mesh", "1 2 3\n"));
  expect_error_at_line(numbers, 1, "expected a section keyword");
}

TEST(Medit, SurfaceOnlyFileRejected) {
  TempDir dir;
  auto r = read_medit(dir.write("surface.mesh", std::string(kHeader) +
                                                   "Vertices\n3\n0 0 0 0\n1 0 0 0\n0 1 0 0\n"
                                                   "Triangles\n1\n1 2 3 0\nEnd\n"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("no tetrahedra"), std::string::npos) << r.error().message;
}

TEST(Medit, WriteRejectsBadIndex) {
  auto m = test::corner_tet();
  m.tets(0, 3) = 4;
  TempDir dir;
  auto w = write_medit(dir.file("bad.mesh"), m);
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().code, ErrorCode::kInvalidInput);
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.mesh")));
}

TEST(Medit, WriteToMissingFolderIsIoError) {
  TempDir dir;
  auto w = write_medit(dir.file("no/such/folder/tet.mesh"), test::corner_tet());
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().code, ErrorCode::kIo);
}

}  // namespace
}  // namespace sinew
