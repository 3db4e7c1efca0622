// The editor's services (ui/services.hpp).
#include "ui/services.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/result_io.hpp"
#include "io/trajectory_io.hpp"
#include "model/compile.hpp"
#include "motors/motor_session.hpp"

namespace sinew::ui {

void Log::add(const std::string& message, bool error) {
  status_ = message;
  status_error_ = error;
  lines_.emplace_back(message, error);
  if (lines_.size() > 500) lines_.pop_front();
  if (error) std::fprintf(stderr, "sinew: %s\n", message.c_str());
}

// ---------------------------------------------------------------- meshing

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
  opts.up_axis = up_axis;  // the scale is applied afterwards, so it can change without reading the file again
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

// ---------------------------------------------------------------- the design compiled

void DesignCompiler::poll(const Document& doc) {
  if (!doc.mesh()) {  // nothing to compile: nothing of an earlier design is shown
    model.reset();
    problem.clear();
  }
  if (auto r = task.poll()) {
    compiled_revision = compiling_revision;
    if (*r) {
      model = **r;
      problem.clear();
    } else {
      model.reset();
      problem = r->error().message;
    }
  }
  // recompile the design (off the UI thread) a moment after it stops changing
  if (doc.mesh() && compiled_revision != doc.revision() && compiling_revision != doc.revision() && !task.busy()) {
    compiling_revision = doc.revision();
    RobotSpec spec = doc.spec();
    auto mesh = doc.mesh();
    task.start("compiling the design", [spec, mesh](const std::atomic<bool>&) -> Result<std::shared_ptr<const Model>> {
      return compile_model(spec, mesh->tets);
    });
  }
}

void DesignCompiler::reset() {
  task.cancel();
  (void)task.poll();
  model.reset();
  problem.clear();
  compiled_revision = compiling_revision = 0;
}

// ---------------------------------------------------------------- optimization

void Optimization::poll(Log& log) {
  auto s = job.snapshot();
  if (s->sequence <= forgotten_sequence) {
    if (!snapshot || snapshot->state != JobState::kIdle) snapshot = std::make_shared<OptimizationSnapshot>();
    return;
  }
  snapshot = s;
  if (s->state == JobState::kFailed && s->sequence > logged_sequence) {
    log.add("optimization failed: " + s->message, true);
    logged_sequence = s->sequence;
  }
}

void Optimization::forget() {
  job.cancel_and_wait();
  forgotten_sequence = job.snapshot()->sequence;
  snapshot = std::make_shared<OptimizationSnapshot>();
  shown_is_loaded = false;
}

bool Optimization::start(const Document& doc, const GaitSettings& gait, bool warm_start, Log& log) {
  if (job.busy()) {
    log.add("an optimization is already running: cancel it first", true);
    return false;
  }
  if (!doc.mesh()) {
    log.add("the design has no body yet: import and tetrahedralize a mesh first", true);
    return false;
  }
  OptimizationRequest req;
  req.spec = doc.spec();
  req.mesh = std::shared_ptr<const TetMesh>(doc.mesh(), &doc.mesh()->tets);
  req.gait = gait;
  req.design_revision = doc.revision();
  req.source = {doc.path(), robot_to_json(doc.spec())};
  // the editor's frames come first: at +10 the optimizer yields the cores while a frame
  // is made (p99 29 ms against 35 ms at +5, Puppy, two cores, bench/editor_frame_time.sh)
  // and takes them back between frames, which the editor draws only when needed
  req.nice_increment = 10;
  if (warm_start) {
    const OptimizationSnapshot* s = shown();
    if (!s || !s->result) {
      log.add("no result to continue from: start an optimization first", true);
      return false;
    }
    if (s->design_revision != doc.revision()) {
      log.add("the result was computed for an earlier version of the design: start a new optimization", true);
      return false;
    }
    req.warm_keyframes = s->result->keyframes;
  }
  shown_is_loaded = false;
  if (auto st = job.start(std::move(req)); !st) {
    log.add(st.error().message, true);
    return false;
  }
  log.add(std::string(warm_start ? "continuing" : "started") + " optimizing gait '" + gait.name + "'");
  return true;
}

bool Optimization::open_result(const std::string& path, const Document& doc, Log& log) {
  auto rec = load_result(path);
  if (!rec) {
    log.add("could not open result: " + rec.error().message, true);
    return false;
  }
  if (!doc.mesh()) {
    log.add("open the robot the result was computed for first (" + rec->robot_path + ")", true);
    return false;
  }
  if (static_cast<int>(rec->motor_names.size()) != static_cast<int>(doc.spec().motors.size())) {
    log.add(std::string("the result drives ") + std::to_string(rec->motor_names.size()) + " motors, this design has " +
                std::to_string(doc.spec().motors.size()) + ": open the robot it was computed for (" + rec->robot_path + ")",
            true);
    return false;
  }
  if (!rec->gait) {
    log.add("the result's gait settings cannot be read: empty", true);
    return false;
  }
  if (job.busy()) job.cancel_and_wait();
  OptimizationRequest req;
  req.spec = doc.spec();
  req.mesh = std::shared_ptr<const TetMesh>(doc.mesh(), &doc.mesh()->tets);
  req.gait = *rec->gait;
  req.gait.iterations = 0;  // simulate it, do not optimize
  req.warm_keyframes = rec->keyframes;
  req.design_revision = doc.revision();
  req.source = {doc.path(), robot_to_json(doc.spec())};
  if (auto st = job.start(std::move(req)); !st) {
    log.add(st.error().message, true);
    return false;
  }
  shown_is_loaded = true;
  log.add("simulating result " + path);
  return true;
}

// ---------------------------------------------------------------- tracking

std::string marker_mismatch(const RobotSpec& spec, const TrackingData& tracking) {
  std::string missing, extra;
  for (const auto& m : spec.markers)
    if (tracking.marker_index(m.name) < 0) missing += (missing.empty() ? "" : ", ") + m.name;
  for (const auto& name : tracking.markers)
    if (std::none_of(spec.markers.begin(), spec.markers.end(), [&](const MarkerSpec& m) { return m.name == name; }))
      extra += (extra.empty() ? "" : ", ") + name;
  if (spec.markers.empty())
    return "the robot has no markers yet: place them on the body (Markers panel, tool M) with the names the "
           "tracking file uses (" + extra + ")";
  std::string out;
  if (!missing.empty()) out += "the tracking file has no marker named " + missing;
  if (!extra.empty()) out += std::string(out.empty() ? "" : "; ") + "the robot has no marker named " + extra;
  if (!out.empty() && missing.size() + extra.size() > 0 &&
      std::all_of(spec.markers.begin(), spec.markers.end(), [&](const MarkerSpec& m) { return tracking.marker_index(m.name) < 0; }))
    out += " (no marker matches: name the robot's markers as the tracking system does)";
  return out;
}

bool Tracking::open(const std::string& file, const RobotSpec& spec, Log& log) {
  auto d = read_tracking_file(file);
  if (!d) {
    log.add("could not open tracking: " + d.error().message, true);
    return false;
  }
  data = std::make_shared<const TrackingData>(std::move(*d));
  path = file;
  check(spec);
  char what[200];
  std::snprintf(what, sizeof what, ": %zu markers, %d frames over %.2f s", data->markers.size(), data->frames(),
                data->frames() > 0 ? data->times.back() - data->times.front() : 0.0);
  log.add("opened tracking " + file + what);
  if (!mismatch.empty()) log.add("tracking markers: " + mismatch, true);
  return true;
}

void Tracking::check(const RobotSpec& spec) { mismatch = data ? marker_mismatch(spec, *data) : std::string(); }

void Tracking::clear() {
  data.reset();
  path.clear();
  mismatch.clear();
}

std::optional<Eigen::Vector3d> tracked_position(const TrackingData& d, int column, double t) {
  if (column < 0 || column >= static_cast<int>(d.markers.size()) || d.times.empty()) return std::nullopt;
  const auto at = [&](int f) -> std::optional<Eigen::Vector3d> {
    if (!d.seen(f, column)) return std::nullopt;
    return Eigen::Vector3d(d.positions.block<1, 3>(f, 3 * column).transpose());
  };
  const double eps = 1e-9;
  if (t < d.times.front() - eps || t > d.times.back() + eps) return std::nullopt;
  const auto hi_it = std::lower_bound(d.times.begin(), d.times.end(), t);
  const int hi = static_cast<int>(std::min<std::ptrdiff_t>(hi_it - d.times.begin(), d.frames() - 1));
  if (std::abs(d.times[hi] - t) <= eps || hi == 0) return at(hi);
  const int lo = hi - 1;
  const auto a = at(lo), b = at(hi);
  if (!a || !b) return std::nullopt;
  const double s = (t - d.times[lo]) / (d.times[hi] - d.times[lo]);
  return Eigen::Vector3d((1 - s) * *a + s * *b);
}

MarkerComparison compare_markers(const Model& model, const Eigen::VectorXd& x, int step, const TrackingData* tracking) {
  MarkerComparison c;
  const int n = static_cast<int>(model.markers.size());
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    c.simulated.push_back(marker_position(model, i, x));
    std::optional<Eigen::Vector3d> seen;
    if (tracking) seen = tracked_position(*tracking, tracking->marker_index(model.markers[i].name), step * model.time_step);
    if (seen) {
      sum += (*seen - c.simulated.back()).squaredNorm();
      ++c.compared;
    }
    c.tracked.push_back(seen);
  }
  c.rms_m = c.compared > 0 ? std::sqrt(sum / c.compared) : 0.0;
  return c;
}

