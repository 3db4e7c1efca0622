// The editor's services without a display: an imported surface scaled (fit to a
// length, units, a factor) and placed on the ground before it is meshed, meshed
// within a node budget and meshed again at another scale with the cables moving
// along, an unsaved design optimized, failures logged in full, and nothing of a
// previous design left after New; a co-design's cables accepted as one undo step, or discarded.
#include "ui/services.hpp"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "calib/calibrate.hpp"
#include "calib/tracking.hpp"
#include "mesh/primitives.hpp"
#include "mesh/surface_query.hpp"
#include "model/compile.hpp"
#include "../engine/test_robots.hpp"
#include "ui/panels/panels.hpp"

namespace sinew::ui {
namespace {

using Clock = std::chrono::steady_clock;

// a closed box surface from lo to hi
SurfaceMesh box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  SurfaceMesh s;
  s.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    s.vertices.row(i) << ((i & 1) ? hi.x() : lo.x()), ((i & 2) ? hi.y() : lo.y()), ((i & 4) ? hi.z() : lo.z());
  s.triangles.resize(12, 3);
  s.triangles << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  return s;
}

template <class T>
Result<T> wait(BackgroundTask<T>& task, double seconds = 60) {
  const auto t0 = Clock::now();
  while (std::chrono::duration<double>(Clock::now() - t0).count() < seconds) {
    if (auto r = task.poll()) return std::move(*r);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return Error::invalid("timed out");
}

TEST(Meshing, AnImportIsScaledAndPutOnTheGroundBeforeItIsMeshed) {
  Meshing m;
  m.take_import(box({-1, -0.5, -0.2}, {1, 0.5, 0.2}));  // unit-less, centred on the origin
  ASSERT_TRUE(m.imported);
  // fit to 13 cm by default: the shipped robots' size
  EXPECT_EQ(m.scale.mode, ImportScale::Mode::kFitLength);
  Eigen::Vector3d size = m.imported_report.bbox_max - m.imported_report.bbox_min;
  EXPECT_NEAR(size.x(), 0.13, 1e-12);
  EXPECT_NEAR(size.y(), 0.065, 1e-12);
  EXPECT_NEAR(m.imported_report.bbox_min.y(), 0.0, 1e-12) << "on the ground";
  EXPECT_NEAR(m.imported->vertices.col(1).minCoeff(), 0.0, 1e-12);
  EXPECT_NEAR(m.imported_report.signed_volume, 0.13 * 0.065 * 0.026, 1e-12);
  // the unit and the factor, applied again to the same file without reading it
  m.scale.mode = ImportScale::Mode::kUnits;
  m.scale.unit = 0.01;
  m.apply_scale();
  size = m.imported_report.bbox_max - m.imported_report.bbox_min;
  EXPECT_NEAR(size.x(), 0.02, 1e-12);
  m.scale.mode = ImportScale::Mode::kFactor;
  m.scale.factor = 0.5;
  m.apply_scale();
  EXPECT_NEAR(m.imported->vertices.col(0).maxCoeff() - m.imported->vertices.col(0).minCoeff(), 1.0, 1e-12);
  EXPECT_FALSE(m.scale_applied()) << "nothing meshed yet";
  // an opened robot's own surface is taken at its size; the next file import keeps the
  // import's own choice (it once inherited the robot's factor 1 and came in 1.2 m long)
  m.scale.mode = ImportScale::Mode::kFitLength;
  m.apply_scale();
  const auto body = make_body_mesh(make_box_tets({0.04, 0.02, 0.02}, 4, 2, 2), std::nullopt, true);
  m.adopt_body(*body);
  EXPECT_EQ(m.scale.mode, ImportScale::Mode::kFactor);
  EXPECT_TRUE(m.scale_applied());
  EXPECT_NEAR(m.imported->vertices.col(0).maxCoeff() - m.imported->vertices.col(0).minCoeff(), 0.04, 1e-12);
  m.imported_path = "next.obj";
  m.take_import(box({-1, -0.5, -0.2}, {1, 0.5, 0.2}));
  EXPECT_EQ(m.scale.mode, ImportScale::Mode::kFitLength);
  EXPECT_NEAR(m.imported->vertices.col(0).maxCoeff() - m.imported->vertices.col(0).minCoeff(), 0.13, 1e-12);
}

// an import of two overlapping boxes (crossing triangles, reported with the triangles to
// draw) is repaired into a solid on the worker: the imported surface is replaced, fitted and
// on the ground again, and can be meshed; Undo repair puts the import back
TEST(Meshing, RepairIntoASolidReplacesTheImportedSurface) {
  Meshing m;
  Log log;
  SurfaceMesh two = box({0, 0, 0}, {10, 4, 4});
  const SurfaceMesh mast = box({3, 1, 1}, {6, 7, 3});
  two.vertices.conservativeResize(16, 3);
  two.vertices.bottomRows(8) = mast.vertices;
  two.triangles.conservativeResize(24, 3);
  two.triangles.bottomRows(12) = mast.triangles.array() + 8;
  m.take_import(two);
  ASSERT_GT(m.imported_report.self_intersections, 0);
  EXPECT_EQ(m.imported_report.crossing_pairs.size(), static_cast<size_t>(m.imported_report.self_intersections))
      << "every crossing pair, to draw its triangles";
  EXPECT_FALSE(needs_wrap(m.imported_report).empty());
  m.start_repair(log);
  auto repaired = wait(m.repair_task);
  ASSERT_TRUE(repaired.ok()) << repaired.error().message;
  m.take_repair(std::move(*repaired));
  ASSERT_TRUE(m.last_wrap);
  EXPECT_LE(m.last_wrap->distance, m.last_wrap->bound);
  EXPECT_TRUE(m.imported_report.closed);
  EXPECT_EQ(m.imported_report.self_intersections, 0);
  EXPECT_EQ(m.imported_report.components, 1);
  EXPECT_TRUE(needs_wrap(m.imported_report).empty());
  const Eigen::Vector3d size = m.imported_report.bbox_max - m.imported_report.bbox_min;
  EXPECT_NEAR(std::max(size.x(), size.z()), 0.13, 1e-9) << "fitted again";
  EXPECT_NEAR(m.imported->vertices.col(1).minCoeff(), 0.0, 1e-12) << "on the ground";
  m.tet_options.max_nodes = 400;
  m.start_tetrahedralize(log);
  auto meshed = wait(m.mesh_task);
  ASSERT_TRUE(meshed.ok()) << meshed.error().message;
  EXPECT_NEAR(meshed->placement.length_after, 0.13, 1e-3 * 0.13);
  m.undo_repair();
  EXPECT_FALSE(m.last_wrap);
  EXPECT_GT(m.imported_report.self_intersections, 0);
}

TEST(Meshing, MeshingAgainAtAnotherScaleMovesTheCablesWithTheBody) {
  Meshing m;
  m.take_import(box({0, 0, 0}, {2, 1, 1}));
  m.tet_options.max_nodes = 200;
  Log log;
  m.start_tetrahedralize(log);
  auto first = wait(m.mesh_task);
  ASSERT_TRUE(first.ok()) << first.error().message;
  EXPECT_LE(first->tets.nodes.rows(), 200);
  EXPECT_GE(first->tets.nodes.rows(), 50);
  Document doc = Document::blank("box");
  doc.set_mesh(make_body_mesh(first->tets, m.imported, false, m.source_id), "Tetrahedralize");
  m.meshed_source_id = m.source_id;
  m.meshed_placement = m.placement;
  EXPECT_TRUE(m.scale_applied());
  // a cable point on the top face, a quarter along
  const auto& b0 = doc.mesh();
  const Eigen::Vector3d on_top(0.25 * 0.13 - 0.065, 0.065, 0.0);
  const SurfacePoint sp = closest_surface_point(b0->tets.nodes, b0->surface, on_top);
  ASSERT_LT((sp.position - on_top).norm(), 1e-9);
  doc.edit("New cable", [&](RobotSpec& s) {
    CableSpec c;
    c.name = "c";
    c.points.push_back(cable_point_at(sp.position.x(), sp.position.y(), sp.position.z()));
    s.cables.push_back(c);
  });
  // twice as long: the point moves to twice as far from the centre, still on the top face
  m.scale.fit_length = 0.26;
  m.apply_scale();
  EXPECT_FALSE(m.scale_applied());
  m.start_tetrahedralize(log);
  auto second = wait(m.mesh_task);
  ASSERT_TRUE(second.ok()) << second.error().message;
  doc.set_mesh(make_body_mesh(second->tets, m.imported, false, m.source_id), "Tetrahedralize", true);
  const auto& b1 = doc.mesh();
  const auto& p = doc.spec().cables[0].points[0];
  const Eigen::Vector3d moved = surface_point_position(b1->surface, p.triangle, p.barycentric,
                                                       Eigen::Map<const Eigen::VectorXd>(b1->tets.nodes.data(), b1->tets.nodes.size()));
  EXPECT_LT((moved - 2 * on_top).norm(), 1e-6) << moved.transpose();
  // another surface: the points refer to nothing on it and go
  doc.set_mesh(make_body_mesh(first->tets, std::nullopt, false, 0), "Tetrahedralize", false);
  EXPECT_TRUE(doc.spec().cables[0].points.empty());
  // undo brings the bound points back with their body
  doc.undo();
  EXPECT_EQ(doc.spec().cables[0].points.size(), 1u);
}

TEST(Optimization, AnUnsavedDesignMeshedInTheEditorStarts) {
  // the Tripod as if made in the editor: its mesh in memory, no file named anywhere
  auto tripod = Document::open(std::string(SINEW_SOURCE_DIR) + "/robots/tripod.json");
  ASSERT_TRUE(tripod.ok()) << tripod.error().message;
  Document doc = Document::blank("tripod copy");
  doc.set_mesh(make_body_mesh(tripod->mesh()->tets, std::nullopt, false), "Tetrahedralize");
  doc.edit("Cables", [&](RobotSpec& s) {
    s.cables = tripod->spec().cables;
    s.motors = tripod->spec().motors;
    s.material = tripod->spec().material;
    s.motor_mass = tripod->spec().motor_mass;
  });
  ASSERT_TRUE(doc.spec().body.tet_mesh_path.empty() && doc.spec().body.surface_mesh_path.empty());
  ASSERT_TRUE(doc.path().empty());
  GaitSettings g;
  g.name = "walk";
  g.iterations = 0;
  g.timing.prep_steps = 4;
  g.timing.cycle_steps = 10;
  g.timing.keyframes = 4;
  g.initial_keyframes = {{"front", {0.002, 0.002, 0.002, 0.002}}, {"back", {0.002, 0.002, 0.002, 0.002}}};
  Optimization opt;
  Log log;
  ASSERT_TRUE(opt.start(doc, g, false, log)) << log.status();
  const auto t0 = Clock::now();
  while (opt.busy() && std::chrono::duration<double>(Clock::now() - t0).count() < 120)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  opt.poll(log);
  ASSERT_EQ(opt.snapshot->state, JobState::kFinished) << opt.snapshot->message;
  EXPECT_TRUE(opt.shown());
  EXPECT_FALSE(log.status_is_error()) << log.status();
  EXPECT_TRUE(doc.dirty()) << "still unsaved: nothing was written";
  EXPECT_TRUE(doc.path().empty());
  // the run's verdict: in the Optimize panel (verdict_result) and in the log, once
  opt.poll(log);
  ASSERT_TRUE(opt.verdict_result());
  EXPECT_EQ(opt.result_for(doc), opt.verdict_result()) << "the result Save keeps with the design";
  int verdicts = 0;
  for (const auto& [line, error] : log.lines())
    if (line.find("optimization of gait 'walk' finished: ") == 0) {
      ++verdicts;
      EXPECT_NE(line.find(run_verdict(*opt.verdict_result()).headline), std::string::npos) << line;
      EXPECT_NE(line.find("tried: "), std::string::npos) << line;
    }
  EXPECT_EQ(verdicts, 1) << "written to the log once";
  {
    Document changed = doc;
    changed.edit("Density", [](RobotSpec& s) { s.material.density *= 2; });
    EXPECT_FALSE(opt.result_for(changed)) << "a result for an earlier version is not saved with the design";
  }

  // a run that fails: its message goes to the log in full, once
  Document bad = doc;
  bad.edit("Poisson", [](RobotSpec& s) { s.material.poisson_ratio = 0.7; });
  ASSERT_TRUE(opt.start(bad, g, false, log));
  while (opt.busy()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  opt.poll(log);
  opt.poll(log);
  ASSERT_EQ(opt.snapshot->state, JobState::kFailed);
  int failures = 0;
  for (const auto& [line, error] : log.lines())
    if (error && line.find("optimization failed: ") == 0) {
      ++failures;
      EXPECT_NE(line.find(opt.snapshot->message), std::string::npos) << "in full: " << line;
    }
  EXPECT_EQ(failures, 1);
  // a new design: the old failure is no longer shown
  opt.forget();
  opt.poll(log);
  EXPECT_EQ(opt.snapshot->state, JobState::kIdle);
  EXPECT_FALSE(opt.shown());
}

TEST(Optimization, TheVerdictSaysWhetherItWalksHowFastAndWhatWasTried) {
  ResultRecord r;
  GaitSettings g;
  g.name = "walk";
  g.target.speed = 0.002;  // [m/s]
  g.iterations = 20;
  r.gait = g;
  r.gait_name = "walk";
  r.body_length = 0.13;
  r.speed_body_lengths_per_min = 1.2;  // 2.6 mm/s
  r.iterations.resize(6);
  r.iterations.back().iteration = 5;
  r.stop_reason = "converged";
  r.discovery_evaluations = 40;
  r.discovery_origin = "sine";
  r.heading_change_deg = 3;
  RunVerdict v = run_verdict(r);
  EXPECT_TRUE(v.walks);
  EXPECT_FALSE(v.evaluated);
  EXPECT_EQ(v.headline.rfind("walks at 2.6 mm/s, 130% of the target's 2.0 mm/s", 0), 0u) << v.headline;
  EXPECT_NE(v.heading.find("turned 3 deg"), std::string::npos) << v.heading;
  EXPECT_NE(v.tried.find("5 Gauss-Newton iterations (converged)"), std::string::npos) << v.tried;
  EXPECT_NE(v.tried.find("40 candidate controls, the best from sine"), std::string::npos) << v.tried;
  r.speed_body_lengths_per_min = 0.1;  // 0.2 mm/s: a tenth of the target's
  v = run_verdict(r);
  EXPECT_FALSE(v.walks);
  EXPECT_EQ(v.headline.rfind("does not walk", 0), 0u) << v.headline;
}

TEST(StandCheck, TheSettlingIsPlayedUntilARunsMotionReplacesIt) {
  auto tripod = Document::open(std::string(SINEW_SOURCE_DIR) + "/robots/tripod.json");
  ASSERT_TRUE(tripod.ok()) << tripod.error().message;
  StandCheck stand;
  Log log;
  stand.start(*tripod);
  const auto t0 = Clock::now();
  bool settled = false;
  while (!settled && std::chrono::duration<double>(Clock::now() - t0).count() < 120) {
    settled = stand.poll(*tripod, log);
    if (!settled && !stand.task.busy()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(settled) << stand.error << log.status();
  ASSERT_TRUE(stand.report);
  EXPECT_TRUE(stand.report->frames.empty()) << "kept once, in the motion";
  ASSERT_TRUE(stand.settling);
  const OptimizationSnapshot& m = *stand.settling;
  ASSERT_TRUE(m.model && m.best);
  EXPECT_EQ(static_cast<int>(m.best->states.size()), stand.report->steps + 1) << "the rest shape, then every step";
  EXPECT_EQ(m.best->states.front(), m.model->rest_positions());
  EXPECT_NE(m.best->states.back(), m.best->states.front()) << "it came down on the ground";
  EXPECT_EQ(m.design_revision, tripod->revision());
  EXPECT_FALSE(m.result) << "no result to save, continue from or play on motors";

  Optimization opt;
  EXPECT_FALSE(opt.shown());
  opt.show_settling(stand.settling);
  EXPECT_EQ(opt.shown(), stand.settling.get());
  EXPECT_TRUE(opt.shows_settling());
  EXPECT_FALSE(opt.shown_run()) << "motors and calibration never play the settling";
  // a run publishes a motion: it replaces the settling
  auto run = std::make_shared<OptimizationSnapshot>();
  run->state = JobState::kRunning;
  run->sequence = opt.settling_since + 1;
  run->model = m.model;
  run->best = m.best;
  opt.snapshot = run;
  EXPECT_EQ(opt.shown(), run.get());
  EXPECT_FALSE(opt.shows_settling());
  // a later check's settling is shown over the run's motion; a new design shows neither
  opt.show_settling(stand.settling);
  EXPECT_TRUE(opt.shows_settling());
  opt.forget();
  EXPECT_FALSE(opt.shown());
}

TEST(DesignCompiler, ANewDesignShowsNothingOfThePreviousOne) {
  auto tripod = Document::open(std::string(SINEW_SOURCE_DIR) + "/robots/tripod.json");
  ASSERT_TRUE(tripod.ok());
  DesignCompiler c;
  const auto t0 = Clock::now();
  while (!c.up_to_date(*tripod) && std::chrono::duration<double>(Clock::now() - t0).count() < 30) {
    c.poll(*tripod);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(c.model) << c.problem;
  EXPECT_FALSE(c.model->motor_nodes.empty());
  Document blank = Document::blank("untitled");
  c.reset();
  c.poll(blank);
  EXPECT_FALSE(c.model) << "the Material panel would show the Tripod's carrying nodes";
  EXPECT_TRUE(c.problem.empty());
}

TEST(RolloutEstimate, MatchesTheBenchmarkedRobots) {
  EXPECT_NEAR(estimated_rollout_seconds(626, 168), 2.64, 0.05);  // the Puppy: 2.66 s measured
  EXPECT_NEAR(estimated_rollout_seconds(3324, 168), 32.2, 0.15 * 32.2);  // the fine Puppy: 32.2 s
  EXPECT_GT(estimated_rollout_seconds(13367, 168), 200.0);  // the default mesh: minutes a rollout
}


// ---------------------------------------------------------------- tracking and calibration

TEST(Tracking, MarkerNamesThatDoNotMatchAreToldInWords) {
  RobotSpec spec;
  TrackingData t;
  t.markers = {"m1", "head", "tail"};
  EXPECT_NE(marker_mismatch(spec, t).find("no markers yet"), std::string::npos) << marker_mismatch(spec, t);
  spec.markers = {{"m1", {0, 0, 0}}, {"m2", {0, 0, 0}}};
  const std::string m = marker_mismatch(spec, t);
  EXPECT_NE(m.find("the tracking file has no marker named m2"), std::string::npos) << m;
  EXPECT_NE(m.find("the robot has no marker named head, tail"), std::string::npos) << m;
  spec.markers = {{"head", {0, 0, 0}}, {"m1", {0, 0, 0}}, {"tail", {0, 0, 0}}};
  EXPECT_EQ(marker_mismatch(spec, t), "");
  spec.markers = {{"a", {0, 0, 0}}};
  EXPECT_NE(marker_mismatch(spec, t).find("no marker matches"), std::string::npos);
}

TEST(Tracking, ATrackedMarkerIsInterpolatedBetweenFramesAndMissingWhereOccluded) {
  auto d = parse_tracking("t,marker,x,y,z\n0,m1,0,0,0\n0.1,m1,0.01,0.02,0\n0.2,m1,0.02,0.02,0\n0,m2,1,1,1\n0.2,m2,1,1,1\n");
  ASSERT_TRUE(d.ok()) << d.error().message;
  const int m1 = d->marker_index("m1"), m2 = d->marker_index("m2");
  auto p = tracked_position(*d, m1, 0.05);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 0.005, 1e-12);
  EXPECT_NEAR(p->y(), 0.01, 1e-12);
  EXPECT_TRUE(tracked_position(*d, m1, 0.2));
  EXPECT_FALSE(tracked_position(*d, m1, 0.25)) << "after the tracked time";
  EXPECT_FALSE(tracked_position(*d, m2, 0.05)) << "m2 was not seen at 0.1 s: missing, never zero";
  EXPECT_TRUE(tracked_position(*d, m2, 0.0));
  EXPECT_FALSE(tracked_position(*d, -1, 0.0));
}

// the Tripod simulated for 20 steps (the shown motion), "real" tracking made from the same
// controls at a stiffer foam: the fit runs in the background, the design does not change
// until Apply, Apply is one undo step, and earlier results are stale afterwards
// the test box with its side cable, made in the editor; a co-design run of its walk to the end
struct CodesignedBox {
  Document doc = Document::blank("box");
  Optimization opt;
  Log log;
  GaitSettings gait;
};
void codesign_box(CodesignedBox& b) {
  const sinew::testing::BoxRobot box = sinew::testing::make_box_robot();
  if (!b.doc.mesh()) {
    b.doc.set_mesh(make_body_mesh(box.mesh, std::nullopt, false), "Tetrahedralize");
    b.doc.edit("Cables", [&](RobotSpec& s) {
      s.cables = box.spec.cables;
      s.motors = box.spec.motors;
      s.material = box.spec.material;
      s.motor_mass = box.spec.motor_mass;
    }, 0);
  }
  b.gait = sinew::testing::short_gait();
  b.gait.name = "walk";
  b.gait.iterations = 3;
  b.gait.initial_keyframes = {{"m0", {0.004, 0.008, 0.004, 0.0}}};
  b.opt.optimize_cables = true;
  ASSERT_TRUE(b.opt.start(b.doc, b.gait, false, b.log)) << b.log.status();
  const auto t0 = Clock::now();
  while (b.opt.busy() && std::chrono::duration<double>(Clock::now() - t0).count() < 120)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  b.opt.poll(b.log);
  ASSERT_EQ(b.opt.snapshot->state, JobState::kFinished) << b.opt.snapshot->message;
}

TEST(Optimization, CodesignedCablesAreAcceptedAsOneUndoStep) {
  CodesignedBox b;
  codesign_box(b);
  Document& doc = b.doc;
  Optimization& opt = b.opt;
  ASSERT_TRUE(opt.design_pending(doc));
  ASSERT_TRUE(opt.candidate_cables(doc)) << "the viewport shows the cables found until they are accepted or discarded";
  EXPECT_FALSE(opt.result_for(doc)) << "the motion is of other cables than the design's";
  const RobotSpec before = doc.spec();
  const RobotSpec found = *opt.snapshot->found_spec;
  const std::uint64_t revision = doc.revision();
  ASSERT_TRUE(opt.accept_design(doc, b.log)) << b.log.status();
  EXPECT_GT(doc.revision(), revision);
  EXPECT_EQ(doc.undo_label(), "Accept co-designed cables");
  ASSERT_EQ(doc.spec().cables.size(), 1u);
  EXPECT_EQ(doc.spec().cables[0].points, found.cables[0].points);
  EXPECT_EQ(doc.spec().cables[0].assembly_length, found.cables[0].assembly_length);
  EXPECT_EQ(doc.spec().motors[0].min_contraction, found.motors[0].min_contraction);
  EXPECT_EQ(doc.spec().motors[0].max_contraction, found.motors[0].max_contraction);
  EXPECT_NE(doc.spec().cables[0].points, before.cables[0].points) << "by position now, where the run left them";
  EXPECT_EQ(doc.spec().material, before.material) << "nothing else changed";
  // decided: nothing pending, the design's own cables drawn, and the run's motion is the design's now
  EXPECT_FALSE(opt.design_pending(doc));
  EXPECT_FALSE(opt.candidate_cables(doc));
  opt.poll(b.log);
  EXPECT_EQ(opt.snapshot->design_revision, doc.revision()) << "still after the next poll";
  EXPECT_TRUE(opt.result_for(doc)) << "Save keeps the co-design's result with the accepted design";
  EXPECT_FALSE(opt.accept_design(doc, b.log)) << "accepted once";
  // one undo brings the old cables and motor ranges back
  doc.undo();
  EXPECT_EQ(doc.spec().cables, before.cables);
  EXPECT_EQ(doc.spec().motors, before.motors);
  EXPECT_EQ(doc.undo_label(), "Cables");
  EXPECT_FALSE(opt.result_for(doc)) << "the motion is of the accepted cables, not these";
  doc.redo();
  EXPECT_EQ(doc.spec().cables[0].points, found.cables[0].points);
}

TEST(Optimization, DiscardedCodesignedCablesLeaveTheDesignAsItWas) {
  CodesignedBox b;
  codesign_box(b);
  ASSERT_TRUE(b.opt.design_pending(b.doc));
  const RobotSpec before = b.doc.spec();
  const std::uint64_t revision = b.doc.revision();
  b.opt.discard_design(b.doc, b.log);
  EXPECT_EQ(b.doc.spec(), before);
  EXPECT_EQ(b.doc.revision(), revision);
  EXPECT_FALSE(b.opt.design_pending(b.doc));
  EXPECT_FALSE(b.opt.candidate_cables(b.doc));
  EXPECT_FALSE(b.opt.shown()) << "the motion was of the discarded cables";
  EXPECT_NE(b.log.status().find("discarded"), std::string::npos) << b.log.status();
  // an edit after a run: its cables are for an earlier design and cannot be accepted
  codesign_box(b);
  ASSERT_TRUE(b.opt.design_pending(b.doc));
  b.doc.edit("Density", [](RobotSpec& s) { s.material.density *= 2; });
  EXPECT_FALSE(b.opt.design_pending(b.doc));
  EXPECT_FALSE(b.opt.candidate_cables(b.doc));
  EXPECT_FALSE(b.opt.accept_design(b.doc, b.log));
  EXPECT_TRUE(b.log.status_is_error());
}

TEST(Optimization, CodesignWithoutCablesIsRefusedBeforeItStarts) {
  Document doc = Document::blank("box");
  doc.set_mesh(make_body_mesh(sinew::testing::make_box_robot().mesh, std::nullopt, false), "Tetrahedralize");
  Optimization opt;
  Log log;
  opt.optimize_cables = true;
  EXPECT_FALSE(opt.start(doc, sinew::testing::short_gait(), false, log));
  EXPECT_TRUE(log.status_is_error());
  EXPECT_NE(log.status().find("no cables"), std::string::npos) << log.status();
  EXPECT_FALSE(opt.busy());
}

TEST(Calibration, FitsInTheBackgroundAndAppliesAsOneUndoStep) {
  auto tripod = Document::open(std::string(SINEW_SOURCE_DIR) + "/robots/tripod.json");
  ASSERT_TRUE(tripod.ok()) << tripod.error().message;
  Document doc = std::move(*tripod);
  doc.edit("Markers", [&](RobotSpec& s) { s.markers = spread_markers(doc.mesh()->tets); }, 0);
  ASSERT_EQ(doc.spec().markers.size(), 8u);
  GaitSettings g = selected_gait(doc, Selection{});
  g.iterations = 0;  // simulate the gait's start: the controls "played"
  g.timing.prep_steps = 4;
  g.timing.cycle_steps = 8;
  g.timing.keyframes = 4;
  g.initial_keyframes.clear();
  for (const auto& m : doc.spec().motors) g.initial_keyframes[m.name] = {0.004, 0.008, 0.004, 0.0};
  Optimization opt;
  Log log;
  ASSERT_TRUE(opt.start(doc, g, false, log)) << log.status();
  while (opt.busy()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  opt.poll(log);
  ASSERT_TRUE(opt.shown()) << opt.snapshot->message;
  const OptimizationSnapshot* shown = opt.shown();
  ASSERT_GT(shown->controls.rows(), 0);

  // the "real" robot: 25% stiffer; the tracking as a camera would give it (0.2 mm noise)
  RobotSpec real = doc.spec();
  real.material.youngs_modulus *= 1.25;
  auto markers = simulate_markers(real, doc.mesh()->tets, shown->controls);
  ASSERT_TRUE(markers.ok()) << markers.error().message;
  std::vector<std::string> names;
  for (const auto& m : real.markers) names.push_back(m.name);
  Tracking tracking;
  tracking.data = std::make_shared<const TrackingData>(synthetic_tracking(*markers, names, real.simulation.time_step, 2e-4, 7));
  tracking.path = "synthetic";
  tracking.check(doc.spec());
  EXPECT_EQ(tracking.mismatch, "");

  Calibration cal;
  cal.settings.fit = {ModelParameter::kYoungsModulus};
  cal.settings.max_iterations = 4;
  const RobotSpec before = doc.spec();
  const auto revision = doc.revision();
  ASSERT_TRUE(cal.start(doc, shown, tracking, log)) << log.status();
  EXPECT_FALSE(cal.can_apply(doc)) << "nothing to apply while it runs";
  const auto t0 = Clock::now();
  while (cal.busy() && std::chrono::duration<double>(Clock::now() - t0).count() < 300)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  cal.poll(log);
  ASSERT_EQ(cal.snapshot->state, JobState::kFinished) << cal.snapshot->message;
  ASSERT_TRUE(cal.snapshot->report);
  EXPECT_GE(cal.snapshot->iterations.size(), 2u) << "live: one snapshot entry an iteration";
  EXPECT_EQ(robot_to_json(doc.spec()), robot_to_json(before)) << "nothing of the design changes until Apply";
  EXPECT_EQ(doc.revision(), revision);
  const double fitted = cal.snapshot->report->parameters.at(0).value;
  EXPECT_NEAR(fitted, real.material.youngs_modulus, 0.05 * real.material.youngs_modulus);

  // Apply: one undo step; the shown motion (computed before) is stale; it cannot be applied twice
  ASSERT_TRUE(cal.can_apply(doc));
  ASSERT_TRUE(cal.apply(doc, log)) << log.status();
  EXPECT_DOUBLE_EQ(doc.spec().material.youngs_modulus, fitted);
  EXPECT_EQ(doc.undo_label(), "Apply calibration");
  EXPECT_NE(shown->design_revision, doc.revision()) << "the earlier result is stale now";
  EXPECT_FALSE(cal.can_apply(doc));
  EXPECT_FALSE(cal.apply(doc, log));
  doc.undo();
  EXPECT_EQ(robot_to_json(doc.spec()), robot_to_json(before)) << "one undo step takes the whole fit back";
  doc.redo();
  EXPECT_DOUBLE_EQ(doc.spec().material.youngs_modulus, fitted);

  // a fit for a design edited since it started is refused
  EXPECT_FALSE(cal.start(doc, shown, tracking, log)) << "the shown motion is stale now: its controls are refused";
  EXPECT_NE(log.status().find("earlier version of the design"), std::string::npos) << log.status();
  cal.settings.controls_from_file = true;
  cal.settings.controls_path = "/nonexistent/controls.csv";
  EXPECT_FALSE(cal.start(doc, shown, tracking, log));
  EXPECT_NE(log.status().find("calibration not started"), std::string::npos) << log.status();
}

}  // namespace
}  // namespace sinew::ui
