#pragma once
// The meshing service: the surface the body is meshed from, its scale, and tetrahedralizing it.
#include <cstdint>
#include <optional>
#include <string>

#include "mesh/mesh_io.hpp"
#include "mesh/placement.hpp"
#include "mesh/wrap.hpp"
#include "ui/background_task.hpp"
#include "ui/document.hpp"
#include "ui/services/log.hpp"

namespace sinew::ui {

// how an imported surface becomes metres: the file's unit, a factor, or fitted to a length
struct ImportScale {
  enum class Mode { kUnits, kFactor, kFitLength };
  Mode mode = Mode::kFitLength;
  double unit = 1.0;         // kUnits: metres per file unit (1, 0.01, 0.001, 0.0254)
  double factor = 1.0;       // kFactor: metres per file unit, any value
  double fit_length = 0.13;  // kFitLength: the longest horizontal extent [m] (the shipped robots' size)
  // metres per file unit for `raw` (a surface in file units)
  double metres_per_unit(const SurfaceMesh& raw) const;
};

// a tet mesh and how it was made (the node budget's report)
struct MeshedBody {
  TetMesh tets;
  TetrahedralizeReport report;
  PlacementReport placement;  // the ground contacts and the length, kept through meshing
};

// an imported surface repaired into a solid (wrap_surface), and how
struct RepairedSurface {
  SurfaceMesh surface;  // [m], as `imported` was
  WrapReport report;
};

// the surface the body is meshed from, and meshing it: an imported file, or the body's
// own boundary (so an opened robot can be re-meshed or rescaled); it stays after meshing
struct Meshing {
  BackgroundTask<SurfaceMesh> import_task;
  BackgroundTask<MeshedBody> mesh_task;
  BackgroundTask<RepairedSurface> repair_task;
  std::optional<SurfaceMesh> raw;       // as read, turned upright, in file units
  SurfaceReport raw_report;             // of `raw`, with its open and non-manifold edges
  ImportScale scale;                    // of this source
  ImportScale import_scale;             // the choice for imported files (an adopted body is at factor 1)
  SurfacePlacement placement;           // raw -> imported: the scale, and onto the ground
  std::optional<SurfaceMesh> imported;  // raw placed: what is shown and meshed [m]
  SurfaceReport imported_report;        // of `imported`
  std::string imported_path;            // the file, or "" for the body's own surface
  std::uint64_t source_id = 0;          // which surface this is (a new import is a new source)
  const BodyMesh* adopted_from = nullptr;  // the body whose surface this is (identity only, never read)
  std::uint64_t meshed_source_id = 0;   // the source of the body meshed last
  SurfacePlacement meshed_placement;    // and its placement (what the body is now)
  UpAxis up_axis = UpAxis::kY;
  std::optional<UpAxis> forward_axis;  // the file axis turned to +x (the walking direction); none: the file's x
  TetrahedralizeOptions tet_options = default_tet_options();
  TetrahedralizeReport last_report;
  PlacementReport last_placement;
  std::optional<WrapReport> last_wrap;      // the repair that made this source, if one did
  std::optional<SurfaceMesh> before_repair; // `raw` before it (Undo repair puts it back)

  static TetrahedralizeOptions default_tet_options();
  void start_import(const std::string& path, Log& log);
  // takes a finished import: the scale is applied at once (fit to length by default)
  void take_import(SurfaceMesh surface);
  // the design's body surface as the source (an opened robot), at its own size
  void adopt_body(const BodyMesh& body);
  // recomputes `imported` from `raw` after the scale changed
  void apply_scale();
  // true when the body was meshed from this source at this scale (nothing to apply)
  bool scale_applied() const;
  void start_tetrahedralize(Log& log);
  // what the safe repairs cannot fix (crossing triangles, holes, non-manifold edges, several
  // parts) wrapped into a solid on a worker; take_repair replaces the imported surface with it
  void start_repair(Log& log);
  void take_repair(RepairedSurface repaired);
  void undo_repair();
  bool busy() const { return import_task.busy() || mesh_task.busy() || repair_task.busy(); }
  void clear();  // a new or opened design: nothing of the previous one's surface
};

// what a rollout of `steps` steps costs on a body of `nodes` nodes, estimated from
// BENCHMARKS.md (2 cores: 15.7 ms a step at 626 nodes, about nodes^1.5) [s]
double estimated_rollout_seconds(int nodes, int steps);

}  // namespace sinew::ui
