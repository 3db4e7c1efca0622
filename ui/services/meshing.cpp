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
    // on the ground: simplifying the surface may have moved its lowest point a little
    if (out.tets.nodes.rows() > 0) out.tets.nodes.col(1).array() -= out.tets.nodes.col(1).minCoeff();
    return out;
  });
  log.add(opts.max_nodes > 0 ? "tetrahedralizing (at most " + std::to_string(opts.max_nodes) + " nodes) ..."
                             : std::string("tetrahedralizing ..."));
}

void Meshing::clear() {
  import_task.cancel();  // a late import or mesh of the previous design is dropped
  mesh_task.cancel();
  raw.reset();
  imported.reset();
  raw_report = imported_report = SurfaceReport{};
  imported_path.clear();
  source_id = meshed_source_id = 0;
  adopted_from = nullptr;
  last_report = TetrahedralizeReport{};
}

double estimated_rollout_seconds(int nodes, int steps) {
  return steps * 0.0157 * std::pow(std::max(nodes, 1) / 626.0, 1.5);
}

}  // namespace sinew::ui
