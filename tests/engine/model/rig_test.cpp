// Suggested cables (model/rig.hpp) on designs nobody tuned: voxel bodies generated here (a
// table, a long and a short quadruped, a hexapod with thin legs, a biped on wide feet, a
// four- and a five-armed starfish, an inchworm) and the shipped Puppy and Tripod. Each is rigged, and
// the feet, legs, cables (on the surface, from high to low on their leg), motor ranges and
// mirror partners are checked; the rigged Puppy settles and walks a little.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include <Eigen/LU>

#include "../../ui/quadruped_mesh.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/primitives.hpp"
#include "mesh/surface_query.hpp"
#include "model/compile.hpp"
#include "model/rig.hpp"
#include "sim/rollout.hpp"
#include "spec/motor_defaults.hpp"
#include "../test_speed.hpp"

namespace sinew {
namespace {

// a box of cells [i0, i1) x [j0, j1) x [k0, k1)
struct Block {
  int i0, i1, j0, j1, k0, k1;
};

VoxelShape voxels(const std::vector<Block>& blocks, double cell) {
  VoxelShape v;
  v.cell = cell;
  for (const Block& b : blocks) {
    v.nx = std::max(v.nx, b.i1);
    v.ny = std::max(v.ny, b.j1);
    v.nz = std::max(v.nz, b.k1);
  }
  v.filled.assign(static_cast<size_t>(v.nx) * v.ny * v.nz, 0);
  for (const Block& b : blocks)
    for (int i = b.i0; i < b.i1; ++i)
      for (int j = b.j0; j < b.j1; ++j)
        for (int k = b.k0; k < b.k1; ++k) v.set(i, j, k);
  return v;
}

// the tet mesh of a union of blocks of `cell` metres: each cell split into the 6 tets
// around its main diagonal (conforming across cells), so the body is exactly its cells
TetMesh voxel_tets(const VoxelShape& v) {
  const double cell = v.cell;
  auto grid = [&](int i, int j, int k) { return i + (v.nx + 1) * (j + (v.ny + 1) * k); };
  std::vector<int> index((v.nx + 1) * (v.ny + 1) * (v.nz + 1), -1);
  std::vector<Eigen::Vector3d> nodes;
  std::vector<Eigen::Vector4i> tets;
  auto node = [&](int i, int j, int k) {
    int& n = index[grid(i, j, k)];
    if (n < 0) {
      n = static_cast<int>(nodes.size());
      nodes.emplace_back(i * cell, j * cell, k * cell);
    }
    return n;
  };
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < v.nz; ++k)
    for (int j = 0; j < v.ny; ++j)
      for (int i = 0; i < v.nx; ++i) {
        if (!v.at(i, j, k)) continue;
        for (const auto& p : perms) {
          int c[3] = {i, j, k};
          Eigen::Vector4i t;
          t[0] = node(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[p[s]];
            t[s + 1] = node(c[0], c[1], c[2]);
          }
          Eigen::Matrix3d D;
          for (int s = 0; s < 3; ++s) D.col(s) = nodes[t[s + 1]] - nodes[t[0]];
          if (D.determinant() < 0) std::swap(t[1], t[2]);
          tets.push_back(t);
        }
      }
  TetMesh m;
  m.nodes.resize(static_cast<Eigen::Index>(nodes.size()), 3);
  for (size_t n = 0; n < nodes.size(); ++n) m.nodes.row(static_cast<Eigen::Index>(n)) = nodes[n].transpose();
  m.tets.resize(static_cast<Eigen::Index>(tets.size()), 4);
  for (size_t t = 0; t < tets.size(); ++t) m.tets.row(static_cast<Eigen::Index>(t)) = tets[t].transpose();
  return m;
}

TetMesh voxel_body(const std::vector<Block>& blocks, double cell) { return voxel_tets(voxels(blocks, cell)); }

// the same body meshed by TetGen from its voxel surface (no node budget: the surface is kept)
TetMesh tetgen_body(const std::vector<Block>& blocks, double cell) {
  auto tets = tetrahedralize(voxel_surface(voxels(blocks, cell)));
  EXPECT_TRUE(tets.ok()) << tets.error().message;
  return tets.ok() ? *tets : TetMesh{};
}

// a torso of nx x ny x nz cells on `per_side` legs a side (lw x lh x lw cells each), evenly
// spaced along x at both sides (z = 0 and z = nz - lw)
std::vector<Block> legged(int nx, int ny, int nz, int per_side, int lw, int lh) {
  std::vector<Block> b{{0, nx, lh, lh + ny, 0, nz}};
  for (int l = 0; l < per_side; ++l) {
    const int i0 = per_side == 1 ? (nx - lw) / 2 : l * (nx - lw) / (per_side - 1);
    b.push_back({i0, i0 + lw, 0, lh, 0, lw});
    b.push_back({i0, i0 + lw, 0, lh, nz - lw, nz});
  }
  return b;
}

RobotSpec plain_spec(const std::string& name) {
  RobotSpec s;
  s.name = name;
  s.ground.friction = 2000;
  s.motor_mass.mass = 0.001;  // weighed by the designer: the rig leaves it (a new design's follows its motors)
  return s;
}

TEST(Rig, ANewDesignsAssemblyFollowsItsNewMotors) {
  auto spec = load_robot(std::string(SINEW_SOURCE_DIR) + "/robots/puppy.json");
  ASSERT_TRUE(spec.ok());
  auto mesh = load_body_mesh(*spec);
  ASSERT_TRUE(mesh.ok());
  RobotSpec fresh = new_design_spec("puppy body");  // as 'mesh --out' makes it: no motors, no assembly
  fresh.body = spec->body;
  fresh.base_dir = spec->base_dir;
  auto r = suggest_cables(fresh, *mesh, RigOptions{});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->spec.motors.size(), 8u);
  EXPECT_NEAR(r->spec.motor_mass.mass, paper_assembly_mass(8), 1e-12);  // the Puppy's 140 g
  EXPECT_TRUE(r->spec.gaits.at("walk").symmetric);  // mirror partners now exist
}

