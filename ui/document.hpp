#pragma once
// The design the editor works on: a RobotSpec and its body mesh, with an edit
// counter (the revision every derived thing is keyed on), undo/redo of every
// design edit, and saving that writes the tet mesh beside the robot file when
// the mesh was made in the editor. The editor edits the spec and recompiles; it
// never patches a compiled model (STYLE.md 2).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/result.hpp"
#include "io/result_io.hpp"
#include "mesh/mesh.hpp"
#include "mesh/mesh_io.hpp"
#include "opt/gait.hpp"
#include "spec/robot_spec.hpp"

namespace sinew::ui {

// the mesh and what is derived from it once (boundary triangles for picking and cables)
struct BodyMesh {
  TetMesh tets;
  RowMatrixX3i surface;           // boundary_triangles(tets): the order cables refer to
  std::optional<SurfaceMesh> imported;  // the surface it was meshed from, if imported in this session
  SurfaceReport report;           // of the imported surface
  TetQuality quality;
  bool saved = false;             // exists on disk at spec.body.tet_mesh_path
  std::uint64_t source_id = 0;    // the surface it was meshed from (Meshing::source_id), 0 if loaded
};
std::shared_ptr<const BodyMesh> make_body_mesh(TetMesh tets, std::optional<SurfaceMesh> imported, bool saved,
                                               std::uint64_t source_id = 0);

// the result kept with a saved design: <stem>.result.json beside the robot file <stem>.json,
// naming the robot file's bytes it was computed for (its hash)
std::string result_path_beside(const std::string& robot_path);
struct SavedResult {
  std::shared_ptr<const ResultRecord> record;  // null when none is beside the robot file (or it cannot be read)
  std::string path;                            // where it is
  bool current = false;                        // computed for the design as the robot file has it now
  std::string problem;                         // why it could not be read, if it could not
};

// the first of m1, m2, ... that no marker of `spec` is named
std::string free_marker_name(const RobotSpec& spec);

class Document {
 public:
  Document();

  const RobotSpec& spec() const { return spec_; }
  const std::shared_ptr<const BodyMesh>& mesh() const { return mesh_; }
  std::uint64_t revision() const { return revision_; }
  const std::string& path() const { return path_; }   // "" until saved
  bool dirty() const { return dirty_; }
  // made by New (not opened): its motor assembly follows the paper's rule as motors come and go
  bool new_design() const { return new_design_; }
  std::string title() const;

  // every design edit goes through here: `label` names it in the undo menu;
  // consecutive edits with the same label within `merge_seconds` are one undo step
  // (dragging a slider is one edit)
  template <class F>
  void edit(const std::string& label, F&& change, double merge_seconds = 0.8) {
    begin_edit(label, merge_seconds);
    change(spec_);
    end_edit();
  }
  // a new body. With `rebind` (the same surface meshed again, maybe rescaled) the cable
  // points and motor nodes move with it: each is mapped by the bodies' bounding boxes
  // (centre to centre, scaled by the ratio of their lengths) and bound to the closest
  // point of the new surface; otherwise they refer to nothing on it and are cleared.
  void set_mesh(std::shared_ptr<const BodyMesh> mesh, const std::string& label, bool rebind = false);

  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  std::string undo_label() const { return undo_.empty() ? "" : undo_.back().label; }
  std::string redo_label() const { return redo_.empty() ? "" : redo_.back().label; }
  void undo();
  void redo();

  // files
  static Result<Document> open(const std::string& path);
  // an autosave: the design may be incomplete (not yet valid)
  static Result<Document> open_draft(const std::string& path);
  // atomic; writes <stem>.mesh beside it if the mesh is not on disk, and `result` (the latest
  // result computed for this design, if any) as <stem>.result.json, naming these bytes
  Status save(const std::string& path, const ResultRecord* result = nullptr);
  // the result found beside the robot file when it was opened (open() reads it)
  const SavedResult& saved_result() const { return saved_result_; }
  void mark_clean_as(const std::string& path) { path_ = path, mark_clean(); }
  // the file this work belongs to, though it is not what that file holds (recovered work)
  void mark_unsaved_as(const std::string& path) { path_ = path, has_clean_ = false, dirty_ = true; }
  // an empty design named `name` (no body yet)
  static Document blank(const std::string& name);

  // gaits (part of the spec)
  const std::map<std::string, GaitSettings>& gaits() const { return spec_.gaits; }
  // adds or replaces the gait named gait.name; refuses settings the robot file could not read back
  Status set_gait(const GaitSettings& gait, const std::string& label);

 private:
  struct Snapshot {
    RobotSpec spec;
    std::shared_ptr<const BodyMesh> mesh;
    std::string label;
  };
  void begin_edit(const std::string& label, double merge_seconds);
  void end_edit();

  RobotSpec spec_;
  std::shared_ptr<const BodyMesh> mesh_;
  std::uint64_t revision_ = 1;
  std::string path_;
  bool dirty_ = false;
  bool new_design_ = false;
  SavedResult saved_result_;
  // the state last saved or opened: undoing back to it clears the unsaved mark
  RobotSpec clean_spec_;
  std::shared_ptr<const BodyMesh> clean_mesh_;
  bool has_clean_ = false;
  void mark_clean();
  void update_dirty();
  std::vector<Snapshot> undo_, redo_;
  std::string last_label_;
  double last_edit_time_ = -1e9;
};

}  // namespace sinew::ui
