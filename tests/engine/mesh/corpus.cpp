// Debian's assimp-testmodels corpus (its invalid/ folder included) through import,
// analysis and tetrahedralization: every file is either a valid tet mesh or a typed
// error with a message; nothing crashes or hangs the test process.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "mesh/mesh_io.hpp"
#include "test_meshes.hpp"
#include "../test_speed.hpp"

namespace sinew {
namespace {

namespace fs = std::filesystem;

constexpr const char* kCorpus = "/usr/share/assimp/models";

std::vector<fs::path> corpus_files() {
  std::vector<fs::path> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(kCorpus, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_regular_file()) continue;
    std::string ext = it->path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".obj" || ext == ".stl" || ext == ".ply" || ext == ".off") files.push_back(it->path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// a short reason class for the summary table: the stage and the first words after the file name
std::string reason_class(const std::string& stage, const std::string& message) {
  std::string m = message;
  const size_t colon = m.find("': ");
  if (colon != std::string::npos) m = m.substr(colon + 3);
  const size_t tg = m.find(" failed: ");
  if (tg != std::string::npos) m = m.substr(tg + 9);
  if (m.rfind("tetrahedralize: ", 0) == 0) m = m.substr(16);
  // numbers and details out, so equal reasons group together
  std::string c;
  for (size_t i = 0; i < m.size() && m[i] != '(' && m[i] != ';' && m[i] != ':'; ++i) {
    if (std::isdigit(static_cast<unsigned char>(m[i]))) {
      if (c.empty() || c.back() != 'N') c += 'N';
    } else {
      c += m[i];
    }
  }
  while (!c.empty() && c.back() == ' ') c.pop_back();
  if (c.size() > 64) c = c.substr(0, 64) + "...";
  return stage + ": " + c;
}

TEST(Corpus, AssimpTestModelsMeshOrFailWithAMessage) {
  ASSERT_TRUE(fs::is_directory(kCorpus))
      << kCorpus << " is missing: the corpus comes from Debian's assimp-testmodels package; run scripts/setup.sh";
  const auto files = corpus_files();
  ASSERT_GE(files.size(), 40u) << "assimp-testmodels looks incomplete; reinstall it (scripts/setup.sh)";

  ImportOptions import;
  import.time_limit_s = 10;
  import.max_faces = 20000;  // CI time: larger scans are refused with the face-count message
  TetrahedralizeOptions tet;
  tet.time_limit_s = 10;
  tet.max_faces = 20000;

  int meshed = 0, repaired_files = 0;
  std::map<std::string, int> refused;
  const auto start = std::chrono::steady_clock::now();
  std::printf("%-52s %8s %8s  %s\n", "file", "faces", "tets", "outcome");
  for (const auto& file : files) {
    const std::string name = fs::relative(file, kCorpus).string();
    const auto t0 = std::chrono::steady_clock::now();
    std::string outcome;
    int faces = -1, tets = -1;
    auto surface = import_surface(file.string(), import);
    if (!surface) {
      EXPECT_FALSE(surface.error().message.empty()) << name;
      EXPECT_NE(surface.error().code, ErrorCode::kInternal) << name << ": " << surface.error().message;
      outcome = reason_class("import", surface.error().message);
      ++refused[outcome];
    } else {
      faces = static_cast<int>(surface->triangles.rows());
      const SurfaceReport report = analyze_surface(*surface);
      EXPECT_EQ(report.triangles, faces);
      // the safe repairs first, as the editor offers them
      RepairReport repair;
      const SurfaceMesh repaired = repair_surface(*surface, {}, &repair);
      if (repair.changed()) ++repaired_files;
      auto mesh = tetrahedralize(repaired, tet);
      if (!mesh) {
        EXPECT_FALSE(mesh.error().message.empty()) << name;
        EXPECT_NE(mesh.error().code, ErrorCode::kInternal) << name << ": " << mesh.error().message;
        outcome = reason_class("mesh", mesh.error().message);
        ++refused[outcome];
      } else {
        tets = static_cast<int>(mesh->tets.rows());
        const TetQuality q = analyze_tets(*mesh);
        EXPECT_EQ(q.inverted_or_flat, 0) << name;
        EXPECT_GT(q.min_volume, 0.0) << name;
        for (Eigen::Index t = 0; t < mesh->tets.rows(); ++t) ASSERT_GT(test::tet_volume(*mesh, t), 0.0) << name;
        outcome = "meshed";
        ++meshed;
      }
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%-52s %8d %8d  %s (%.2f s)\n", name.c_str(), faces, tets, outcome.c_str(), s);
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  int refused_total = 0;
  for (const auto& [r, n] : refused) refused_total += n;
  std::printf("\ncorpus: %zu files tried, %d meshed, %d refused, 0 crashes, 0 hangs, %.1f s (%d repaired first)\n",
              files.size(), meshed, refused_total, total, repaired_files);
  for (const auto& [r, n] : refused) std::printf("  %3d  %s\n", n, r.c_str());
  EXPECT_EQ(meshed + refused_total, static_cast<int>(files.size()));
  EXPECT_GT(meshed, 5);  // the cubes and boxes at least
}

// a large surface written to a file: refused quickly by the face cap, with what to do
TEST(HugeInput, LargeFileIsRefusedQuicklyWithWhatToDo) {
  test::TempDir dir;
  const auto sphere = test::icosphere(7);  // 327,680 triangles
  const std::string path = dir.write("big.stl", test::to_binary_stl(sphere));
  const auto t0 = std::chrono::steady_clock::now();
  auto s = import_surface(path);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidInput);
  EXPECT_NE(s.error().message.find("327680 faces, more than the limit of 200000"), std::string::npos)
      << s.error().message;
  EXPECT_NE(s.error().message.find("decimate"), std::string::npos);
  EXPECT_LT(seconds, 10.0 * testing::slowness());
  std::printf("refused a %d-face binary STL in %.2f s\n", static_cast<int>(sphere.triangles.rows()), seconds);

  // tetrahedralize refuses before any work too
  const auto t1 = std::chrono::steady_clock::now();
  auto m = tetrahedralize(sphere);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message.find("more than the limit of 200000"), std::string::npos) << m.error().message;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 0.1);

  // the file-size cap refuses before reading
  ImportOptions small;
  small.max_file_bytes = 1 << 20;
  auto f = import_surface(path, small);
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.error().message.find("MB, more than the limit of 1 MB"), std::string::npos) << f.error().message;
}

TEST(HugeInput, RaisingTheLimitImportsIt) {
  test::TempDir dir;
  const auto sphere = test::icosphere(5);  // 20,480 triangles
  const std::string path = dir.write("mid.stl", test::to_binary_stl(sphere));
  ImportOptions tight;
  tight.max_faces = 10000;
  ASSERT_FALSE(import_surface(path, tight).ok());
  tight.max_faces = 30000;
  auto s = import_surface(path, tight);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->triangles.rows(), sphere.triangles.rows());
}

TEST(HugeInput, ImportCanBeCancelled) {
  test::TempDir dir;
  const std::string path = dir.write("big.obj", test::to_obj(test::icosphere(6)));
  std::atomic<bool> cancel{true};  // cancelled before it starts: returns at the first poll
  ImportOptions o;
  o.cancel = &cancel;
  auto s = import_surface(path, o);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kCancelled);
}

}  // namespace
}  // namespace sinew