struct Rigged {
  RigResult result;
  double seconds = 0;
};

Rigged rig(const std::string& name, const RobotSpec& spec, const TetMesh& mesh, const RigOptions& o = {}) {
  const auto t = std::chrono::steady_clock::now();
  auto r = suggest_cables(spec, mesh, o);
  Rigged out;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  EXPECT_TRUE(r.ok()) << name << ": " << (r.ok() ? "" : r.error().message);
  if (!r.ok()) return out;
  out.result = *r;
  int mirrored = 0;
  for (const MotorSpec& m : r->spec.motors) mirrored += m.mirror >= 0;
  std::printf("[rig] %-16s feet %zu, legs %zu, cables %zu, motors %zu, mirrored motors %d, %.2f s\n%s", name.c_str(),
              r->feet.size(), r->legs.size(), r->spec.cables.size(), r->spec.motors.size(), mirrored, out.seconds,
              r->summary().c_str());
  return out;
}

// what every rig must be: points on the surface, from high to low on their leg, ranges that
// fit, reciprocal mirrors only between mirrored legs, a spec that validates and compiles
void expect_sound(const RigResult& r, const TetMesh& mesh) {
  const RowMatrixX3i surface = boundary_triangles(mesh);
  ASSERT_TRUE(validate_robot(r.spec, BodySource::kGiven).ok());
  auto model = compile_model(r.spec, mesh);
  ASSERT_TRUE(model.ok()) << model.error().message;
  ASSERT_EQ(r.spec.cables.size(), r.spec.motors.size());
  for (size_t c = 0; c < r.spec.cables.size(); ++c) {
    const CableSpec& cable = r.spec.cables[c];
    SCOPED_TRACE(cable.name);
    ASSERT_GE(cable.points.size(), 2u);
    std::vector<Eigen::Vector3d> p;
    for (const CablePoint& q : cable.points) {
      ASSERT_TRUE(q.position.has_value());
      p.emplace_back((*q.position)[0], (*q.position)[1], (*q.position)[2]);
      EXPECT_LT(closest_surface_point(mesh.nodes, surface, p.back()).distance, 1e-9) << "a point off the surface";
      // the segment's midpoint stays on (or within a hair of) the surface
      if (p.size() >= 2) {
        const Eigen::Vector3d mid = 0.5 * (p[p.size() - 1] + p[p.size() - 2]);
        EXPECT_LT(closest_surface_point(mesh.nodes, surface, mid).distance, 2e-3) << "a segment leaves the surface";
      }
    }
    double L = 0;
    for (size_t i = 1; i < p.size(); ++i) L += (p[i] - p[i - 1]).norm();
    const MotorSpec& m = r.spec.motors[c];
    EXPECT_EQ(m.cables, std::vector<int>{static_cast<int>(c)});
    const ContractionBounds b = contraction_bounds_for_cable(L);
    EXPECT_DOUBLE_EQ(m.max_contraction, b.max);
    EXPECT_DOUBLE_EQ(m.min_contraction, b.min);
    EXPECT_LT(m.max_contraction, L) << "a range longer than its cable";
    if (m.mirror >= 0) {
      EXPECT_EQ(r.spec.motors[m.mirror].mirror, static_cast<int>(c)) << "mirrors reciprocal";
    }
  }
  for (size_t l = 0; l < r.legs.size(); ++l) {
    const RigLeg& leg = r.legs[l];
    SCOPED_TRACE(leg.name);
    for (int c : leg.cables) {
      const auto& pts = r.spec.cables[c].points;
      for (size_t i = 1; i < pts.size(); ++i) EXPECT_LT((*pts[i].position)[1], (*pts[i - 1].position)[1]) << "high to low";
      EXPECT_NEAR((*pts.front().position)[1], leg.hip_height, 0.15 * leg.hip_height + 1e-3) << "starts at the hip";
      EXPECT_LT((*pts.back().position)[1], 0.3 * leg.hip_height) << "ends just above the foot";
      // on its own leg: within the leg's reach of the foot in the ground plane
      for (const CablePoint& q : r.spec.cables[c].points) {
        const Eigen::Vector2d d((*q.position)[0] - leg.foot_centroid.x(), (*q.position)[2] - leg.foot_centroid.z());
        EXPECT_LT(d.norm(), leg.width_x + leg.width_z + 0.2 * leg.hip_height + 2e-3) << "off its leg";
      }
    }
    // mirrors only between legs that mirror each other: same motors of mirrored legs
    for (size_t i = 0; i < leg.motors.size(); ++i) {
      const int mm = r.spec.motors[leg.motors[i]].mirror;
      if (leg.mirror_leg < 0) {
        EXPECT_EQ(mm, -1);
      } else {
        const RigLeg& other = r.legs[leg.mirror_leg];
        EXPECT_EQ(other.mirror_leg, static_cast<int>(l));
        EXPECT_EQ(mm, other.motors[i]);
        EXPECT_NEAR(leg.foot_centroid.x(), other.foot_centroid.x(), 2e-3);
      }
    }
  }
}

