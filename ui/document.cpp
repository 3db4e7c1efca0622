#include "ui/document.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "common/atomic_file.hpp"
#include "mesh/surface_query.hpp"
#include "model/compile.hpp"
#include "spec/motor_defaults.hpp"

namespace sinew::ui {
namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr size_t kUndoDepth = 200;

}  // namespace

std::shared_ptr<const BodyMesh> make_body_mesh(TetMesh tets, std::optional<SurfaceMesh> imported, bool saved,
                                               std::uint64_t source_id) {
  auto b = std::make_shared<BodyMesh>();
  b->source_id = source_id;
  b->surface = boundary_triangles(tets);
  b->quality = analyze_tets(tets);
  if (imported) b->report = analyze_surface(*imported);
  b->tets = std::move(tets);
  b->imported = std::move(imported);
  b->saved = saved;
  return b;
}

Document::Document() { spec_.name = "untitled"; }

Document Document::blank(const std::string& name) {
  Document d;
  // the paper's foam, ground and motor assembly rule, as 'mesh --out' and 'rig' give it
  // (spec/motor_defaults.hpp): the assembly follows the motor count until the designer sets it
  d.spec_ = new_design_spec(name);
  d.new_design_ = true;
  d.mark_clean();
  return d;
}

std::string result_path_beside(const std::string& robot_path) {
  const std::filesystem::path p(robot_path);
  return (p.parent_path() / (p.stem().string() + ".result.json")).string();
}

namespace {

// the result beside a robot file, and whether it was computed for the file as it is
SavedResult find_saved_result(const std::string& robot_path) {
  SavedResult out;
  out.path = result_path_beside(robot_path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(out.path, ec)) return out;
  auto rec = load_result(out.path);
  if (!rec) {
    out.problem = rec.error().message;
    return out;
  }
  auto bytes = read_file(robot_path);
  out.current = bytes && fnv1a_hex(*bytes) == rec->robot_hash;
  out.record = std::make_shared<const ResultRecord>(std::move(*rec));
  return out;
}

}  // namespace

std::string Document::title() const {
  const std::string file = path_.empty() ? std::string("unsaved") : std::filesystem::path(path_).filename().string();
  return spec_.name + " (" + file + ")" + (dirty_ ? " *" : "");
}

void Document::begin_edit(const std::string& label, double merge_seconds) {
  const double t = now_seconds();
  const bool merge = label == last_label_ && t - last_edit_time_ < merge_seconds && !undo_.empty();
  if (!merge) {
    undo_.push_back({spec_, mesh_, label});
    if (undo_.size() > kUndoDepth) undo_.erase(undo_.begin());
  }
  redo_.clear();
  last_label_ = label;
  last_edit_time_ = t;
}

void Document::end_edit() {
  // cable points given by position: where each binds on this body now (the drawing reads it)
  if (mesh_) refresh_cable_bindings(spec_, mesh_->tets, mesh_->surface);
  ++revision_;
  update_dirty();
}

void Document::mark_clean() {
  clean_spec_ = spec_;
  clean_mesh_ = mesh_;
  has_clean_ = true;
  dirty_ = false;
}

void Document::update_dirty() { dirty_ = !(has_clean_ && mesh_ == clean_mesh_ && spec_ == clean_spec_); }

std::string free_marker_name(const RobotSpec& spec) {
  for (int i = 1;; ++i) {
    const std::string name = std::string("m") + std::to_string(i);
    if (std::none_of(spec.markers.begin(), spec.markers.end(), [&](const MarkerSpec& m) { return m.name == name; })) return name;
  }
}

void Document::set_mesh(std::shared_ptr<const BodyMesh> mesh, const std::string& label, bool rebind) {
  begin_edit(label, 0);
  const std::shared_ptr<const BodyMesh> old = std::move(mesh_);
  mesh_ = std::move(mesh);
  if (rebind && old && mesh_) {
    // old body -> new body: centre to centre, scaled by the ratio of the lengths
    const auto box = [](const RowMatrixX3d& n, Eigen::Vector3d& centre) {
      const Eigen::Vector3d lo = n.colwise().minCoeff().transpose(), hi = n.colwise().maxCoeff().transpose();
      centre = 0.5 * (lo + hi);
      return std::max(hi.x() - lo.x(), hi.z() - lo.z());
    };
    Eigen::Vector3d c_old, c_new;
    const double l_old = box(old->tets.nodes, c_old), l_new = box(mesh_->tets.nodes, c_new);
    const double ratio = l_old > 0 ? l_new / l_old : 1.0;
    const auto map = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return c_new + ratio * (p - c_old); };
    // cable points: where each was on the old body, mapped, onto the new surface, stored by position
    for (auto& c : spec_.cables)
      for (auto& p : c.points) {
        Eigen::Vector3d at;
        if (p.position) at = Eigen::Vector3d((*p.position)[0], (*p.position)[1], (*p.position)[2]);
        else if (p.triangle >= 0 && p.triangle < old->surface.rows())
          at = surface_point_position(old->surface, p.triangle, p.barycentric,
                                      Eigen::Map<const Eigen::VectorXd>(old->tets.nodes.data(), old->tets.nodes.size()));
        else
          continue;
        const SurfacePoint s = closest_surface_point(mesh_->tets.nodes, mesh_->surface, map(at));
        p.position = std::array<double, 3>{s.position.x(), s.position.y(), s.position.z()};
        p.triangle = s.triangle;
        p.barycentric = s.barycentric;
      }
    // motor nodes: the nearest new node of each (each once)
    std::vector<int> nodes;
    for (int n : spec_.motor_mass.nodes) {
      if (n < 0 || n >= old->tets.nodes.rows()) continue;
      const Eigen::Vector3d at = map(old->tets.nodes.row(n).transpose());
      Eigen::Index best = 0;
      (mesh_->tets.nodes.rowwise() - at.transpose()).rowwise().squaredNorm().minCoeff(&best);
      if (std::find(nodes.begin(), nodes.end(), static_cast<int>(best)) == nodes.end()) nodes.push_back(static_cast<int>(best));
    }
    spec_.motor_mass.nodes = nodes;
    // markers: mapped like cable points, onto the new surface
    for (auto& mk : spec_.markers) {
      const Eigen::Vector3d at = map(Eigen::Vector3d(mk.position[0], mk.position[1], mk.position[2]));
      const Eigen::Vector3d on = closest_surface_point(mesh_->tets.nodes, mesh_->surface, at).position;
      mk.position = {on.x(), on.y(), on.z()};
    }
  } else if (!spec_.cables.empty() || !spec_.motor_mass.nodes.empty()) {
    // cables and explicit motor nodes refer to the old mesh's triangles and nodes
    for (auto& c : spec_.cables) c.points.clear();
    spec_.motor_mass.nodes.clear();
  }
  end_edit();
}