// ---------------------------------------------------------------- calibration

void Calibration::poll(Log& log) {
  auto s = job.snapshot();
  if (s->sequence <= forgotten_sequence) {
    if (!snapshot || snapshot->state != JobState::kIdle) snapshot = std::make_shared<CalibrationSnapshot>();
    return;
  }
  snapshot = s;
  if (s->state == JobState::kFailed && s->sequence > logged_sequence) {
    log.add("calibration failed: " + s->message, true);
    logged_sequence = s->sequence;
  }
}

void Calibration::forget() {
  job.cancel_and_wait();
  forgotten_sequence = job.snapshot()->sequence;
  snapshot = std::make_shared<CalibrationSnapshot>();
  applied_sequence = applied_revision = 0;
}

Result<Eigen::MatrixXd> Calibration::played_controls(const Document& doc, const OptimizationSnapshot* shown) const {
  if (!settings.controls_from_file) {
    if (!shown || shown->controls.rows() == 0)
      return Error::invalid("no motion to take the played controls from: optimize, open a result, or choose a controls file");
    if (shown->design_revision != doc.revision())
      return Error::invalid("the shown motion was computed for an earlier version of the design: its controls may not be "
                            "the ones played; optimize again or choose a controls file");
    return shown->controls;
  }
  if (settings.controls_path.empty()) return Error::invalid("choose the controls file that was played");
  auto seq = load_controls(settings.controls_path);
  if (!seq) return seq.error();
  // a result file's zero-slack controls are what `play` sends to the motors
  ControlSequence played = *seq;
  if (!seq->values_post.empty() && !seq->values_post.front().empty()) played.values = seq->values_post;
  std::vector<std::string> names;
  for (const auto& m : doc.spec().motors) names.push_back(m.name);
  return match_controls(played, names, doc.spec().simulation.time_step, played.length(), settings.controls_path);
}