// the rigged robot comes to rest standing (its centre of mass sinks less than a third of its height)
void expect_settles(const RigResult& r, const TetMesh& mesh) {
  auto model = compile_model(r.spec, mesh);
  ASSERT_TRUE(model.ok()) << model.error().message;
  Simulator sim(*model);
  const SettleResult rest = settle(sim, (*model)->rest_positions());
  EXPECT_EQ(rest.status, StepStatus::kConverged);
  EXPECT_LT(rest.max_speed, 1e-3);
  const double y0 = center_of_mass(**model, (*model)->rest_positions()).y(), y1 = center_of_mass(**model, rest.x).y();
  EXPECT_GT(y1, y0 - (y0 - mesh.nodes.col(1).minCoeff()) / 3) << "it collapsed";
  std::printf("[rig] settles in %d steps, the COM from %.1f to %.1f mm\n", rest.steps, 1e3 * y0, 1e3 * y1);
}

int count_mirrored(const RigResult& r) {
  int n = 0;
  for (const MotorSpec& m : r.spec.motors) n += m.mirror >= 0;
  return n;
}

TEST(Rig, FourLeggedTable) {
  // 12 x 6 cm slab, 2 cm thick, on four 2 x 2 x 3 cm legs (1 cm cells)
  const TetMesh mesh = tetgen_body(legged(12, 2, 6, 2, 2, 3), 0.01);
  const Rigged r = rig("table", plain_spec("table"), mesh);
  ASSERT_EQ(r.result.feet.size(), 4u);
  ASSERT_EQ(r.result.legs.size(), 4u);
  EXPECT_EQ(r.result.spec.cables.size(), 8u);
  EXPECT_EQ(count_mirrored(r.result), 8);
  for (const RigLeg& l : r.result.legs) EXPECT_NEAR(l.hip_height, 0.03, 3e-3) << l.name;
  EXPECT_EQ(r.result.legs[0].name, "front_left");
  EXPECT_EQ(r.result.spec.cables[0].name, "front_left_fwd");
  EXPECT_EQ(r.result.spec.cables[1].name, "front_left_bwd");
  expect_sound(r.result, mesh);
  expect_settles(r.result, mesh);
  EXPECT_LT(r.seconds, 10 * testing::slowness());
}

