#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "mesh/mesh_io.hpp"
#include "test_meshes.hpp"

namespace sinew {
namespace {

using test::TempDir;

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

// the whitespace-separated values inside the DataArray whose opening tag contains `tag`
std::vector<std::string> array_values(const std::string& text, const std::string& tag) {
  const size_t open = text.find(tag);
  if (open == std::string::npos) return {};
  const size_t start = text.find('>', open) + 1;
  const size_t end = text.find("</DataArray>", start);
  std::vector<std::string> values;
  std::istringstream in(text.substr(start, end - start));
  for (std::string v; in >> v;) values.push_back(v);
  return values;
}

TEST(WriteVtu, WritesCountsTypesAndFields) {
  auto m = tetrahedralize(test::box_surface(), {.max_volume = 0.05});
  ASSERT_TRUE(m.ok()) << m.error().message;
  const auto n = m->nodes.rows(), t = m->tets.rows();
  RowMatrixX3d displacement = 2.0 * m->nodes;
  TempDir dir;
  const std::string path = dir.file("cube.vtu");
  auto w = write_vtu(path, *m, {{"displacement", displacement}, {"velocity & more", RowMatrixX3d::Zero(n, 3)}});
  ASSERT_TRUE(w.ok()) << w.error().message;
  const std::string text = test::read_text(path);
  EXPECT_NE(text.find("<VTKFile type=\"UnstructuredGrid\""), std::string::npos);
  EXPECT_NE(text.find("NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfCells=\"" + std::to_string(t) + "\""),
            std::string::npos);
  EXPECT_EQ(array_values(text, "Name=\"connectivity\"").size(), static_cast<size_t>(4 * t));
  const auto offsets = array_values(text, "Name=\"offsets\"");
  ASSERT_EQ(offsets.size(), static_cast<size_t>(t));
  EXPECT_EQ(offsets.back(), std::to_string(4 * t));
  const auto types = array_values(text, "Name=\"types\"");
  ASSERT_EQ(types.size(), static_cast<size_t>(t));
  for (const auto& v : types) EXPECT_EQ(v, "10");
  const auto d = array_values(text, "Name=\"displacement\"");
  ASSERT_EQ(d.size(), static_cast<size_t>(3 * n));
  EXPECT_DOUBLE_EQ(std::stod(d[3]), displacement(1, 0));
  EXPECT_EQ(array_values(text, "Name=\"velocity &amp; more\"").size(), static_cast<size_t>(3 * n));
  EXPECT_EQ(count(text, "NumberOfComponents=\"3\""), 3);
  EXPECT_EQ(count(text, "<DataArray"), count(text, "</DataArray>"));
  EXPECT_NE(text.find("</VTKFile>"), std::string::npos);
}

TEST(WriteVtu, NoFieldsHasNoPointData) {
  TempDir dir;
  const std::string path = dir.file("tet.vtu");
  ASSERT_TRUE(write_vtu(path, test::corner_tet()).ok());
  const std::string text = test::read_text(path);
  EXPECT_EQ(text.find("PointData"), std::string::npos);
  EXPECT_EQ(array_values(text, "Name=\"connectivity\""), (std::vector<std::string>{"0", "1", "2", "3"}));
}

TEST(WriteVtu, FieldSizeMismatchIsError) {
  TempDir dir;
  auto w = write_vtu(dir.file("bad.vtu"), test::corner_tet(), {{"force", RowMatrixX3d::Zero(3, 3)}});
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().code, ErrorCode::kInvalidInput);
  EXPECT_NE(w.error().message.find("force"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.vtu")));
}

TEST(WriteVtu, MissingFolderIsIoError) {
  TempDir dir;
  auto w = write_vtu(dir.file("missing/tet.vtu"), test::corner_tet());
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().code, ErrorCode::kIo);
}

}  // namespace
}  // namespace sinew
