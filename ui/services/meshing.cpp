// The meshing service (ui/services/meshing.hpp): import, scale and tetrahedralize a surface.
#include "ui/services/meshing.hpp"

#include <algorithm>
#include <cmath>

namespace sinew::ui {

double ImportScale::metres_per_unit(const SurfaceMesh& raw) const {
  switch (mode) {
    case Mode::kUnits: return unit;
    case Mode::kFactor: return factor;
    case Mode::kFitLength: {
      const double f = fit_scale(raw, fit_length);
      return f > 0 ? f : 1.0;
    }
  }
  return 1.0;
}

TetrahedralizeOptions Meshing::default_tet_options() {
  TetrahedralizeOptions o;
  o.max_nodes = 700;  // the shipped robots have 434-626 nodes: a rollout in 2-3 s here
  return o;
}

void Meshing::start_import(const std::string& path, Log& log) {
  imported_path = path;
  ImportOptions opts;
  opts.up_axis = up_axis;
  opts.forward_axis = forward_axis;  // the scale is applied afterwards, so it can change without reading the file again
  import_task.start("importing " + path, [path, opts](const std::atomic<bool>& cancel) {
    ImportOptions o = opts;
    o.cancel = &cancel;
    return import_surface(path, o);
  });
  log.add("importing " + path + " ...");
}

void Meshing::take_import(SurfaceMesh surface) {
  static std::uint64_t next_source = 0;
  repair_task.cancel();
  last_wrap.reset();
  before_repair.reset();
  raw = std::move(surface);
  raw_report = analyze_surface(*raw);
  source_id = ++next_source + (1ull << 32);  // apart from adopted bodies' ids
  adopted_from = nullptr;
  scale = import_scale;
  apply_scale();
}

void Meshing::adopt_body(const BodyMesh& body) {
  static std::uint64_t next_source = 0;
  // the boundary as a surface of its own (only the nodes it uses)
  std::vector<int> index(body.tets.nodes.rows(), -1);
  SurfaceMesh s;
  int n = 0;
  for (Eigen::Index f = 0; f < body.surface.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (index[body.surface(f, k)] < 0) index[body.surface(f, k)] = n++;
  s.vertices.resize(n, 3);
  for (Eigen::Index i = 0; i < body.tets.nodes.rows(); ++i)
    if (index[i] >= 0) s.vertices.row(index[i]) = body.tets.nodes.row(i);
  s.triangles.resize(body.surface.rows(), 3);
  for (Eigen::Index f = 0; f < body.surface.rows(); ++f)
    for (int k = 0; k < 3; ++k) s.triangles(f, k) = index[body.surface(f, k)];
  repair_task.cancel();
  last_wrap.reset();
  before_repair.reset();
  raw = std::move(s);
  raw_report = analyze_surface(*raw);
  imported_path.clear();
  source_id = ++next_source;
  adopted_from = &body;
  scale.mode = ImportScale::Mode::kFactor;
  scale.factor = 1.0;
  apply_scale();
  // the body is this surface as it is, only moved onto the ground: nothing to apply yet
  meshed_source_id = source_id;
  meshed_placement = placement;
}

void Meshing::apply_scale() {
  if (!raw) return;
  if (!imported_path.empty()) import_scale = scale;  // the next import starts from it
  placement = place_surface(*raw, scale.metres_per_unit(*raw), true);
  imported = placed(*raw, placement);
  // the report scales with the surface: no need to look for problems again
  imported_report = raw_report;
  const double s = placement.scale;
  imported_report.signed_volume = raw_report.signed_volume * s * s * s;
  imported_report.bbox_min = placement.apply(raw_report.bbox_min);
  imported_report.bbox_max = placement.apply(raw_report.bbox_max);
}

bool Meshing::scale_applied() const {
  return raw && meshed_source_id == source_id && std::abs(meshed_placement.scale - placement.scale) <= 1e-12 * placement.scale;
}

void Meshing::start_tetrahedralize(Log& log) {
  if (!imported) return;
  SurfaceMesh surface = *imported;
  const TetrahedralizeOptions opts = tet_options;
  mesh_task.start("tetrahedralizing", [surface, opts](const std::atomic<bool>& cancel) -> Result<MeshedBody> {
    TetrahedralizeOptions o = opts;
    o.cancel = &cancel;  // TetGen runs in a child process: cancel kills it at once
    MeshedBody out;
    auto tets = tetrahedralize(surface, o, &out.report);
    if (!tets) return tets.error();
    out.tets = std::move(*tets);
    // on the ground, at the surface's length: every foot that touched it touches it again
    keep_placement(out.tets, surface, PlacementOptions{}, &out.placement);
    return out;
  });
  log.add(opts.max_nodes > 0 ? "tetrahedralizing (at most " + std::to_string(opts.max_nodes) + " nodes) ..."
                             : std::string("tetrahedralizing ..."));
}

void Meshing::start_repair(Log& log) {
  if (!imported) return;
  SurfaceMesh surface = *imported;
  repair_task.start("repairing into a solid", [surface](const std::atomic<bool>& cancel) -> Result<RepairedSurface> {
    WrapOptions o;
    o.cancel = &cancel;
    RepairedSurface out;
    Result<SurfaceMesh> w = wrap_surface(surface, o, &out.report);
    if (!w) return w.error();
    out.surface = std::move(*w);
    return out;
  });
  log.add("repairing into a solid (alpha wrap) ...");
}

void Meshing::take_repair(RepairedSurface repaired) {
  if (!raw) return;
  before_repair = raw;
  last_wrap = repaired.report;
  // back into the file's units, so the scale can still change; placed again (fitted, on the ground)
  SurfaceMesh s = std::move(repaired.surface);
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i)
    s.vertices.row(i) = placement.invert(s.vertices.row(i).transpose()).transpose();
  raw = std::move(s);
  raw_report = analyze_surface(*raw);
  if (meshed_source_id == source_id) meshed_source_id = 0;  // the body is not this surface yet
  apply_scale();
}

void Meshing::undo_repair() {
  if (!before_repair || repair_task.busy()) return;
  raw = std::move(*before_repair);
  before_repair.reset();
  last_wrap.reset();
  raw_report = analyze_surface(*raw);
  apply_scale();
}

void Meshing::clear() {
  import_task.cancel();  // a late import or mesh of the previous design is dropped
  mesh_task.cancel();
  repair_task.cancel();
  last_wrap.reset();
  before_repair.reset();
  raw.reset();
  imported.reset();
  raw_report = imported_report = SurfaceReport{};
  imported_path.clear();
  source_id = meshed_source_id = 0;
  adopted_from = nullptr;
  last_report = TetrahedralizeReport{};
  last_placement = PlacementReport{};
}

double estimated_rollout_seconds(int nodes, int steps) {
  return steps * 0.0157 * std::pow(std::max(nodes, 1) / 626.0, 1.5);
}

}  // namespace sinew::ui