TEST(Rig, LongAndShortQuadrupeds) {
  {  // long: 18 x 6 cm, thin 1.5 cm legs 4.5 cm tall (5 mm cells)
    const TetMesh mesh = voxel_body(legged(36, 6, 12, 2, 3, 9), 0.005);
    const Rigged r = rig("long quadruped", plain_spec("long"), mesh);
    EXPECT_EQ(r.result.legs.size(), 4u);
    EXPECT_EQ(count_mirrored(r.result), 8);
    expect_sound(r.result, mesh);
  }
  {  // short and thick: 8 x 8 cm, 3.5 cm legs 2.5 cm tall
    const TetMesh mesh = voxel_body(legged(16, 6, 16, 2, 7, 5), 0.005);
    const Rigged r = rig("short quadruped", plain_spec("short"), mesh);
    EXPECT_EQ(r.result.legs.size(), 4u);
    EXPECT_EQ(count_mirrored(r.result), 8);
    expect_sound(r.result, mesh);
  }
}

TEST(Rig, HexapodOnThinLegs) {
  // 15 x 6 cm, three 1 x 1 cm legs a side, 4 cm tall
  const TetMesh mesh = voxel_body(legged(30, 4, 12, 3, 2, 8), 0.005);
  const Rigged r = rig("hexapod", plain_spec("hexapod"), mesh);
  ASSERT_EQ(r.result.legs.size(), 6u);
  EXPECT_EQ(r.result.spec.cables.size(), 12u);
  EXPECT_EQ(count_mirrored(r.result), 12);
  std::vector<std::string> names;
  for (const RigLeg& l : r.result.legs) names.push_back(l.name);
  EXPECT_EQ(names, (std::vector<std::string>{"front_left", "front_right", "middle_left", "middle_right", "hind_left",
                                             "hind_right"}));
  expect_sound(r.result, mesh);
}

TEST(Rig, BipedOnWideFeet) {
  // a 6 x 4 x 8 cm torso on two 1.5 cm legs 4 cm tall, each on a 6 x 1 x 3 cm foot
  const TetMesh mesh = voxel_body({{0, 12, 10, 18, 0, 16},
                                   {4, 7, 2, 10, 0, 3},
                                   {4, 7, 2, 10, 13, 16},
                                   {0, 12, 0, 2, 0, 6},
                                   {0, 12, 0, 2, 10, 16}},
                                  0.005);
  const Rigged r = rig("biped", plain_spec("biped"), mesh);
  ASSERT_EQ(r.result.feet.size(), 2u);
  ASSERT_EQ(r.result.legs.size(), 2u);
  EXPECT_EQ(r.result.legs[0].name, "middle_left");
  EXPECT_EQ(count_mirrored(r.result), 4);
  for (const RigLeg& l : r.result.legs) EXPECT_NEAR(l.hip_height, 0.05, 5e-3) << l.name;
  expect_sound(r.result, mesh);
}

