// The viewport's mouse (ui/viewport.hpp): the camera (right drag orbits, middle
// or Shift + right drag pans, the wheel zooms) and the tools' clicks: route a
// cable on the surface, draw the target path on the ground, box-select the
// motor nodes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <imgui.h>

#include "mesh/surface_query.hpp"
#include "ui/panels/panels.hpp"
#include "ui/viewport.hpp"

namespace sinew::ui {

Eigen::Matrix4d world_transform(const Document& doc, const Selection& selection, const OptimizationSnapshot* shown) {
  // an incline rising along +x is gravity rotated about +z; show it as the ground tilted instead
  double incline = doc.spec().ground.incline_deg;
  if (shown) {
    const Eigen::Vector3d g = shown->model->gravity.normalized();
    incline = std::atan2(-g.x(), -g.y()) * 180 / M_PI;
  } else {
    const auto& gaits = doc.gaits();
    if (auto it = gaits.find(selection.gait); it != gaits.end()) incline = it->second.incline_deg;
  }
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = Eigen::AngleAxisd(incline * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return m;
}

void frame_robot(Camera& camera, const Document& doc, const SurfaceMesh* imported) {
  Eigen::Vector3d lo, hi;
  if (imported) {  // a surface not meshed yet (or at a new scale) is what is shown
    lo = imported->vertices.colwise().minCoeff();
    hi = imported->vertices.colwise().maxCoeff();
  } else if (doc.mesh()) {
    lo = doc.mesh()->tets.nodes.colwise().minCoeff();
    hi = doc.mesh()->tets.nodes.colwise().maxCoeff();
  } else {
    return;
  }
  // leave room for the path ahead of the robot
  const double len = (hi - lo).norm();
  hi.x() += 0.6 * len;
  camera.frame(lo, hi);
}

namespace {

// the body's surface under pixel (px, py): the cable point there and its position
bool pick_surface(const Camera& camera, const Document& doc, const Eigen::Matrix4d& world_from_robot, double px,
                  double py, CablePoint& out, Eigen::Vector3d& world) {
  if (!doc.mesh()) return false;
  const ImGuiIO& io = ImGui::GetIO();
  Eigen::Vector3d o, d;
  camera.ray(px, py, io.DisplaySize.x, io.DisplaySize.y, o, d);
  // into the robot's frame (the world transform is a rotation)
  const Eigen::Matrix3d R = world_from_robot.block<3, 3>(0, 0);
  const auto hit = ray_cast_surface(doc.mesh()->tets.nodes, doc.mesh()->surface, R.transpose() * o, R.transpose() * d);
  if (!hit) return false;
  // a cable point is stored by its position (it survives re-meshing); the triangle is where it binds now
  out.position = std::array<double, 3>{hit->position.x(), hit->position.y(), hit->position.z()};
  out.triangle = hit->triangle;
  out.barycentric = hit->barycentric;
  world = hit->position;
  return true;
}

// the point of the ground plane (robot frame) under pixel (px, py)
bool pick_ground(const Camera& camera, const Eigen::Matrix4d& world_from_robot, double px, double py,
                 Eigen::Vector3d& world) {
  const ImGuiIO& io = ImGui::GetIO();
  Eigen::Vector3d o, d;
  camera.ray(px, py, io.DisplaySize.x, io.DisplaySize.y, o, d);
  const Eigen::Matrix3d R = world_from_robot.block<3, 3>(0, 0);
  o = R.transpose() * o;
  d = R.transpose() * d;
  if (std::abs(d.y()) < 1e-9) return false;
  const double t = -o.y() / d.y();
  if (t <= 0) return false;
  world = o + t * d;
  return true;
}

// a motion is shown instead of the design (the scene's rule), so the design's markers are not
bool shown_only_motion(const SceneInput& in) { return shows_motion(in.state, in.shown); }

}  // namespace

bool shows_motion(const EditorState& state, const OptimizationSnapshot* shown) {
  if (!shown || !shown->best || shown->best->states.empty() || !shown->model) return false;
  const bool edits_body = state.tool == Tool::kRouteCable || state.tool == Tool::kSelectNodes || state.tool == Tool::kPlaceMarker;
  return !edits_body || state.playback.playing || state.playback.frame > 0;
}

namespace {
const Eigen::Vector2f kLabelOffset(7, -7);  // a label's place beside its point, before spreading [px]
}  // namespace

std::vector<Eigen::Vector2f> spread_labels(const std::vector<ScreenLabel>& labels) {
  std::vector<Eigen::Vector2f> placed;
  placed.reserve(labels.size());
  auto overlaps = [&](const Eigen::Vector2f& p, const Eigen::Vector2f& size) {
    for (size_t j = 0; j < placed.size(); ++j) {
      const Eigen::Vector2f& q = placed[j];
      const Eigen::Vector2f& qs = labels[j].size;
      if (p.x() < q.x() + qs.x() && q.x() < p.x() + size.x() && p.y() < q.y() + qs.y() && q.y() < p.y() + size.y())
        return true;
    }
    return false;
  };
  for (const ScreenLabel& l : labels) {
    const Eigen::Vector2f home = l.anchor + kLabelOffset;
    Eigen::Vector2f at = home;
    for (int step = 1; step <= 16 && overlaps(at, l.size); ++step) {  // below, above, two below, ...
      const float lines = static_cast<float>((step + 1) / 2) * (step % 2 ? 1.0f : -1.0f);
      at = home + Eigen::Vector2f(0, lines * l.size.y());
    }
    placed.push_back(at);
  }
  return placed;
}

void draw_marker_labels(const Camera& camera, const Eigen::Matrix4d& world, const SceneInput& in) {
  const ImGuiIO& io = ImGui::GetIO();
  const double W = io.DisplaySize.x, H = io.DisplaySize.y;
  const Eigen::Matrix4d VP = camera.projection(W / std::max(H, 1.0)) * camera.view() * world;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  struct Pending {
    std::string text;
    ImU32 color;
  };
  std::vector<ScreenLabel> boxes;
  std::vector<Pending> pending;
  const auto label = [&](const Eigen::Vector3d& p, const std::string& text, ImU32 color) {
    const Eigen::Vector4d c = VP * p.homogeneous();
    if (c.w() <= 0) return;
    const Eigen::Vector2f px(static_cast<float>((c.x() / c.w() + 1) * 0.5 * W), static_cast<float>((1 - c.y() / c.w()) * 0.5 * H));
    const ImVec2 size = ImGui::CalcTextSize(text.c_str());
    boxes.push_back({px, Eigen::Vector2f(size.x + 2, size.y)});
    pending.push_back({text, color});
  };
  const OptimizationSnapshot* shown = in.shown;
  const bool motion = shows_motion(in.state, shown) && !shown->model->markers.empty();
  if (motion) {
    const int k = std::clamp<int>(in.state.playback.frame, 0, static_cast<int>(shown->best->states.size()) - 1);
    const MarkerComparison cmp = compare_markers(*shown->model, shown->best->states[k], k, in.tracking);
    for (size_t i = 0; i < cmp.simulated.size(); ++i) {
      std::string text = shown->model->markers[i].name;
      if (cmp.tracked[i]) {
        char e[32];
        std::snprintf(e, sizeof e, " %.1f mm", (*cmp.tracked[i] - cmp.simulated[i]).norm() * 1e3);
        text += e;
      }
      label(cmp.simulated[i], text, IM_COL32(255, 190, 120, 255));
    }
  } else if (in.doc.mesh() && !shown_only_motion(in)) {
    const auto& markers = in.doc.spec().markers;
    for (int i = 0; i < static_cast<int>(markers.size()); ++i) {
      const auto& p = markers[i].position;
      label({p[0], p[1], p[2]}, markers[i].name, i == in.state.selection.marker ? IM_COL32(255, 235, 80, 255) : IM_COL32(255, 190, 120, 255));
    }
  }
  // apart, each with a thin line back to its marker when it had to move
  const std::vector<Eigen::Vector2f> at = spread_labels(boxes);
  for (size_t i = 0; i < at.size(); ++i) {
    const ImVec2 px(at[i].x(), at[i].y());
    const Eigen::Vector2f home = boxes[i].anchor + kLabelOffset;
    if ((at[i] - home).norm() > 0.5f)
      dl->AddLine(ImVec2(boxes[i].anchor.x(), boxes[i].anchor.y()), ImVec2(px.x, px.y + 0.5f * boxes[i].size.y()),
                  IM_COL32(255, 190, 120, 140));
    dl->AddText(ImVec2(px.x + 1, px.y + 1), IM_COL32(0, 0, 0, 200), pending[i].text.c_str());
    dl->AddText(px, pending[i].color, pending[i].text.c_str());
  }
}

void handle_viewport_input(Camera& camera, Document& doc, EditorState& state, const Model* design_model,
                           const Eigen::Matrix4d& world, Probe& probe, Log& log) {
  Tool& tool = state.tool;
  Selection& sel = state.selection;
  ViewportDrag& drag = state.drag;
  const std::uint64_t revision_before = doc.revision();
  ImGuiIO& io = ImGui::GetIO();
  const double W = io.DisplaySize.x, H = io.DisplaySize.y;
  const Eigen::Vector2d mouse(io.MousePos.x, io.MousePos.y);
  const bool over_ui = io.WantCaptureMouse;
  // camera: right drag orbits, middle drag (or shift + right) pans, the wheel zooms; left drag in Navigate orbits
  if (!over_ui || drag.cable_point >= 0 || drag.box) {
    if (io.MouseWheel != 0 && !over_ui) camera.zoom(io.MouseWheel);
    const bool pan = ImGui::IsMouseDragging(2) || (ImGui::IsMouseDragging(1) && io.KeyShift);
    if (pan) camera.pan(io.MouseDelta.x, io.MouseDelta.y, H);
    else if (ImGui::IsMouseDragging(1) || (tool == Tool::kNavigate && ImGui::IsMouseDragging(0)))
      camera.orbit(io.MouseDelta.x, io.MouseDelta.y);
  }
  const Eigen::Matrix4d VP = camera.projection(W / std::max(H, 1.0)) * camera.view() * world;
  auto to_screen = [&](const Eigen::Vector3d& p, Eigen::Vector2d& px) {
    const Eigen::Vector4d c = VP * p.homogeneous();
    if (c.w() <= 0) return false;
    px = {(c.x() / c.w() + 1) * 0.5 * W, (1 - c.y() / c.w()) * 0.5 * H};
    return true;
  };

  const auto& spec = doc.spec();
  const bool have_cable = sel.cable >= 0 && sel.cable < static_cast<int>(spec.cables.size());
  if (tool == Tool::kRouteCable && doc.mesh()) {
    if (!over_ui && ImGui::IsMouseClicked(0)) {
      // a press near a point of the selected cable grabs it; one on the cable's tube between two
      // points inserts a point there; elsewhere on the body adds a point
      drag.cable_point = -1;
      int insert_after = -1;        // the segment (from point i to i + 1) under the mouse
      Eigen::Vector3d on_tube = Eigen::Vector3d::Zero();
      if (have_cable) {
        const auto& pts = spec.cables[sel.cable].points;
        const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(doc.mesh()->tets.nodes.data(), doc.mesh()->tets.nodes.size());
        const int F = static_cast<int>(doc.mesh()->surface.rows());
        std::vector<Eigen::Vector3d> p(pts.size());
        std::vector<char> seen(pts.size(), 0);
        std::vector<Eigen::Vector2d> px(pts.size());
        double nearest = 9;  // [px]
        for (size_t i = 0; i < pts.size(); ++i) {
          if (pts[i].triangle < 0 || pts[i].triangle >= F) continue;
          p[i] = surface_point_position(doc.mesh()->surface, pts[i].triangle, pts[i].barycentric, x);
          seen[i] = to_screen(p[i], px[i]);
          if (seen[i] && (px[i] - mouse).norm() < nearest) {
            nearest = (px[i] - mouse).norm();
            drag.cable_point = static_cast<int>(i);
            sel.point = static_cast<int>(i);
          }
        }
        double nearest_tube = 6;  // [px] about the tube's drawn half-width and a little
        for (size_t i = 0; drag.cable_point < 0 && i + 1 < pts.size(); ++i) {
          if (!seen[i] || !seen[i + 1]) continue;
          const Eigen::Vector2d ab = px[i + 1] - px[i];
          const double L2 = ab.squaredNorm();
          const double t = L2 > 0 ? std::clamp((mouse - px[i]).dot(ab) / L2, 0.0, 1.0) : 0.0;
          const double d = (px[i] + t * ab - mouse).norm();
          if (d < nearest_tube && t > 0 && t < 1) {
            nearest_tube = d;
            insert_after = static_cast<int>(i);
            on_tube = p[i] + t * (p[i + 1] - p[i]);
          }
        }
      }
      if (drag.cable_point < 0 && insert_after >= 0) {
        // the tube runs over the surface, or just above it: the surface point closest to it
        const SurfacePoint sp = closest_surface_point(doc.mesh()->tets.nodes, doc.mesh()->surface, on_tube);
        CablePoint cp;
        cp.position = std::array<double, 3>{sp.position.x(), sp.position.y(), sp.position.z()};
        cp.triangle = sp.triangle;
        cp.barycentric = sp.barycentric;
        const int c = sel.cable, at = insert_after + 1;
        doc.edit("Insert cable point", [&](RobotSpec& s) { s.cables[c].points.insert(s.cables[c].points.begin() + at, cp); }, 0);
        sel.point = at;
        drag.cable_point = at;  // and it can be dragged on at once
        log.add("inserted point " + std::to_string(at) + " into cable \"" + doc.spec().cables[c].name + "\"");
      } else if (drag.cable_point < 0) {
        CablePoint cp;
        Eigen::Vector3d w;
        if (!pick_surface(camera, doc, world, mouse.x(), mouse.y(), cp, w)) {
          log.add("no point added: the click hit no part of the body (zoom in on thin parts, or click on the body)");
        } else {
          int c = sel.cable;
          if (!have_cable) {
            c = static_cast<int>(spec.cables.size());
            doc.edit("New cable", [&](RobotSpec& s) {
              CableSpec cable;
              cable.name = std::string("cable") + std::to_string(c);
              s.cables.push_back(cable);
            }, 0);
            sel.cable = c;
          }
          // a selected point gets its new neighbour right after it; otherwise the end grows
          const int at = sel.point >= 0 && sel.point < static_cast<int>(doc.spec().cables[c].points.size())
                             ? sel.point + 1
                             : static_cast<int>(doc.spec().cables[c].points.size());
          doc.edit("Add cable point", [&](RobotSpec& s) { s.cables[c].points.insert(s.cables[c].points.begin() + at, cp); }, 0);
          sel.point = at;
        }
      }
    }
    if (drag.cable_point >= 0 && ImGui::IsMouseDown(0) && have_cable) {
      if (io.MouseDelta.x != 0 || io.MouseDelta.y != 0) {
        CablePoint cp;
        Eigen::Vector3d w;
        if (pick_surface(camera, doc, world, mouse.x(), mouse.y(), cp, w)) {
          const int c = sel.cable, i = drag.cable_point;
          if (i < static_cast<int>(spec.cables[c].points.size()))
            doc.edit("Move cable point", [&](RobotSpec& s) { s.cables[c].points[i] = cp; });
        }
      }
    }
    if (!ImGui::IsMouseDown(0)) drag.cable_point = -1;
  }

  // markers: a click on the body places one there (named m1, m2, ... as free), or selects the one under it
  if (tool == Tool::kPlaceMarker && doc.mesh() && !over_ui && ImGui::IsMouseClicked(0)) {
    int hit = -1;
    for (int i = 0; i < static_cast<int>(spec.markers.size()); ++i) {
      const auto& p = spec.markers[i].position;
      Eigen::Vector2d px;
      if (to_screen({p[0], p[1], p[2]}, px) && (px - mouse).norm() < 9) hit = i;
    }
    CablePoint cp;
    Eigen::Vector3d w;
    if (hit >= 0) {
      sel.marker = hit;
    } else if (pick_surface(camera, doc, world, mouse.x(), mouse.y(), cp, w)) {
      const int at = static_cast<int>(spec.markers.size());
      const std::string name = free_marker_name(spec);
      doc.edit("Add marker", [&](RobotSpec& s) { s.markers.push_back(MarkerSpec{name, {w.x(), w.y(), w.z()}}); }, 0);
      sel.marker = at;
    }
  }

  if (tool == Tool::kDrawPath && !over_ui && ImGui::IsMouseClicked(0)) {
    Eigen::Vector3d w;
    if (pick_ground(camera, world, mouse.x(), mouse.y(), w)) {
      GaitSettings g = selected_gait(doc, sel);
      // points are offsets from the rest COM in the ground plane; the first click starts a new path
      Eigen::Vector3d com = Eigen::Vector3d::Zero();
      if (design_model) com = center_of_mass(*design_model, design_model->rest_positions());
      else if (doc.mesh()) com = doc.mesh()->tets.nodes.colwise().mean().transpose();
      // the path starts at the rest COM
      if (g.target.kind != TargetPath::Kind::kPolyline || g.target.polyline.empty())
        g.target.polyline.assign(1, Eigen::Vector2d::Zero());
      g.target.kind = TargetPath::Kind::kPolyline;
      g.target.polyline.emplace_back(w.x() - com.x(), w.z() - com.z());
      if (auto st = doc.set_gait(g, "Add path point"); !st) log.add(st.error().message, true);
    }
  }

  if (tool == Tool::kSelectNodes && doc.mesh()) {
    if (!over_ui && ImGui::IsMouseClicked(0)) {
      drag.box = true;
      drag.box_start = drag.box_end = mouse;
    }
    if (drag.box) {
      drag.box_end = mouse;
      ImGui::GetForegroundDrawList()->AddRect(ImVec2(float(std::min(drag.box_start.x(), drag.box_end.x())), float(std::min(drag.box_start.y(), drag.box_end.y()))),
                                              ImVec2(float(std::max(drag.box_start.x(), drag.box_end.x())), float(std::max(drag.box_start.y(), drag.box_end.y()))),
                                              IM_COL32(255, 220, 40, 255), 0, 0, 2);
      if (!ImGui::IsMouseDown(0)) {
        drag.box = false;
        const Eigen::Vector2d lo = drag.box_start.cwiseMin(drag.box_end), hi = drag.box_start.cwiseMax(drag.box_end);
        std::vector<int> nodes;
        const auto& N = doc.mesh()->tets.nodes;
        for (Eigen::Index i = 0; i < N.rows(); ++i) {
          Eigen::Vector2d px;
          if (to_screen(N.row(i).transpose(), px) && (px.array() >= lo.array()).all() && (px.array() <= hi.array()).all())
            nodes.push_back(static_cast<int>(i));
        }
        if ((hi - lo).norm() > 3) {
          const bool add = io.KeyShift;
          doc.edit("Select motor nodes", [&](RobotSpec& s) {
            if (!add) s.motor_mass.nodes.clear();
            for (int n : nodes) s.motor_mass.nodes.push_back(n);
            std::sort(s.motor_mass.nodes.begin(), s.motor_mass.nodes.end());
            s.motor_mass.nodes.erase(std::unique(s.motor_mass.nodes.begin(), s.motor_mass.nodes.end()), s.motor_mass.nodes.end());
          }, 0);
          log.add(std::to_string(doc.spec().motor_mass.nodes.size()) + " nodes carry the motor assembly");
        }
      }
    }
  }
  // an edit with a tool: the playback goes back to its start, so the design being edited is what is seen
  if (doc.revision() != revision_before) state.playback.playing = false, state.playback.frame = 0;
  probe.camera(camera.view(), camera.projection(W / std::max(H, 1.0)), world, int(W), int(H));
}

}  // namespace sinew::ui
