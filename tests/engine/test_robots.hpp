#pragma once
// Small robots built inline for the physics tests.
#include <functional>
#include <memory>

#include <gtest/gtest.h>

#include "mesh/mesh_io.hpp"
#include "mesh/primitives.hpp"
#include "mesh/surface_query.hpp"
#include "model/compile.hpp"
#include "opt/gait.hpp"
#include "sim/rollout.hpp"

namespace sinew::testing {

// a cable point bound to the body surface closest to p
inline CablePoint bind(const TetMesh& mesh, const RowMatrixX3i& surface, const Eigen::Vector3d& p) {
  const SurfacePoint s = closest_surface_point(mesh.nodes, surface, p);
  CablePoint c;
  c.triangle = s.triangle;
  c.barycentric = s.barycentric;
  return c;
}

// a foam block of size (lx, ly, lz) with its lowest face at height `lift`,
// optionally with one cable on its +z side running along x, driven by one motor
struct BoxRobot {
  RobotSpec spec;
  TetMesh mesh;
};

inline BoxRobot make_box_robot(const Eigen::Vector3d& size = {0.04, 0.02, 0.02}, int nx = 4, int ny = 2, int nz = 2,
                               bool with_cable = true, double lift = 0.0) {
  BoxRobot r;
  r.mesh = make_box_tets(size, nx, ny, nz, Eigen::Vector3d(0, lift, 0));
  RobotSpec& s = r.spec;
  s.name = "box";
  s.body.tet_mesh_path = "inline";
  s.material = {3.0e4, 0.35, 48.0};
  s.motor_mass.mass = 0.0;
  if (with_cable) {
    const RowMatrixX3i surface = boundary_triangles(r.mesh);
    CableSpec c;
    c.name = "side";
    const double z = size.z();
    for (double fx : {0.1, 0.5, 0.9})
      c.points.push_back(bind(r.mesh, surface, Eigen::Vector3d(fx * size.x(), lift + 0.7 * size.y(), z)));
    s.cables.push_back(c);
    MotorSpec m;
    m.name = "m0";
    m.cables = {0};
    // compile refuses a range longer than the cable (0.8 of the box's length): a short box
    // gets half its cable, as the editor's New motor would give it
    if (m.max_contraction >= 0.79 * size.x()) m.max_contraction = 0.4 * size.x();
    s.motors.push_back(m);
  }
  return r;
}

inline std::shared_ptr<const Model> compile_or_die(const RobotSpec& spec, const TetMesh& mesh) {
  auto m = compile_model(spec, mesh);
  if (!m) {
    ADD_FAILURE() << m.error().message;
    return nullptr;
  }
  return *m;
}

// a shipped robot from robots/NAME.json, compiled (its spec changed by `edit` first, if given)
inline std::shared_ptr<const Model> load_shipped(const std::string& name,
                                                 const std::function<void(RobotSpec&)>& edit = {}) {
  auto spec = load_robot(std::string(SINEW_SOURCE_DIR) + "/robots/" + name + ".json");
  if (!spec) {
    ADD_FAILURE() << spec.error().message;
    return nullptr;
  }
  if (edit) edit(*spec);
  auto model = compile_model(*spec);
  if (!model) {
    ADD_FAILURE() << model.error().message;
    return nullptr;
  }
  return *model;
}

inline std::string describe(const Trajectory& tr) {
  if (tr.reports.empty()) return "no steps";
  const StepReport& r = tr.reports.back();
  return "step " + std::to_string(tr.steps()) + ": " + to_string(r.status) + " after " + std::to_string(r.iterations) +
         " iterations, residual " + std::to_string(r.residual);
}

// a short, asymmetric walk (6 prep, 12 cycle steps, 4 keyframes) for optimizer tests
inline GaitSettings short_gait() {
  GaitSettings g;
  g.timing = {6, 12, 4};
  g.symmetric = false;
  g.target.speed = 0.02;
  g.slack_weight = 0.1;
  return g;
}

}  // namespace sinew::testing