TEST(Rig, StarfishMirrorsOnlyItsSideArms) {
  // a 4 x 4 cm hub on four arms (front, back, left, right), each 3 cm long ending in a
  // 1 cm square foot 2 cm tall; the front and back arms lie on the middle line: no partners
  const TetMesh mesh = voxel_body({{6, 10, 2, 4, 6, 10},
                                   {10, 16, 2, 4, 7, 9}, {0, 6, 2, 4, 7, 9}, {7, 9, 2, 4, 10, 16}, {7, 9, 2, 4, 0, 6},
                                   {14, 16, 0, 2, 7, 9}, {0, 2, 0, 2, 7, 9}, {7, 9, 0, 2, 14, 16}, {7, 9, 0, 2, 0, 2}},
                                  0.005);
  const Rigged r = rig("starfish", plain_spec("starfish"), mesh);
  ASSERT_EQ(r.result.legs.size(), 4u);
  int partners = 0;
  for (const RigLeg& l : r.result.legs) {
    if (l.name == "front" || l.name == "hind") {
      EXPECT_EQ(l.mirror_leg, -1) << l.name;
    }
    partners += l.mirror_leg >= 0;
  }
  EXPECT_EQ(partners, 2);
  EXPECT_EQ(count_mirrored(r.result), 4);
  expect_sound(r.result, mesh);
}

TEST(Rig, FiveArmedStarfish) {
  // a hub of 2 cm radius, 1.2 cm thick, 1.2 cm up, with five arms (one along +x, then every
  // 72 degrees), 1.2 cm wide, 5 cm long, each on a 1.2 cm foot at its tip; 4 mm cells
  VoxelShape v;
  v.cell = 0.004;
  v.nx = v.nz = 29;
  v.ny = 6;
  v.filled.assign(static_cast<size_t>(v.nx) * v.ny * v.nz, 0);
  for (int k = 0; k < v.nz; ++k)
    for (int i = 0; i < v.nx; ++i) {
      const Eigen::Vector2d c((i + 0.5 - v.nx / 2.0) * v.cell, (k + 0.5 - v.nz / 2.0) * v.cell);
      bool body = c.norm() < 0.02, foot = false;
      for (int a = 0; a < 5; ++a) {
        const Eigen::Vector2d d(std::cos(2 * M_PI * a / 5), std::sin(2 * M_PI * a / 5));
        const double along = c.dot(d), across = std::abs(c.x() * d.y() - c.y() * d.x());
        body = body || (along > 0 && along < 0.05 && across < 0.006);
        foot = foot || (c - 0.044 * d).norm() < 0.006;
      }
      for (int j = 0; j < v.ny; ++j)
        if ((j >= 3 && body) || (j < 3 && foot)) v.set(i, j, k);
    }
  const TetMesh mesh = voxel_tets(v);
  const Rigged r = rig("starfish-5", plain_spec("starfish-5"), mesh);
  ASSERT_EQ(r.result.feet.size(), 5u);
  ASSERT_EQ(r.result.legs.size(), 5u);
  EXPECT_EQ(r.result.legs[0].name, "front");
  EXPECT_EQ(r.result.legs[0].mirror_leg, -1);
  EXPECT_EQ(count_mirrored(r.result), 8);
  expect_sound(r.result, mesh);
}