void Document::undo() {
  if (undo_.empty()) return;
  redo_.push_back({spec_, mesh_, undo_.back().label});
  spec_ = undo_.back().spec;
  mesh_ = undo_.back().mesh;
  undo_.pop_back();
  last_label_.clear();
  ++revision_;
  update_dirty();
}

void Document::redo() {
  if (redo_.empty()) return;
  undo_.push_back({spec_, mesh_, redo_.back().label});
  spec_ = redo_.back().spec;
  mesh_ = redo_.back().mesh;
  redo_.pop_back();
  last_label_.clear();
  ++revision_;
  update_dirty();
}

Result<Document> Document::open(const std::string& path) {
  auto spec = load_robot(path);
  if (!spec) return spec.error();
  auto tets = load_body_mesh(*spec);
  if (!tets) return Error{tets.error().code, path + ": " + tets.error().message};
  Document d;
  d.spec_ = std::move(*spec);
  d.mesh_ = make_body_mesh(std::move(*tets), std::nullopt, !d.spec_.body.tet_mesh_path.empty());
  refresh_cable_bindings(d.spec_, d.mesh_->tets, d.mesh_->surface);
  d.path_ = path;
  d.saved_result_ = find_saved_result(path);
  d.mark_clean();
  return d;
}

Result<Document> Document::open_draft(const std::string& path) {
  auto text = read_file(path);
  if (!text) return text.error();
  auto spec = parse_robot_json_draft(*text);
  if (!spec) return Error{spec.error().code, path + ": " + spec.error().message};
  const std::string dir = std::filesystem::path(path).parent_path().string();
  spec->base_dir = dir.empty() ? "." : dir;
  auto tets = load_body_mesh(*spec);
  if (!tets) return Error{tets.error().code, path + ": " + tets.error().message};
  Document d;
  d.spec_ = std::move(*spec);
  d.mesh_ = make_body_mesh(std::move(*tets), std::nullopt, true);
  refresh_cable_bindings(d.spec_, d.mesh_->tets, d.mesh_->surface);
  d.path_ = path;
  return d;
}

Status Document::save(const std::string& path, const ResultRecord* result) {
  namespace fs = std::filesystem;
  RobotSpec out = spec_;
  const fs::path target(path);
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const bool moved = fs::weakly_canonical(dir).string() != fs::weakly_canonical(spec_.base_dir.empty() ? "." : spec_.base_dir).string();
  if (mesh_ && (!mesh_->saved || moved || out.body.tet_mesh_path.empty())) {
    // the mesh lives beside the robot file
    const std::string mesh_name = target.stem().string() + ".mesh";
    if (auto st = write_medit((dir / mesh_name).string(), mesh_->tets); !st) return st;
    out.body.tet_mesh_path = mesh_name;
    out.body.surface_mesh_path.clear();
  }
  if (auto st = save_robot(path, out); !st) return st;
  if (result) {
    // the result names the file's bytes: a later change of the file makes it an earlier version's
    auto bytes = read_file(path);
    if (!bytes) return bytes.error();
    ResultRecord kept = *result;
    kept.robot_path = target.filename().string();
    kept.robot_hash = fnv1a_hex(*bytes);
    if (auto st = save_result(result_path_beside(path), kept); !st) return st;
    saved_result_ = {std::make_shared<const ResultRecord>(std::move(kept)), result_path_beside(path), true, ""};
  }
  out.base_dir = dir.string();
  spec_ = out;
  if (mesh_ && !mesh_->saved) {
    auto m = std::make_shared<BodyMesh>(*mesh_);
    m->saved = true;
    mesh_ = m;
  }
  path_ = path;
  mark_clean();
  return Ok{};
}

Status Document::set_gait(const GaitSettings& gait, const std::string& label) {
  auto all = spec_.gaits;
  all[gait.name] = gait;
  // a gait the robot file could not read back is refused, not stored
  if (auto check = validate_gaits(all); !check) return check.error();
  edit(label, [&](RobotSpec& s) { s.gaits = std::move(all); });
  return Ok{};
}

}  // namespace sinew::ui
