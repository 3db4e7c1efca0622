// Mesh files with NaN, infinite or huge coordinates and lying counts: refused with the
// place named, or (where the format cannot say NaN) imported finite; never a crash.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <limits>

#include "mesh/mesh_io.hpp"
#include "test_meshes.hpp"
#include "../test_speed.hpp"

namespace sinew {
namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(HostileMeshFiles, ObjWithNonFiniteOrHugeCoordinates) {
  test::TempDir dir;
  for (const char* v : {"nan", "NaN", "inf", "-inf", "1e999", "1e300", "3e7"}) {
    std::string obj = test::to_obj(test::box_surface());
    obj.replace(obj.find("v ") + 2, 8, std::string(v) + " ");
    auto s = import_surface(dir.write("bad.obj", obj));
    if (s.ok()) {
      // assimp reads some spellings as 0: then the mesh must at least be finite and in range
      EXPECT_TRUE(s->vertices.allFinite()) << v;
      EXPECT_LE(s->vertices.cwiseAbs().maxCoeff(), 1e6) << v;
    } else {
      EXPECT_EQ(s.error().code, ErrorCode::kInvalidInput) << v;
      EXPECT_TRUE(contains(s.error().message, "vertex")) << v << ": " << s.error().message;
    }
  }
}

TEST(HostileMeshFiles, BinaryStlWithNanOrHugeFloatsIsRefused) {
  test::TempDir dir;
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 3e30f}) {
    std::string stl = test::to_binary_stl(test::box_surface());
    std::memcpy(&stl[84 + 12 + 4], &bad, 4);  // the y of the first corner of the first facet
    auto s = import_surface(dir.write("bad.stl", stl));
    ASSERT_FALSE(s.ok()) << bad;
    EXPECT_TRUE(contains(s.error().message, "vertex")) << s.error().message;
  }
  // the unit scale can push a sane file out of range too
  ImportOptions km;
  km.unit_scale = 1e9;
  auto s = import_surface(dir.write("box.stl", test::to_binary_stl(test::box_surface())), km);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "beyond the limit of 1e6 m")) << s.error().message;
}

TEST(HostileMeshFiles, BinaryStlWithALyingFacetCountIsRefused) {
  test::TempDir dir;
  std::string stl = test::to_binary_stl(test::box_surface());
  const uint32_t lie = 0xfffffff0u;
  std::memcpy(&stl[80], &lie, 4);
  const auto t0 = std::chrono::steady_clock::now();
  auto s = import_surface(dir.write("lie.stl", stl));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  EXPECT_FALSE(s.ok());
}

TEST(HostileMeshFiles, MeditWithHugeOrNonFiniteCoordinatesNamesTheLine) {
  const std::string head = "MeshVersionFormatted 1\nDimension 3\nVertices\n4\n";
  const std::string tail = "1 0 0 0\n0 1 0 0\n0 0 1 0\nTetrahedra\n1\n1 2 3 4 0\nEnd\n";
  for (const char* v : {"nan", "inf", "1e999", "1e300", "-2e6"}) {
    auto m = parse_medit(head + std::string(v) + " 0 0 0\n" + tail, "body.mesh");
    ASSERT_FALSE(m.ok()) << v;
    EXPECT_TRUE(contains(m.error().message, "body.mesh', line 5")) << v << ": " << m.error().message;
  }
  EXPECT_TRUE(parse_medit(head + "0 0 0 0\n" + tail, "body.mesh").ok());
}

TEST(HostileMeshFiles, MeditWithALyingCountDoesNotAllocateForIt) {
  // a 60-byte file claiming 100 million vertices and a billion tets
  const auto t0 = std::chrono::steady_clock::now();
  auto a = parse_medit("MeshVersionFormatted 1\nDimension 3\nVertices\n100000000\n0 0 0 0\n", "lie.mesh");
  auto b = parse_medit("MeshVersionFormatted 1\nDimension 3\nVertices\n1\n0 0 0 0\nTetrahedra\n1000000000\n1 1 1 1 0\n",
                       "lie.mesh");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  ASSERT_FALSE(a.ok());
  ASSERT_FALSE(b.ok());
  EXPECT_TRUE(contains(a.error().message, "truncated")) << a.error().message;
  EXPECT_TRUE(contains(b.error().message, "truncated")) << b.error().message;
}

}  // namespace
}  // namespace sinew

namespace sinew {
namespace {

// found by fuzz_mesh_import: a face that repeats a vertex ("3 5 5 7") makes assimp 5.2.5
// abort in TriangulateProcess (ai_assert numOut != mNumFaces); the import turns that
// into an error (its assert handler throws; the child process would catch the abort)
TEST(HostileMeshFiles, AssimpAbortOnARepeatedFaceIndexIsAnError) {
  test::TempDir dir;
  const std::string off =
      "OFF\n8 12 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n3 0 3 1\n3 5 5 7\n3 4 7 6\n3 0 1 5\n"
      "3 0 5 4\n3 2 6 7\n3 2 7 3\n3 0 4 6\n3 0 6 2\n3 1 3 7\n3 1 7 5\n";
  auto s = import_surface(dir.write("repeated.off", off));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidInput);
  EXPECT_TRUE(contains(s.error().message, "assimp's internal check 'numOut != pMesh->mNumFaces' failed"))
      << s.error().message;
  // in this process too, not only in the guarded child
  ImportOptions in_process;
  in_process.isolate = false;
  auto again = import_surface(dir.file("repeated.off"), in_process);
  ASSERT_FALSE(again.ok());
  EXPECT_TRUE(contains(again.error().message, "internal check")) << again.error().message;
  // and the next import works
  auto good = import_surface(dir.write("box.off", test::to_off(test::box_surface())));
  ASSERT_TRUE(good.ok()) << good.error().message;
  EXPECT_EQ(good->triangles.rows(), 12);
}

}  // namespace
}  // namespace sinew

