// I) Designs nobody tuned (sinew_bench --only designs [--designs-out DIR]): robots built
// the way a new user builds one, none of them the shipped robots, each optimized from the
// default start exactly as `sinew --headless optimize ROBOT.json --gait walk` does
// (discovery, then Gauss-Newton, 2 threads, the gait's default settings):
//   quadruped-2: the editor GUI test's animal (tests/ui/quadruped_mesh.hpp) fitted to 12 cm,
//                meshed within 400 nodes, a cable down the front of each left leg (the GUI
//                test's clicks), a motor each;
//   quadruped-4: the same animal with a cable down the front of every leg, four motors;
//   table-4:     a voxel slab on four legs (12 x 6 x 5 cm), a cable down the front of each leg.
// The robot files are written to DIR (default /tmp/sinew_designs), so each can be rerun
// with the command line.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../tests/ui/quadruped_mesh.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/primitives.hpp"
#include "mesh/surface_query.hpp"
#include "spec/motor_defaults.hpp"
#include "spec/robot_spec.hpp"

namespace sinew::bench {

bool time_to_gait(const std::string& path, const char* label, double paper_speed, int threads);

namespace {
namespace fs = std::filesystem;

CablePoint bind_point(const TetMesh& mesh, const RowMatrixX3i& surface, const Eigen::Vector3d& p) {
  const SurfacePoint s = closest_surface_point(mesh.nodes, surface, p);
  CablePoint c;
  c.triangle = s.triangle;
  c.barycentric = s.barycentric;
  return c;
}

// the robot file (and its mesh beside it) for a body with cables along the given polylines
bool write_design(const fs::path& dir, const std::string& name, const TetMesh& tets,
                  const std::vector<std::vector<Eigen::Vector3d>>& cables) {
  const fs::path mesh_path = dir / (name + ".mesh");
  if (Status s = write_medit(mesh_path.string(), tets); !s) {
    std::printf("  %s: %s\n", name.c_str(), s.error().message.c_str());
    return false;
  }
  RobotSpec spec;
  spec.name = name;
  spec.description = "a test design for gait discovery (sinew_bench --only designs)";
  spec.body.tet_mesh_path = mesh_path.filename().string();
  const RowMatrixX3i surface = boundary_triangles(tets);
  for (size_t c = 0; c < cables.size(); ++c) {
    CableSpec cs;
    cs.name = std::string("cable").append(std::to_string(c));  // not "cable" + ...: GCC 12 warns (-Wrestrict, a false positive)
    for (const Eigen::Vector3d& p : cables[c]) cs.points.push_back(bind_point(tets, surface, p));
    spec.cables.push_back(cs);
    MotorSpec m;
    m.name = std::string("m").append(std::to_string(c));
    m.cables = {static_cast<int>(c)};
    double L = 0;  // as the editor's New motor does: bounds from the cable's length
    for (size_t i = 1; i < cables[c].size(); ++i) L += (cables[c][i] - cables[c][i - 1]).norm();
    const ContractionBounds b = contraction_bounds_for_cable(L);
    m.min_contraction = b.min;
    m.max_contraction = b.max;
    spec.motors.push_back(m);
  }
  GaitSpec walk;  // the editor's defaults
  walk.name = "walk";
  spec.gaits["walk"] = walk;
  const fs::path robot = dir / (name + ".json");
  if (Status s = save_robot(robot.string(), spec); !s) {
    std::printf("  %s: %s\n", name.c_str(), s.error().message.c_str());
    return false;
  }
  std::printf("  wrote %s: %d nodes, %zu cables\n", robot.string().c_str(), static_cast<int>(tets.nodes.rows()),
              cables.size());
  return true;
}

// the GUI test's animal; legs: 0 front left, 1 hind left, 2 front right, 3 hind right
bool write_quadruped(const fs::path& dir, const std::string& name, const std::vector<int>& legs) {
  const fs::path obj = dir / "quadruped.obj";
  std::ofstream(obj) << test::quadruped_obj(0.03);
  auto file_surface = import_surface(obj.string());
  if (!file_surface) {
    std::printf("  %s: %s\n", name.c_str(), file_surface.error().message.c_str());
    return false;
  }
  const SurfacePlacement place = place_surface(*file_surface, fit_scale(*file_surface, 0.12), true);
  TetrahedralizeOptions topt;
  topt.max_nodes = 400;
  auto tets = tetrahedralize(placed(*file_surface, place), topt);
  if (!tets) {
    std::printf("  %s: %s\n", name.c_str(), tets.error().message.c_str());
    return false;
  }
  std::vector<std::vector<Eigen::Vector3d>> cables;
  for (int leg : legs) {
    const double sx = leg % 2 == 0 ? 1.0 : -1.0, sz = leg < 2 ? 1.0 : -1.0;
    const Eigen::Vector3d hip(0.25 * sx, 0.42, 0.105 * sz), foot(0.25 * sx + 0.03, 0.09, 0.115 * sz);
    const Eigen::Vector3d out = Eigen::Vector3d(0.5, 0, 0.866 * sz) * 0.075;  // the front of its outer side
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 3; ++i) pts.push_back(place.apply(hip + (0.35 + 0.25 * i) * (foot - hip) + out));
    cables.push_back(pts);
  }
  return write_design(dir, name, *tets, cables);
}

// a slab on four legs from 1 cm voxels: 12 x 2 x 6 cells of body on legs 2 x 3 x 2 cells
bool write_table(const fs::path& dir, const std::string& name) {
  VoxelShape v;
  v.nx = 12, v.ny = 5, v.nz = 6;
  v.cell = 0.01;
  v.filled.assign(v.nx * v.ny * v.nz, 0);
  for (int i = 0; i < v.nx; ++i)
    for (int k = 0; k < v.nz; ++k)
      for (int j = 3; j < 5; ++j) v.set(i, j, k);
  for (int i0 : {0, 10})
    for (int k0 : {0, 4})
      for (int i = i0; i < i0 + 2; ++i)
        for (int k = k0; k < k0 + 2; ++k)
          for (int j = 0; j < 3; ++j) v.set(i, j, k);
  TetrahedralizeOptions topt;
  topt.max_nodes = 500;
  auto tets = tetrahedralize(voxel_surface(v), topt);
  if (!tets) {
    std::printf("  %s: %s\n", name.c_str(), tets.error().message.c_str());
    return false;
  }
  std::vector<std::vector<Eigen::Vector3d>> cables;
  for (int i0 : {0, 10})
    for (int k0 : {0, 4}) {
      const double x = (i0 + 2) * v.cell, z = (k0 + 1) * v.cell;  // the leg's front face, its middle
      cables.push_back({{x, 0.029, z}, {x, 0.017, z}, {x, 0.004, z}});
    }
  return write_design(dir, name, *tets, cables);
}

}  // namespace

bool write_test_designs(const std::string& out) {
  fs::create_directories(out);
  bool ok = write_quadruped(out, "quadruped-2", {0, 1});
  ok = write_quadruped(out, "quadruped-4", {0, 1, 2, 3}) && ok;
  ok = write_table(out, "table-4") && ok;
  return ok;
}

bool run_designs_bench(const std::string& out, bool files_only) {
  std::printf("\nI) designs nobody tuned, from the default start (discovery + Gauss-Newton, 2 threads), in %s\n",
              out.c_str());
  if (!write_test_designs(out)) return false;
  if (files_only) return true;
  bool ok = true;
  for (const char* name : {"quadruped-2", "quadruped-4", "table-4"})
    ok = time_to_gait((fs::path(out) / (std::string(name) + ".json")).string(), name, 6.0, 2) && ok;
  return ok;
}

}  // namespace sinew::bench
