#include "sim/design_trial.hpp"

#include <chrono>

#include "mesh/placement.hpp"
#include "mesh/wrap.hpp"
#include "spec/motor_defaults.hpp"

namespace sinew {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Result<DesignTrial> try_design(const std::string& name, const SurfaceMesh& given, const DesignTrialOptions& o) {
  const auto t_all = std::chrono::steady_clock::now();
  DesignTrial t;
  t.name = name;
  t.surface_vertices = static_cast<int>(given.vertices.rows());
  t.surface_triangles = static_cast<int>(given.triangles.rows());
  // placed as import places a file: fitted to the length, on the ground
  const double fit = o.fit_length > 0 ? fit_scale(given, o.fit_length) : 1.0;
  const SurfaceMesh imported = placed(given, place_surface(given, fit > 0 ? fit : 1.0, true));
  SurfaceMesh surface = imported;
  const auto t_mesh = std::chrono::steady_clock::now();
  if (o.repair) {
    // as `mesh --repair`: the safe repairs, then the wrap for what they cannot fix
    RepairReport rep;
    RepairOptions ropt;
    ropt.weld_tolerance = 1e-7;
    surface = repair_surface(surface, ropt, &rep);
    if (rep.changed()) {
      t.repaired = true;
      t.repair_note = rep.summary();
    }
    const SurfaceReport after = analyze_surface(surface);
    const std::string left = needs_wrap(after);
    if (!left.empty()) {
      WrapOptions wopt;
      wopt.cancel = o.check.cancel;
      WrapReport wrep;
      Result<SurfaceMesh> w = wrap_surface(surface, wopt, &wrep);
      const bool only_parts = after.self_intersections == 0 && after.open_edges == 0 && after.non_manifold_edges == 0;
      if (!w && !(only_parts && w.error().code == ErrorCode::kMeshing))
        return Error{w.error().code, name + ": the surface has " + left + " and could not be wrapped: " + w.error().message};
      if (w) {
        const double wfit = o.fit_length > 0 ? fit_scale(*w, o.fit_length) : 1.0;
        surface = placed(*w, place_surface(*w, wfit > 0 ? wfit : 1.0, true));
        t.repaired = t.wrapped = true;
        t.repair_note += "wrapped (it had " + left + "): " + wrep.summary();
      }
    }
  }
  TetrahedralizeOptions topt;
  topt.max_nodes = o.max_nodes;
  topt.cancel = o.check.cancel;
  Result<TetMesh> tets = tetrahedralize(surface, topt);
  if (!tets) return Error{tets.error().code, name + ": " + tets.error().message};
  PlacementOptions popt;
  popt.on_ground = true;
  keep_placement(*tets, imported, popt);
  t.mesh = std::move(*tets);
  t.nodes = static_cast<int>(t.mesh.nodes.rows());
  t.tets = static_cast<int>(t.mesh.tets.rows());
  t.seconds_mesh = seconds_since(t_mesh);

  // the paper's defaults, then the suggested cables (they bring the motor assembly)
  RobotSpec spec = new_design_spec(name);
  const auto t_rig = std::chrono::steady_clock::now();
  Result<RigResult> rig = suggest_cables(spec, t.mesh);
  t.seconds_rig = seconds_since(t_rig);
  if (rig) {
    t.rig = *rig;
    spec = rig->spec;
    t.legs = static_cast<int>(rig->legs.size());
    t.cables = static_cast<int>(spec.cables.size());
    t.motors = static_cast<int>(spec.motors.size());
    t.along_length = rig->along_length;
  } else {
    t.rig_error = rig.error().message;
  }
  t.spec = spec;

  const auto t_check = std::chrono::steady_clock::now();
  Result<StandReport> check = check_stand(spec, t.mesh, o.check);
  if (!check) return Error{check.error().code, name + ": " + check.error().message};
  t.check = *check;
  t.seconds_check = seconds_since(t_check);
  t.verdict_after = t.check.verdict;
  if (!t.check.advice.empty()) {
    // what a designer gets from `check --apply`: the advice applied once, checked again
    const auto t_after = std::chrono::steady_clock::now();
    Result<RobotSpec> fixed = apply_stand_advice(spec, t.check.advice);
    if (!fixed) return Error{fixed.error().code, name + ": " + fixed.error().message};
    StandCheckOptions again = o.check;
    again.advise = false;
    Result<StandReport> after = check_stand(*fixed, t.mesh, again);
    if (!after) return Error{after.error().code, name + ": " + after.error().message};
    t.advice_applied = true;
    t.verdict_after = after->verdict;
    t.after_description = after->description;
    t.seconds_after = seconds_since(t_after);
  }
  t.seconds = seconds_since(t_all);
  return t;
}

}  // namespace sinew