namespace sinew {
namespace {

// headers that announce more than the caps are refused before assimp allocates for them
TEST(HostileMeshFiles, LyingHeadersAreRefusedBeforeParsing) {
  test::TempDir dir;
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 900000000\nproperty list uchar int vertex_indices\n"
                          "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string off = "# comment\nOFF\n353535235358 6 0\n0 0 0\n";
  const auto t0 = std::chrono::steady_clock::now();
  auto a = import_surface(dir.write("lie.ply", ply));
  auto b = import_surface(dir.write("lie.off", off));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0 * testing::slowness());
  ASSERT_FALSE(a.ok());
  ASSERT_FALSE(b.ok());
  EXPECT_TRUE(contains(a.error().message, "900000000 faces, more than the limit")) << a.error().message;
  EXPECT_TRUE(contains(b.error().message, "announces 353535235358 vertices")) << b.error().message;
  // the same from memory
  auto c = import_surface_from_memory(ply.data(), ply.size(), "ply");
  ASSERT_FALSE(c.ok());
  EXPECT_TRUE(contains(c.error().message, "more than the limit")) << c.error().message;
}

}  // namespace
}  // namespace sinew

namespace sinew {
namespace {

// found by fuzz_mesh_import: a 422-byte binary PLY on which assimp 5.2.5 segfaults
// (libassimp.so.5+0x208342); the import in a child process makes it an error
TEST(HostileMeshFiles, AssimpSegfaultOnABinaryPlyIsAnError) {
  static const char kBytes[] =
      "\x70\x6c\x79\x0a\x66\x6f\x72\x6d\x61\x74\x20\x62\x69\x6e\x61\x72\x79\x5f\x6c\x69\x74\x74\x6c\x65"
      "\x5f\x65\x6e\x64\x69\x61\x6e\x20\x31\x2e\x30\x0a\x65\x6c\x65\x6d\x65\x6e\x74\x20\x76\x65\x72\x74"
      "\x65\x78\x20\x38\x0a\x70\x72\x6f\x70\x65\x72\x74\x79\x20\x66\x6c\x6f\x61\x74\x20\x78\x0a\x70\x72"
      "\x6f\x70\x65\x72\x74\x79\x20\x66\x6c\x6f\x61\x74\x20\x79\x0a\x70\x72\x6f\x70\x65\x72\x74\x79\x20"
      "\x66\x6c\x6f\x61\x74\x20\x7a\x0a\x65\x6c\x65\x6d\x65\x6e\x74\x20\x66\x61\x63\x65\x20\x31\x32\x0a"
      "\x70\x72\x6f\x70\x65\x72\x74\x79\x20\x6c\x69\x73\x74\x20\x75\x63\x68\x61\x72\x20\x69\x6e\x74\x20"
      "\x76\x65\x72\x74\x65\x78\x5f\x69\x6e\x64\x69\x63\x65\x73\x0a\x65\x6e\x64\x5f\x68\x65\x61\x64\x65"
      "\x72\x0a\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x3f\x00\x00\x00\x00\x00\x00"
      "\x00\x00\x00\x00\x00\x00\x00\x00\x80\x3f\x00\x00\x00\x00\x00\x00\x80\x3f\x00\x00\x80\x3f\x00\x00"
      "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x3f\x00\x00\x80\x3f\x00\x00\x00\x00\x00\x00"
      "\x80\x3f\x00\x00\x00\x00\x00\x00\x80\x3f\x00\x00\x80\x3f\x00\x00\x00\x00\x00\x00\x80\x3f\x00\x00"
      "\x00\x00\x00\x00\x80\x3f\x00\x00\x80\x3f\x00\x00\x80\x3f\x00\x00\x80\x3f\x00\x00\x80\x3f\x03\x00"
      "\x00\x00\x00\x02\x00\x00\x00\x03\x00\x00\x00\x03\x00\x00\x00\x00\x03\x00\x00\x00\x01\x00\x00\x00"
      "\x03\x04\x00\x00\x00\x05\x00\x00\x00\x07\x00\x00\x00\x03\x04\x00\x00\x00\x07\x00\x00\x00\x06\x00"
      "\x00\x00\x03\x00\x00\x00\x00\x01\x00\x00\x00\x05\x00\x06\x00\x00\x00\x07\x00\x00\x00\x03\x02\x00"
      "\x00\x00\x07\x00\x00\x00\x03\x00\x00\x00\x03\x00\x00\x00\x00\x04\x00\x00\x00\x06\x00\x00\x00\x03"
      "\x00\x00\x00\x00\x06\x00\x00\x00\x02\x00\x00\x00\x03\x01\x00\x00\x00\x03\x00\x00\x00\x07\x00\x00"
      "\x00\x03\x01\x00\x00\x00\x07\x00\x00\x00\x05\x00\x00\x00";
  test::TempDir dir;
  const std::string path = dir.write("segv.ply", std::string(kBytes, sizeof kBytes - 1));
  auto s = import_surface(path);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidInput);
  EXPECT_TRUE(contains(s.error().message, "the assimp importer crashed (signal")) << s.error().message;
  auto good = import_surface(dir.write("box.off", test::to_off(test::box_surface())));
  ASSERT_TRUE(good.ok()) << good.error().message;
}

}  // namespace
}  // namespace sinew
