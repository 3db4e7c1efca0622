// The viewport's scene (ui/viewport.hpp): the ground grid, the imported surface
// with its problem edges, the body at rest or in the shown motion (coloured by
// strain), the cables, the motor nodes, the target and COM paths. Strain and cable
// positions come from the engine (energy/elastic.hpp, model/model.hpp).
#include <algorithm>
#include <cmath>
#include <vector>

#include "energy/cable.hpp"
#include "energy/elastic.hpp"
#include "mesh/surface_query.hpp"
#include "opt/gait.hpp"
#include "ui/panels/panels.hpp"
#include "ui/viewport.hpp"

namespace sinew::ui {
namespace {

const Color kMarkerSimulated{1.0f, 0.55f, 0.1f, 1}, kMarkerTracked{0.75f, 1.0f, 0.2f, 1}, kMarkerSelected{1.0f, 0.9f, 0.2f, 1};

const Color kBody{0.93f, 0.62f, 0.32f, 1.0f};
const Color kBodyEdit{0.85f, 0.80f, 0.72f, 1.0f};
const Color kImported{0.55f, 0.70f, 0.90f, 1.0f};
const Color kCable{0.15f, 0.55f, 0.95f, 1.0f};
const Color kCableSelected{1.0f, 0.85f, 0.1f, 1.0f};
const Color kCableCandidate{0.2f, 0.85f, 0.35f, 1.0f}, kCableReplaced{0.55f, 0.57f, 0.62f, 1.0f};
const Color kTarget{0.1f, 0.8f, 0.3f, 1.0f};
const Color kCom{0.95f, 0.2f, 0.6f, 1.0f};
const Color kGrid{0.45f, 0.47f, 0.52f, 1.0f};
const Color kProblem{1.0f, 0.15f, 0.1f, 1.0f};

const Color kWire{0.74f, 0.82f, 0.95f, 1.0f}, kWireOverFaces{0.10f, 0.10f, 0.13f, 1.0f};

Eigen::Vector3d node(const Eigen::VectorXd& x, int i) { return x.segment<3>(3 * i); }

}  // namespace

Color wire_color(bool over_faces) { return over_faces ? kWireOverFaces : kWire; }

void build_scene(DrawList& L, const SceneInput& in) {
  L.clear();
  const Document& doc = in.doc;
  const EditorState& state = in.state;
  const OptimizationSnapshot* shown = in.shown;
  const int frame = state.playback.frame;
  // the motion is shown while the playback plays it, or away from its start (shows_motion)
  const bool show_motion = shows_motion(state, shown);

  // line widths follow the robot's size: they were chosen for the shipped robots' 13 cm,
  // so a 1 cm body keeps its legs visible and a 70 cm one its path
  double size = 0.13;
  if (in.imported) size = horizontal_extent(*in.imported);
  else if (doc.mesh()) size = std::max(doc.mesh()->tets.nodes.col(0).maxCoeff() - doc.mesh()->tets.nodes.col(0).minCoeff(),
                                       doc.mesh()->tets.nodes.col(2).maxCoeff() - doc.mesh()->tets.nodes.col(2).minCoeff());
  const double w = std::clamp(size / 0.13, 1e-3, 1e3);

  // ground: a grid in the robot's frame (tilted by the world transform)
  {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    double extent = 0.3;
    if (doc.mesh()) {
      c = doc.mesh()->tets.nodes.colwise().mean().transpose();
      extent = std::max(0.3, 4 * (doc.mesh()->tets.nodes.colwise().maxCoeff() - doc.mesh()->tets.nodes.colwise().minCoeff()).norm());
    }
    // fine lines near the robot, every tenth line out to the full extent: a software
    // rasterizer pays for every pixel of a line, and far fine lines are only noise
    const double step = std::pow(10.0, std::floor(std::log10(extent / 10))), coarse = 10 * step;
    const double near = std::max(0.25 * extent, 3 * step);
    const auto grid = [&](double spacing, double half, const Color& col, bool skip_coarse) {
      const double x0 = std::floor((c.x() - half) / spacing) * spacing, z0 = std::floor((c.z() - half) / spacing) * spacing;
      const int n = static_cast<int>(std::ceil(2 * half / spacing));
      for (int i = 0; i <= n; ++i) {
        const double x = x0 + i * spacing, z = z0 + i * spacing;
        // the fine grid leaves out the lines the coarse grid draws
        const auto drawn_by_coarse = [&](double v) { return skip_coarse && std::abs(std::remainder(v, coarse)) < 1e-3 * spacing; };
        if (!drawn_by_coarse(x)) L.line({x, 0, z0}, {x, 0, z0 + n * spacing}, col);
        if (!drawn_by_coarse(z)) L.line({x0, 0, z}, {x0 + n * spacing, 0, z}, col);
      }
    };
    grid(step, near, kGrid, true);
    grid(coarse, extent, Color{0.6f, 0.62f, 0.68f, 1}, false);
  }

  // the imported surface that is not meshed yet, with its crossing triangles and its open and
  // non-manifold edges (from its report)
  if (in.imported && !show_motion) {
    const auto& V = in.imported->vertices;
    const auto& F = in.imported->triangles;
    std::vector<char> crossing(static_cast<size_t>(F.rows()), 0);
    if (in.imported_report)
      for (const auto& pair : in.imported_report->crossing_pairs)
        for (int t : pair)
          if (t >= 0 && t < F.rows()) crossing[t] = 1;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      L.triangle(V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(), V.row(F(f, 2)).transpose(),
                 crossing[f] ? kProblem : kImported);
    if (in.imported_report)
      for (const auto& e : in.imported_report->problem_edges)
        L.tube({V.row(e[0]).transpose(), V.row(e[1]).transpose()}, 4e-4 * w, {kProblem}, false);
  }

  // body: the shown motion's frame, or the design at rest
  const Model* m = show_motion ? shown->model.get() : nullptr;
  // a surface at a new scale is shown instead of the body until it is meshed
  const BodyMesh* body = in.imported && !m ? nullptr : doc.mesh().get();
  Eigen::VectorXd x;
  RowMatrixX3i surface;
  if (m) {
    x = shown->best->states[std::clamp<size_t>(frame, 0, shown->best->states.size() - 1)];
    surface = m->surface;
  } else if (body) {
    x = Eigen::Map<const Eigen::VectorXd>(body->tets.nodes.data(), body->tets.nodes.size());
    surface = body->surface;
  }
  if (x.size() > 0) {
    const TetMesh& tets = m ? m->mesh : body->tets;
    std::vector<double> node_strain;
    if (m && state.view.coloring == BodyColoring::kStrain) {
      const Eigen::VectorXd s = node_green_strain(*m, x);
      node_strain.assign(s.data(), s.data() + s.size());
    }
    auto color_of = [&](int a, int b, int c) {
      if (node_strain.empty()) return m ? kBody : kBodyEdit;
      const double s = (node_strain[a] + node_strain[b] + node_strain[c]) / 3;
      return diverging(std::min(1.0, s / 0.15));
    };
    if (state.view.show_cut || state.view.show_tets) {
      // cut-away: only tets whose centroid is below the cut (along z, the robot's width), with their faces
      const double zlo = tets.nodes.col(2).minCoeff(), zhi = tets.nodes.col(2).maxCoeff();
      const double zc = state.view.show_cut ? zlo + state.view.cut_height * (zhi - zlo) : 1e30;
      const Color wire = wire_color(!state.view.show_tets);
      for (Eigen::Index t = 0; t < tets.tets.rows(); ++t) {
        Eigen::Vector3d cen = Eigen::Vector3d::Zero();
        for (int c = 0; c < 4; ++c) cen += node(x, tets.tets(t, c)) / 4;
        if (cen.z() > zc) continue;
        static const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
        for (const auto& f : faces) {
          const int a = tets.tets(t, f[0]), b = tets.tets(t, f[1]), c = tets.tets(t, f[2]);
          if (!state.view.show_tets) L.triangle(node(x, a), node(x, b), node(x, c), color_of(a, b, c));
          L.line(node(x, a), node(x, b), wire);
          L.line(node(x, b), node(x, c), wire);
          L.line(node(x, c), node(x, a), wire);
        }
      }
    } else {
      for (Eigen::Index f = 0; f < surface.rows(); ++f) {
        const int a = surface(f, 0), b = surface(f, 1), c = surface(f, 2);
        L.triangle(node(x, a), node(x, b), node(x, c), color_of(a, b, c));
      }
    }
    // motor-assembly nodes
    if (!m && in.design_model && in.design_model->num_nodes() == tets.nodes.rows())
      for (int n : in.design_model->motor_nodes) L.marker(node(x, n), {0.95f, 0.85f, 0.2f, 1});

    // cables: the motion's, coloured by tension (red) or slack (blue); else the design's
    if (m) {
      const int k = std::clamp<int>(frame, 0, static_cast<int>(shown->best->states.size()) - 1);
      for (int c = 0; c < static_cast<int>(m->cables.size()); ++c) {
        const std::vector<Eigen::Vector3d> poly = cable_point_positions(*m, c, x);
        const auto& cm = m->cables[c];
        Color col = kCable;
        if (state.view.color_cables_by_tension && cm.motor >= 0 && k > 0 && shown->controls.rows() >= k) {
          const double u = shown->controls(k - 1, cm.motor);
          const double gamma = cable_deformation(*m, c, x, u);  // > 0 taut, < 0 slack
          col = gamma >= 0 ? sequential(0.35 + 0.65 * std::min(1.0, cm.spring.stiffness * gamma / 1.0)) : Color{0.4f, 0.6f, 1.0f, 1};
        }
        L.tube(poly, 7e-4 * w, {col});
        // a co-design's cables are the run's, not the design's: their points marked green
        if (in.candidate_cables)
          for (const Eigen::Vector3d& p : poly) L.point(p, kCableCandidate);
      }
    } else if (body && in.candidate_cables) {
      // a co-design's cables where it has moved them (green), the design's own thin and grey
      for (const auto& poly : *in.candidate_cables) {
        L.tube(poly, 8e-4 * w, {kCableCandidate});
        for (const Eigen::Vector3d& p : poly) L.point(p, kCableCandidate);
      }
      for (const auto& cable : doc.spec().cables) {
        std::vector<Eigen::Vector3d> poly;
        for (const auto& p : cable.points)
          if (p.triangle >= 0 && p.triangle < surface.rows())
            poly.push_back(surface_point_position(surface, p.triangle, p.barycentric, x));
        L.tube(poly, 3e-4 * w, {kCableReplaced});
      }
    } else if (body) {
      for (int c = 0; c < static_cast<int>(doc.spec().cables.size()); ++c) {
        const auto& pts = doc.spec().cables[c].points;
        std::vector<Eigen::Vector3d> poly;
        for (const auto& p : pts)
          if (p.triangle >= 0 && p.triangle < surface.rows())
            poly.push_back(surface_point_position(surface, p.triangle, p.barycentric, x));
        const bool sel = c == state.selection.cable;
        L.tube(poly, (sel ? 9e-4 : 7e-4) * w, {sel ? kCableSelected : kCable});
        if (sel)
          for (size_t i = 0; i < poly.size(); ++i)
            L.point(poly[i], static_cast<int>(i) == state.selection.point ? Color{1, 0.3f, 0.1f, 1} : Color{1, 1, 1, 1});
      }
    }
  }

  // markers: the shown motion's (orange) with the tracked ones at this time (green) and the
  // error between them; else the design's at rest (the selected one larger)
  if (m && !m->markers.empty()) {
    const int k = std::clamp<int>(frame, 0, static_cast<int>(shown->best->states.size()) - 1);
    const MarkerComparison cmp = compare_markers(*m, x, k, in.tracking);
    for (size_t i = 0; i < cmp.simulated.size(); ++i) {
      L.sphere(cmp.simulated[i], 1.6e-3 * w, kMarkerSimulated);
      if (cmp.tracked[i]) {
        L.sphere(*cmp.tracked[i], 1.6e-3 * w, kMarkerTracked);
        L.line(cmp.simulated[i], *cmp.tracked[i], kMarkerTracked);
      }
    }
  } else if (body && !m) {
    for (int i = 0; i < static_cast<int>(doc.spec().markers.size()); ++i) {
      const auto& p = doc.spec().markers[i].position;
      const bool sel = i == state.selection.marker;
      L.sphere({p[0], p[1], p[2]}, (sel ? 2.2e-3 : 1.6e-3) * w, sel ? kMarkerSelected : kMarkerSimulated);
    }
  }

  // the target path and the COM path
  const auto lift = [w](Eigen::Vector3d p) { p.y() = std::max(p.y(), 0.0) + 1e-4 * w; return p; };
  if (shown && !shown->targets.empty()) {
    std::vector<Eigen::Vector3d> t;
    for (const auto& p : shown->targets) t.push_back(lift({p.x(), 0, p.z()}));
    L.tube(t, 5e-4 * w, {kTarget});
    std::vector<Eigen::Vector3d> c;
    const int k = std::clamp<int>(frame, 0, static_cast<int>(shown->best->states.size()) - 1);
    for (int i = 0; i <= k; ++i) {
      const Eigen::Vector3d com = center_of_mass(*shown->model, shown->best->states[i]);
      c.push_back(lift({com.x(), 0, com.z()}));
    }
    if (c.size() > 1) L.tube(c, 6e-4 * w, {kCom});
  } else {
    const GaitSettings g = selected_gait(doc, state.selection);
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    if (in.design_model) com = center_of_mass(*in.design_model, in.design_model->rest_positions());
    else if (body) com = body->tets.nodes.colwise().mean().transpose();
    if (body) {
      const auto targets = target_com(g.target, com, g.timing, doc.spec().simulation.time_step);
      std::vector<Eigen::Vector3d> t{lift({com.x(), 0, com.z()})};
      for (const auto& p : targets) t.push_back(lift({p.x(), 0, p.z()}));
      L.tube(t, 5e-4 * w, {kTarget});
      if (g.target.kind == TargetPath::Kind::kPolyline)
        for (const auto& p : g.target.polyline) L.point(lift({com.x() + p.x(), 0, com.z() + p.y()}), kTarget);
    }
  }
}

}  // namespace sinew::ui