TEST(Rig, AnInchwormGetsCablesAlongItsSides) {
  const TetMesh mesh = voxel_body({{0, 28, 0, 4, 0, 4}}, 0.005);  // 14 x 2 x 2 cm
  for (int per_leg : {2, 1}) {
    RigOptions o;
    o.cables_per_leg = per_leg;
    const Rigged r = rig("inchworm", plain_spec("inchworm"), mesh, o);
    ASSERT_EQ(r.result.feet.size(), 1u);
    EXPECT_TRUE(r.result.legs.empty());
    EXPECT_TRUE(r.result.along_length);
    EXPECT_EQ(r.result.spec.cables.size(), per_leg == 2 ? 4u : 2u);
    EXPECT_EQ(count_mirrored(r.result), per_leg == 2 ? 4 : 2);
    for (const CableSpec& c : r.result.spec.cables) {
      const bool left = c.name.rfind("left", 0) == 0;
      for (const CablePoint& p : c.points) EXPECT_NEAR((*p.position)[2], left ? 0.02 : 0.0, 1e-9) << c.name;
    }
    expect_sound(r.result, mesh);
    // without the fallback it is an error that says what it found
    o.along_length_without_legs = false;
    auto refused = suggest_cables(plain_spec("inchworm"), mesh, o);
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().message.find("1 contact patch"), std::string::npos) << refused.error().message;
  }
}

TEST(Rig, RefusesABodyOffTheGroundOrTooFlat) {
  const TetMesh lifted = make_box_tets({0.04, 0.02, 0.03}, 2, 2, 2, Eigen::Vector3d(0, 0.01, 0));
  auto a = suggest_cables(plain_spec("lifted"), lifted);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("10.0 mm above"), std::string::npos) << a.error().message;
  const TetMesh flat = make_box_tets({0.1, 0.002, 0.1}, 5, 1, 5);
  auto b = suggest_cables(plain_spec("flat"), flat);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("too flat"), std::string::npos) << b.error().message;
  std::printf("%s\n%s\n", a.error().message.c_str(), b.error().message.c_str());
}

// the editor GUI test's animal (rounded legs splayed a little, a neck, a head and a tail),
// fitted to 12 cm and meshed by TetGen: on its surface as it is, and within a 700-node
// budget (a simplified surface: two feet end up 1-2 mm off the ground). Within 400 nodes
// the simplified surface lifts its right front foot 3 mm and is no longer left-right
// symmetric: 3 legs, no mirrors (meshing that keeps feet on the ground is issue 26's item 2).
TEST(Rig, TheGuiTestsAnimal) {
  for (const auto& [cell, budget] : {std::pair{0.05, 0}, std::pair{0.03, 700}}) {
    const std::string obj = test::quadruped_obj(cell);
    ImportOptions io;
    io.isolate = false;
    auto surface = import_surface_from_memory(obj.data(), obj.size(), "obj", io);
    ASSERT_TRUE(surface.ok()) << surface.error().message;
    const SurfaceMesh placed_surface = placed(*surface, place_surface(*surface, fit_scale(*surface, 0.12), true));
    TetrahedralizeOptions topt;
    topt.max_nodes = budget;
    auto mesh = tetrahedralize(placed_surface, topt);
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    std::printf("[rig] animal: %d nodes, %d tets\n", static_cast<int>(mesh->nodes.rows()), static_cast<int>(mesh->tets.rows()));
    const Rigged r = rig("animal", plain_spec("animal"), *mesh);
    EXPECT_EQ(r.result.feet.size(), 4u);
    EXPECT_EQ(r.result.legs.size(), 4u);
    EXPECT_EQ(count_mirrored(r.result), 8);
    std::printf("[rig] rigged in %.2f s\n", r.seconds);  // speed is the benchmark's (BENCHMARKS.md), not a test's
    expect_sound(r.result, *mesh);
    if (budget > 0) expect_settles(r.result, *mesh);
  }
}

RobotSpec shipped(const char* name, TetMesh& mesh) {
  auto spec = load_robot(std::string(SINEW_SOURCE_DIR) + "/robots/" + name + ".json");
  EXPECT_TRUE(spec.ok());
  auto m = load_body_mesh(*spec);
  EXPECT_TRUE(m.ok());
  mesh = *m;
  return *spec;
}