bool Calibration::start(const Document& doc, const OptimizationSnapshot* shown, const Tracking& tracking, Log& log) {
  if (job.busy()) {
    log.add("a calibration is already running: cancel it first", true);
    return false;
  }
  if (!doc.mesh()) {
    log.add("the design has no body yet: import and tetrahedralize a mesh first", true);
    return false;
  }
  if (!tracking.data) {
    log.add("open the tracking file first (File > Open tracking...)", true);
    return false;
  }
  auto u = played_controls(doc, shown);
  if (!u) {
    log.add("calibration not started: " + u.error().message, true);
    return false;
  }
  CalibrationRequest req;
  req.spec = doc.spec();
  req.mesh = std::shared_ptr<const TetMesh>(doc.mesh(), &doc.mesh()->tets);
  req.controls = std::move(*u);
  req.controls_source = settings.controls_from_file ? settings.controls_path : std::string("the shown motion");
  req.tracking = tracking.data;
  req.options.fit = settings.fit;
  req.options.align_rigid = settings.align_rigid;
  req.options.time_offset = settings.time_offset;
  req.options.max_iterations = settings.max_iterations;
  req.design_revision = doc.revision();
  req.nice_increment = 10;  // the editor's frames come first, as for the optimization
  if (auto st = job.start(std::move(req)); !st) {
    log.add(st.error().message, true);
    return false;
  }
  applied_sequence = 0;
  log.add("started calibrating against " + tracking.path);
  return true;
}

bool Calibration::can_apply(const Document& doc) const {
  return snapshot && snapshot->report && !job.busy() && snapshot->design_revision == doc.revision() &&
         applied_sequence != snapshot->sequence &&
         std::any_of(snapshot->report->parameters.begin(), snapshot->report->parameters.end(),
                     [](const ParameterFit& p) { return p.identifiable; });
}

bool Calibration::apply(Document& doc, Log& log) {
  if (!snapshot || !snapshot->report) {
    log.add("no calibration to apply: run one first", true);
    return false;
  }
  if (applied_sequence == snapshot->sequence) {
    log.add("this calibration is already applied (Ctrl+Z undoes it)", true);
    return false;
  }
  if (snapshot->design_revision != doc.revision()) {
    log.add("the design changed since this calibration started: calibrate again to apply a fit to it", true);
    return false;
  }
  const CalibrationReport& rep = *snapshot->report;
  std::string what;
  for (const ParameterFit& p : rep.parameters) {
    char b[160];
    if (p.identifiable) std::snprintf(b, sizeof b, "%s %.4g -> %.4g %s", p.field.c_str(), p.initial, p.value, p.unit.c_str());
    else std::snprintf(b, sizeof b, "%s kept (%s)", p.field.c_str(), p.note.empty() ? "not identifiable" : p.note.c_str());
    what += (what.empty() ? "" : "; ") + std::string(b);
  }
  doc.edit("Apply calibration", [&](RobotSpec& s) { s = apply_calibration(s, rep); }, 0);
  applied_sequence = snapshot->sequence;
  applied_revision = doc.revision();
  log.add("applied the calibration: " + what + " (earlier results are stale; Ctrl+Z undoes it)");
  return true;
}

// ---------------------------------------------------------------- motors

Motors::Motors() = default;
Motors::~Motors() = default;

void Motors::stop() {
  if (session) session->request_stop();
}

}  // namespace sinew::ui
