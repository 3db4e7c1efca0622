// The viewport: the scene (ground, body, cables, paths, handles), the camera's
// mouse controls and the tools' clicks (route a cable on the surface, draw the
// target path on the ground, box-select the motor nodes).
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <stb_image_write.h>

#include "energy/cable.hpp"
#include "mesh/surface_query.hpp"
#include "ui/editor.hpp"

namespace sinew::ui {
namespace {

const Color kBody{0.93f, 0.62f, 0.32f, 1.0f};
const Color kBodyEdit{0.85f, 0.80f, 0.72f, 1.0f};
const Color kImported{0.55f, 0.70f, 0.90f, 1.0f};
const Color kCable{0.15f, 0.55f, 0.95f, 1.0f};
const Color kCableSelected{1.0f, 0.85f, 0.1f, 1.0f};
const Color kTarget{0.1f, 0.8f, 0.3f, 1.0f};
const Color kCom{0.95f, 0.2f, 0.6f, 1.0f};
const Color kGrid{0.45f, 0.47f, 0.52f, 1.0f};
const Color kProblem{1.0f, 0.15f, 0.1f, 1.0f};

Eigen::Vector3d node(const Eigen::VectorXd& x, int i) { return x.segment<3>(3 * i); }

// Green strain magnitude |E|_F of each tet at positions x
std::vector<double> tet_strain(const Model& m, const Eigen::VectorXd& x) {
  std::vector<double> out(m.mesh.tets.rows());
  for (Eigen::Index t = 0; t < m.mesh.tets.rows(); ++t) {
    Eigen::Matrix3d Ds;
    for (int c = 0; c < 3; ++c) Ds.col(c) = node(x, m.mesh.tets(t, c + 1)) - node(x, m.mesh.tets(t, 0));
    const Eigen::Matrix3d F = Ds * m.rest_shape_inverse[t];
    out[t] = 0.5 * (F.transpose() * F - Eigen::Matrix3d::Identity()).norm();
  }
  return out;
}

}  // namespace

Eigen::Matrix4d Editor::world_transform() const {
  // an incline rising along +x is gravity rotated about +z; show it as the ground tilted instead
  double incline = doc_.spec().ground.incline_deg;
  if (const OptimizationSnapshot* s = shown_result()) {
    const Eigen::Vector3d g = s->model->gravity.normalized();
    incline = std::atan2(-g.x(), -g.y()) * 180 / M_PI;
  } else {
    const auto& gaits = doc_.gaits();
    if (auto it = gaits.find(gait_name_); it != gaits.end()) incline = it->second.incline_deg;
  }
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = Eigen::AngleAxisd(incline * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return m;
}

void Editor::frame_robot() {
  Eigen::Vector3d lo, hi;
  if (doc_.mesh()) {
    lo = doc_.mesh()->tets.nodes.colwise().minCoeff();
    hi = doc_.mesh()->tets.nodes.colwise().maxCoeff();
  } else if (imported_) {
    lo = imported_->vertices.colwise().minCoeff();
    hi = imported_->vertices.colwise().maxCoeff();
  } else {
    return;
  }
  // leave room for the path ahead of the robot
  const double len = (hi - lo).norm();
  hi.x() += 0.6 * len;
  camera_.frame(lo, hi);
}

bool Editor::pick_surface(double px, double py, CablePoint& out, Eigen::Vector3d& world) const {
  if (!doc_.mesh()) return false;
  const ImGuiIO& io = ImGui::GetIO();
  Eigen::Vector3d o, d;
  camera_.ray(px, py, io.DisplaySize.x, io.DisplaySize.y, o, d);
  // into the robot's frame (the world transform is a rotation)
  const Eigen::Matrix3d R = world_transform().block<3, 3>(0, 0);
  const auto hit = ray_cast_surface(doc_.mesh()->tets.nodes, doc_.mesh()->surface, R.transpose() * o, R.transpose() * d);
  if (!hit) return false;
  out.triangle = hit->triangle;
  out.barycentric = hit->barycentric;
  world = hit->position;
  return true;
}

bool Editor::pick_ground(double px, double py, Eigen::Vector3d& world) const {
  const ImGuiIO& io = ImGui::GetIO();
  Eigen::Vector3d o, d;
  camera_.ray(px, py, io.DisplaySize.x, io.DisplaySize.y, o, d);
  const Eigen::Matrix3d R = world_transform().block<3, 3>(0, 0);
  o = R.transpose() * o;
  d = R.transpose() * d;
  if (std::abs(d.y()) < 1e-9) return false;
  const double t = -o.y() / d.y();
  if (t <= 0) return false;
  world = o + t * d;
  return true;
}

void Editor::handle_viewport_input(int width, int height) {
  (void)width;
  (void)height;
  ImGuiIO& io = ImGui::GetIO();
  const double W = io.DisplaySize.x, H = io.DisplaySize.y;
  const Eigen::Vector2d mouse(io.MousePos.x, io.MousePos.y);
  const bool over_ui = io.WantCaptureMouse;
  // camera: right drag orbits, middle drag (or shift + right) pans, the wheel zooms; left drag in Navigate orbits
  if (!over_ui || dragging_point_ >= 0 || box_selecting_) {
    if (io.MouseWheel != 0 && !over_ui) camera_.zoom(io.MouseWheel);
    const bool pan = ImGui::IsMouseDragging(2) || (ImGui::IsMouseDragging(1) && io.KeyShift);
    if (pan) camera_.pan(io.MouseDelta.x, io.MouseDelta.y, H);
    else if (ImGui::IsMouseDragging(1) || (tool_ == Tool::kNavigate && ImGui::IsMouseDragging(0)))
      camera_.orbit(io.MouseDelta.x, io.MouseDelta.y);
  }
  const Eigen::Matrix4d VP = camera_.projection(W / std::max(H, 1.0)) * camera_.view() * world_transform();
  auto to_screen = [&](const Eigen::Vector3d& p, Eigen::Vector2d& px) {
    const Eigen::Vector4d c = VP * p.homogeneous();
    if (c.w() <= 0) return false;
    px = {(c.x() / c.w() + 1) * 0.5 * W, (1 - c.y() / c.w()) * 0.5 * H};
    return true;
  };

  const auto& spec = doc_.spec();
  const bool have_cable = selected_cable_ >= 0 && selected_cable_ < static_cast<int>(spec.cables.size());
  if (tool_ == Tool::kRouteCable && doc_.mesh()) {
    if (!over_ui && ImGui::IsMouseClicked(0)) {
      // a press near a point of the selected cable grabs it; elsewhere on the body adds a point
      dragging_point_ = -1;
      if (have_cable) {
        const auto& pts = spec.cables[selected_cable_].points;
        const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(doc_.mesh()->tets.nodes.data(), doc_.mesh()->tets.nodes.size());
        for (size_t i = 0; i < pts.size(); ++i) {
          const Eigen::Vector3d p = surface_point_position(doc_.mesh()->surface, pts[i].triangle, pts[i].barycentric, x);
          Eigen::Vector2d px;
          if (to_screen(p, px) && (px - mouse).norm() < 9) {
            dragging_point_ = static_cast<int>(i);
            selected_point_ = static_cast<int>(i);
          }
        }
      }
      if (dragging_point_ < 0) {
        CablePoint cp;
        Eigen::Vector3d w;
        if (pick_surface(mouse.x(), mouse.y(), cp, w)) {
          int c = selected_cable_;
          if (!have_cable) {
            c = static_cast<int>(spec.cables.size());
            doc_.edit("New cable", [&](RobotSpec& s) {
              CableSpec cable;
              cable.name = std::string("cable") + std::to_string(c);
              s.cables.push_back(cable);
            }, 0);
            selected_cable_ = c;
          }
          // a selected point gets its new neighbour right after it; otherwise the end grows
          const int at = selected_point_ >= 0 && selected_point_ < static_cast<int>(doc_.spec().cables[c].points.size())
                             ? selected_point_ + 1
                             : static_cast<int>(doc_.spec().cables[c].points.size());
          doc_.edit("Add cable point", [&](RobotSpec& s) { s.cables[c].points.insert(s.cables[c].points.begin() + at, cp); }, 0);
          selected_point_ = at;
        }
      }
    }
    if (dragging_point_ >= 0 && ImGui::IsMouseDown(0) && have_cable) {
      if (io.MouseDelta.x != 0 || io.MouseDelta.y != 0) {
        CablePoint cp;
        Eigen::Vector3d w;
        if (pick_surface(mouse.x(), mouse.y(), cp, w)) {
          const int c = selected_cable_, i = dragging_point_;
          if (i < static_cast<int>(spec.cables[c].points.size()))
            doc_.edit("Move cable point", [&](RobotSpec& s) { s.cables[c].points[i] = cp; });
        }
      }
    }
    if (!ImGui::IsMouseDown(0)) dragging_point_ = -1;
  }

  if (tool_ == Tool::kDrawPath && !over_ui && ImGui::IsMouseClicked(0)) {
    Eigen::Vector3d w;
    if (pick_ground(mouse.x(), mouse.y(), w)) {
      GaitSettings g = selected_gait();
      // points are offsets from the rest COM in the ground plane; the first click starts a new path
      Eigen::Vector3d com = Eigen::Vector3d::Zero();
      if (design_model_) com = center_of_mass(*design_model_, design_model_->rest_positions());
      else if (doc_.mesh()) com = doc_.mesh()->tets.nodes.colwise().mean().transpose();
      // the path starts at the rest COM
      if (g.target.kind != TargetPath::Kind::kPolyline || g.target.polyline.empty())
        g.target.polyline.assign(1, Eigen::Vector2d::Zero());
      g.target.kind = TargetPath::Kind::kPolyline;
      g.target.polyline.emplace_back(w.x() - com.x(), w.z() - com.z());
      if (auto st = doc_.set_gait(g, "Add path point"); !st) log(st.error().message, true);
    }
  }

  if (tool_ == Tool::kSelectNodes && doc_.mesh()) {
    if (!over_ui && ImGui::IsMouseClicked(0)) {
      box_selecting_ = true;
      box_start_ = box_end_ = mouse;
    }
    if (box_selecting_) {
      box_end_ = mouse;
      ImGui::GetForegroundDrawList()->AddRect(ImVec2(float(std::min(box_start_.x(), box_end_.x())), float(std::min(box_start_.y(), box_end_.y()))),
                                              ImVec2(float(std::max(box_start_.x(), box_end_.x())), float(std::max(box_start_.y(), box_end_.y()))),
                                              IM_COL32(255, 220, 40, 255), 0, 0, 2);
      if (!ImGui::IsMouseDown(0)) {
        box_selecting_ = false;
        const Eigen::Vector2d lo = box_start_.cwiseMin(box_end_), hi = box_start_.cwiseMax(box_end_);
        std::vector<int> nodes;
        const auto& N = doc_.mesh()->tets.nodes;
        for (Eigen::Index i = 0; i < N.rows(); ++i) {
          Eigen::Vector2d px;
          if (to_screen(N.row(i).transpose(), px) && (px.array() >= lo.array()).all() && (px.array() <= hi.array()).all())
            nodes.push_back(static_cast<int>(i));
        }
        if ((hi - lo).norm() > 3) {
          const bool add = io.KeyShift;
          doc_.edit("Select motor nodes", [&](RobotSpec& s) {
            if (!add) s.motor_mass.nodes.clear();
            for (int n : nodes) s.motor_mass.nodes.push_back(n);
            std::sort(s.motor_mass.nodes.begin(), s.motor_mass.nodes.end());
            s.motor_mass.nodes.erase(std::unique(s.motor_mass.nodes.begin(), s.motor_mass.nodes.end()), s.motor_mass.nodes.end());
          }, 0);
          log(std::to_string(doc_.spec().motor_mass.nodes.size()) + " nodes carry the motor assembly");
        }
      }
    }
  }
  probe_.camera(camera_.view(), camera_.projection(W / std::max(H, 1.0)), world_transform(), int(W), int(H));
}

void Editor::build_scene(DrawList& L) {
  L.clear();
  const OptimizationSnapshot* shown = shown_result();
  // the motion is shown when there is one and no cable is being routed
  const bool show_motion = shown && tool_ != Tool::kRouteCable && tool_ != Tool::kSelectNodes;

  // ground: a grid in the robot's frame (tilted by the world transform)
  {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    double extent = 0.3;
    if (doc_.mesh()) {
      c = doc_.mesh()->tets.nodes.colwise().mean().transpose();
      extent = std::max(0.3, 4 * (doc_.mesh()->tets.nodes.colwise().maxCoeff() - doc_.mesh()->tets.nodes.colwise().minCoeff()).norm());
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

  // the imported surface that is not meshed yet, with its open and non-manifold edges
  if (imported_ && !show_motion) {
    const auto& V = imported_->vertices;
    const auto& F = imported_->triangles;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      L.triangle(V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(), V.row(F(f, 2)).transpose(), kImported);
    std::map<std::pair<int, int>, int> uses;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int e = 0; e < 3; ++e) {
        const int a = F(f, e), b = F(f, (e + 1) % 3);
        ++uses[{std::min(a, b), std::max(a, b)}];
      }
    for (const auto& [e, count] : uses)
      if (count != 2) L.tube({V.row(e.first).transpose(), V.row(e.second).transpose()}, 4e-4, {kProblem}, false);
  }

  // body: the shown motion's frame, or the design at rest
  const Model* m = show_motion ? shown->model.get() : nullptr;
  const BodyMesh* body = doc_.mesh().get();
  Eigen::VectorXd x;
  RowMatrixX3i surface;
  if (m) {
    x = shown->best->states[std::clamp<size_t>(frame_, 0, shown->best->states.size() - 1)];
    surface = m->surface;
  } else if (body) {
    x = Eigen::Map<const Eigen::VectorXd>(body->tets.nodes.data(), body->tets.nodes.size());
    surface = body->surface;
  }
  if (x.size() > 0) {
    const TetMesh& tets = m ? m->mesh : body->tets;
    std::vector<double> node_strain;
    if (m && coloring_ == BodyColoring::kStrain) {
      const auto ts = tet_strain(*m, x);
      node_strain.assign(m->num_nodes(), 0.0);
      std::vector<int> count(m->num_nodes(), 0);
      for (Eigen::Index t = 0; t < tets.tets.rows(); ++t)
        for (int c = 0; c < 4; ++c) {
          node_strain[tets.tets(t, c)] += ts[t];
          ++count[tets.tets(t, c)];
        }
      for (int i = 0; i < m->num_nodes(); ++i) node_strain[i] /= std::max(count[i], 1);
    }
    auto color_of = [&](int a, int b, int c) {
      if (node_strain.empty()) return m ? kBody : kBodyEdit;
      const double s = (node_strain[a] + node_strain[b] + node_strain[c]) / 3;
      return diverging(std::min(1.0, s / 0.15));
    };
    if (show_cut_ || show_tets_) {
      // cut-away: only tets whose centroid is below the cut (along z, the robot's width), with their faces
      const double zlo = tets.nodes.col(2).minCoeff(), zhi = tets.nodes.col(2).maxCoeff();
      const double zc = show_cut_ ? zlo + cut_height_ * (zhi - zlo) : 1e30;
      for (Eigen::Index t = 0; t < tets.tets.rows(); ++t) {
        Eigen::Vector3d cen = Eigen::Vector3d::Zero();
        for (int c = 0; c < 4; ++c) cen += node(x, tets.tets(t, c)) / 4;
        if (cen.z() > zc) continue;
        static const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
        for (const auto& f : faces) {
          const int a = tets.tets(t, f[0]), b = tets.tets(t, f[1]), c = tets.tets(t, f[2]);
          if (!show_tets_) L.triangle(node(x, a), node(x, b), node(x, c), color_of(a, b, c));
          L.line(node(x, a), node(x, b), {0.2f, 0.2f, 0.25f, 1});
          L.line(node(x, b), node(x, c), {0.2f, 0.2f, 0.25f, 1});
          L.line(node(x, c), node(x, a), {0.2f, 0.2f, 0.25f, 1});
        }
      }
    } else {
      for (Eigen::Index f = 0; f < surface.rows(); ++f) {
        const int a = surface(f, 0), b = surface(f, 1), c = surface(f, 2);
        L.triangle(node(x, a), node(x, b), node(x, c), color_of(a, b, c));
      }
    }
    // motor-assembly nodes
    if (!m && design_model_ && design_model_->num_nodes() == tets.nodes.rows())
      for (int n : design_model_->motor_nodes) L.marker(node(x, n), {0.95f, 0.85f, 0.2f, 1});

    // cables: the motion's, coloured by tension (red) or slack (blue); else the design's
    if (m) {
      const int k = std::clamp<int>(frame_, 0, static_cast<int>(shown->best->states.size()) - 1);
      for (int c = 0; c < static_cast<int>(m->cables.size()); ++c) {
        std::vector<Eigen::Vector3d> poly;
        const auto& cm = m->cables[c];
        for (size_t p = 0; p < cm.point_nodes.size(); ++p) {
          Eigen::Vector3d q = Eigen::Vector3d::Zero();
          for (int j = 0; j < 3; ++j) q += cm.point_weights[p][j] * node(x, cm.point_nodes[p][j]);
          poly.push_back(q);
        }
        Color col = kCable;
        if (color_cables_by_tension_ && cm.motor >= 0 && k > 0 && shown->controls.rows() >= k) {
          const double u = shown->controls(k - 1, cm.motor);
          const double gamma = cable_deformation(*m, c, x, u);  // > 0 taut, < 0 slack
          col = gamma >= 0 ? sequential(0.35 + 0.65 * std::min(1.0, cm.spring.stiffness * gamma / 1.0)) : Color{0.4f, 0.6f, 1.0f, 1};
        }
        L.tube(poly, 7e-4, {col});
      }
    } else if (body) {
      for (int c = 0; c < static_cast<int>(doc_.spec().cables.size()); ++c) {
        const auto& pts = doc_.spec().cables[c].points;
        std::vector<Eigen::Vector3d> poly;
        for (const auto& p : pts)
          if (p.triangle >= 0 && p.triangle < surface.rows())
            poly.push_back(surface_point_position(surface, p.triangle, p.barycentric, x));
        const bool sel = c == selected_cable_;
        L.tube(poly, sel ? 9e-4 : 7e-4, {sel ? kCableSelected : kCable});
        if (sel)
          for (size_t i = 0; i < poly.size(); ++i)
            L.point(poly[i], static_cast<int>(i) == selected_point_ ? Color{1, 0.3f, 0.1f, 1} : Color{1, 1, 1, 1});
      }
    }
  }

  // the target path and the COM path
  const auto lift = [](Eigen::Vector3d p) { p.y() = std::max(p.y(), 0.0) + 1e-4; return p; };
  if (shown && !shown->targets.empty()) {
    std::vector<Eigen::Vector3d> t;
    for (const auto& p : shown->targets) t.push_back(lift({p.x(), 0, p.z()}));
    L.tube(t, 5e-4, {kTarget});
    std::vector<Eigen::Vector3d> c;
    const int k = std::clamp<int>(frame_, 0, static_cast<int>(shown->best->states.size()) - 1);
    for (int i = 0; i <= k; ++i) {
      const Eigen::Vector3d com = center_of_mass(*shown->model, shown->best->states[i]);
      c.push_back(lift({com.x(), 0, com.z()}));
    }
    if (c.size() > 1) L.tube(c, 6e-4, {kCom});
  } else {
    const GaitSettings g = selected_gait();
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    if (design_model_) com = center_of_mass(*design_model_, design_model_->rest_positions());
    else if (body) com = body->tets.nodes.colwise().mean().transpose();
    if (body) {
      const auto targets = target_com(g.target, com, g.timing, doc_.spec().simulation.time_step);
      std::vector<Eigen::Vector3d> t{lift({com.x(), 0, com.z()})};
      for (const auto& p : targets) t.push_back(lift({p.x(), 0, p.z()}));
      L.tube(t, 5e-4, {kTarget});
      if (g.target.kind == TargetPath::Kind::kPolyline)
        for (const auto& p : g.target.polyline) L.point(lift({com.x() + p.x(), 0, com.z() + p.y()}), kTarget);
    }
  }
}

void Editor::render_viewport(int fb_w, int fb_h) {
  glViewport(0, 0, fb_w, fb_h);
  glClearColor(0.16f, 0.17f, 0.20f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  build_scene(scene_);
  const Eigen::Matrix4d vp = camera_.projection(double(fb_w) / std::max(fb_h, 1)) * camera_.view();
  renderer_.draw(scene_, vp, world_transform());
}

void Editor::after_render(int fb_w, int fb_h) {
  if (screenshot_path_.empty()) return;
  std::vector<unsigned char> px(static_cast<size_t>(fb_w) * fb_h * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, fb_w, fb_h, GL_RGB, GL_UNSIGNED_BYTE, px.data());
  stbi_flip_vertically_on_write(1);
  if (stbi_write_png(screenshot_path_.c_str(), fb_w, fb_h, 3, px.data(), fb_w * 3))
    log("screenshot " + screenshot_path_);
  else
    log("could not write the screenshot " + screenshot_path_ + " (is the folder writable?)", true);
  screenshot_path_.clear();
}

}  // namespace sinew::ui