TEST(Rig, TheTripodGetsItsCentreLeg) {
  TetMesh mesh;
  const RobotSpec spec = shipped("tripod", mesh);
  const Rigged r = rig("tripod", spec, mesh);
  ASSERT_EQ(r.result.feet.size(), 1u);  // the outer legs stand 1 cm off the ground at rest
  ASSERT_EQ(r.result.legs.size(), 1u);
  EXPECT_EQ(r.result.legs[0].name, "middle");
  EXPECT_NEAR(r.result.legs[0].hip_height, 0.06, 3e-3);
  EXPECT_EQ(count_mirrored(r.result), 0);
  ASSERT_EQ(r.result.spec.cables.size(), 2u);
  EXPECT_NEAR((*r.result.spec.cables[0].points[0].position)[0], 0.08, 1e-6);  // the centre leg's front face
  EXPECT_NEAR((*r.result.spec.cables[1].points[0].position)[0], 0.06, 1e-6);  // its back face
  expect_sound(r.result, mesh);
  // keeping the shipped cables adds the new ones after them
  RigOptions keep;
  keep.keep_existing = true;
  keep.cables_per_leg = 1;
  auto kept = suggest_cables(spec, mesh, keep);
  ASSERT_TRUE(kept.ok()) << kept.error().message;
  EXPECT_EQ(kept->spec.cables.size(), spec.cables.size() + 1);
  EXPECT_EQ(kept->first_new_motor, static_cast<int>(spec.motors.size()));
  EXPECT_EQ(kept->spec.cables.back().name, "middle_bwd");
  expect_settles(r.result, mesh);
}

TEST(Rig, ThePuppyIsRiggedAndWalks) {
  TetMesh mesh;
  const RobotSpec spec = shipped("puppy", mesh);
  const Rigged r = rig("puppy", spec, mesh);
  ASSERT_EQ(r.result.feet.size(), 4u);
  ASSERT_EQ(r.result.legs.size(), 4u);
  ASSERT_EQ(r.result.spec.cables.size(), 8u);
  EXPECT_EQ(count_mirrored(r.result), 8);
  for (const RigLeg& l : r.result.legs) EXPECT_NEAR(l.hip_height, 0.05, 3e-3) << l.name;
  expect_sound(r.result, mesh);

  // it settles, and an alternating control (each motor contracting up to half its range on
  // a sine: a leg's front and back in antiphase, diagonal legs together) moves it
  auto model = compile_model(r.result.spec, mesh);
  ASSERT_TRUE(model.ok()) << model.error().message;
  Simulator sim(*model);
  const SettleResult rest = settle(sim, (*model)->rest_positions());
  ASSERT_EQ(rest.status, StepStatus::kConverged);
  const int steps = 96, period = 48;
  Eigen::MatrixXd U(steps, (*model)->num_motors());
  for (const RigLeg& l : r.result.legs) {
    const bool diagonal = l.name == "front_left" || l.name == "hind_right";
    for (size_t i = 0; i < l.motors.size(); ++i) {
      // the back cable a quarter period behind the front one: the foot goes round a loop
      const double phase = (diagonal ? 0.0 : M_PI) + (i == 0 ? 0.0 : -0.5 * M_PI);
      const double half = 0.5 * r.result.spec.motors[l.motors[i]].max_contraction;
      for (int k = 0; k < steps; ++k) U(k, l.motors[i]) = 0.5 * half * (1 - std::cos(2 * M_PI * (k + 1) / period + phase));
    }
  }
  const auto t = std::chrono::steady_clock::now();
  const Trajectory tr = rollout(sim, rest.x, rest.x, U);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  ASSERT_TRUE(tr.ok());
  const Eigen::Vector3d c0 = center_of_mass(**model, rest.x), c1 = center_of_mass(**model, tr.states.back());
  const double moved = std::hypot(c1.x() - c0.x(), c1.z() - c0.z());
  std::printf("[rig] rigged Puppy: %d steps in %.1f s, the COM moved %.1f mm (x %.1f, z %.1f), height %.1f -> %.1f mm\n",
              steps, secs, 1e3 * moved, 1e3 * (c1.x() - c0.x()), 1e3 * (c1.z() - c0.z()), 1e3 * c0.y(), 1e3 * c1.y());
  EXPECT_GT(moved, 2e-3) << "the rigged Puppy did not move";
  EXPECT_GT(c1.y(), 0.7 * c0.y()) << "it fell";
}

}  // namespace
}  // namespace sinew
