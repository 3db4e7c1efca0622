#pragma once
// The viewport: the scene it draws (ui/scene.cpp: ground, body, cables, paths,
// handles) and the mouse (ui/viewport.cpp: the camera, and the tools' clicks:
// route a cable on the surface, draw the target path on the ground, box-select
// the motor nodes). Free functions of what they are given.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "job/optimization_job.hpp"
#include "mesh/mesh_io.hpp"
#include "ui/camera.hpp"
#include "ui/document.hpp"
#include "ui/editor_state.hpp"
#include "ui/probe.hpp"
#include "ui/renderer.hpp"
#include "ui/services.hpp"

namespace sinew::ui {

// the robot's frame in the world: an incline (gravity rotated about +z) shown as the ground tilted
Eigen::Matrix4d world_transform(const Document& doc, const Selection& selection, const OptimizationSnapshot* shown);

// Whether the viewport shows the shown motion (else the design at rest). Playback shows it
// whatever the tool: while it plays, or scrubbed past its first step. Paused at its start,
// the tools that edit the body (routing cables, selecting motor nodes, placing markers) see
// the design they edit; an edit made with them rewinds the playback to that.
bool shows_motion(const EditorState& state, const OptimizationSnapshot* shown);

// points the camera at the body (or the imported surface), with room for the path ahead
void frame_robot(Camera& camera, const Document& doc, const SurfaceMesh* imported);

// what the viewport's scene is made of
struct SceneInput {
  const Document& doc;
  const EditorState& state;
  const Model* design_model;            // the design compiled, if it compiles
  const OptimizationSnapshot* shown;    // the motion shown, if any
  const SurfaceMesh* imported;          // a surface imported but not meshed yet (or rescaled): shown instead of the body
  const SurfaceReport* imported_report; // its report (open and non-manifold edges)
  const TrackingData* tracking = nullptr;  // tracked markers drawn beside the simulated ones, if opened
  // a co-design run's cables where it has moved them, point by point at rest (Optimization::
  // candidate_cables): drawn at rest instead of the design's, which stay as thin grey lines
  const std::vector<std::vector<Eigen::Vector3d>>* candidate_cables = nullptr;
};
void build_scene(DrawList& list, const SceneInput& in);
// the tets' edges: light on the background when drawn alone (the wireframe), dark over the
// body's faces (the cut-away); both read at a contrast ratio of 4.5 or more
Color wire_color(bool over_faces);

// text labels beside points on the screen, moved apart so none covers another: each is
// tried at its anchor (+7, -7 px) and then, while it overlaps one already placed, one line
// lower or higher in turn, nearest first (up to 8 lines away). Returns each label's top-left.
struct ScreenLabel {
  Eigen::Vector2f anchor;  // the point it names [px]
  Eigen::Vector2f size;    // its text's size [px]
};
std::vector<Eigen::Vector2f> spread_labels(const std::vector<ScreenLabel>& labels);

// the markers' names beside them (ImGui's background list, over the scene): the design's at
// rest, or the shown motion's with the tracked ones, at this frame
void draw_marker_labels(const Camera& camera, const Eigen::Matrix4d& world, const SceneInput& in);

// the camera's mouse controls and the tools' clicks and drags, for this frame
void handle_viewport_input(Camera& camera, Document& doc, EditorState& state, const Model* design_model,
                           const Eigen::Matrix4d& world, Probe& probe, Log& log);

}  // namespace sinew::ui
