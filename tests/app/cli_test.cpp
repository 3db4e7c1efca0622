// Runs the built `sinew` binary (SINEW_BINARY) on a small box robot generated
// in a temporary folder, and checks exit codes, messages and output files.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../engine/test_robots.hpp"
#include "calib/calibrate.hpp"
#include "common/atomic_file.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/primitives.hpp"
#include "mesh/surface_query.hpp"
#include "model/compile.hpp"
#include "spec/robot_spec.hpp"

#ifndef SINEW_BINARY
#error "SINEW_BINARY must name the sinew executable"
#endif

namespace sinew {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  q += "'";
  return q;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// the box robot of the physics tests, stored as files: box.json + box.mesh
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static int counter = 0;
    dir_ = fs::temp_directory_path() / ("sinew_cli_test_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(dir_);
    testing::BoxRobot robot = testing::make_box_robot();
    robot.spec.body.tet_mesh_path = "box.mesh";
    robot.spec.simulation.steps = 8;
    spec_ = robot.spec;
    ASSERT_TRUE(write_medit(file("box.mesh"), robot.mesh).ok());
    ASSERT_TRUE(save_robot(file("box.json"), robot.spec).ok());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream(file(name), std::ios::binary) << content;
    return file(name);
  }

  // runs `sinew args...` with stdout and stderr captured
  Outcome sinew(const std::string& args) const { return sinew_env("", args); }

  Outcome sinew_without_display(const std::string& args) const {
    return sinew_env("env -u DISPLAY -u WAYLAND_DISPLAY ", args);
  }
  Outcome sinew_env(const std::string& prefix, const std::string& args) const {
    const std::string out = file("stdout.txt"), err = file("stderr.txt");
    const std::string cmd = prefix + quote(SINEW_BINARY) + " " + args + " >" + quote(out) + " 2>" + quote(err);
    const int status = std::system(cmd.c_str());
    Outcome r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  fs::path dir_;
  RobotSpec spec_;
};

#define EXPECT_EXIT_CODE(run, code) EXPECT_EQ((run).exit_code, code) << "stdout:\n" << (run).out << "\nstderr:\n" << (run).err

TEST_F(CliTest, VersionAndHelp) {
  Outcome v = sinew("--version");
  EXPECT_EXIT_CODE(v, 0);
  EXPECT_TRUE(contains(v.out, "sinew ")) << v.out;
  Outcome h = sinew("--help");
  EXPECT_EXIT_CODE(h, 0);
  EXPECT_TRUE(contains(h.out, "--headless")) << h.out;
  EXPECT_TRUE(contains(h.out, "check-derivatives")) << h.out;
  for (const char* cmd : {"simulate", "mesh", "check-derivatives"}) {
    Outcome c = sinew(std::string("--headless ") + cmd + " --help");
    EXPECT_EXIT_CODE(c, 0);
    EXPECT_TRUE(contains(c.out, "--")) << c.out;
  }
}

TEST_F(CliTest, WithoutADisplayTheEditorSaysWhatToDoInstead) {
  // no display: the editor cannot open its window, and says so (with the headless way out)
  for (const std::string& args : {std::string(), quote(file("box.json"))}) {
    Outcome r = sinew_without_display(args);
    EXPECT_EXIT_CODE(r, 1);
    EXPECT_TRUE(contains(r.err, "cannot open a window")) << r.err;
    EXPECT_TRUE(contains(r.err, "headless")) << r.err;
  }
  Outcome two = sinew_without_display(quote(file("box.json")) + " " + quote(file("box.json")));
  EXPECT_EXIT_CODE(two, 2);
  EXPECT_TRUE(contains(two.err, "at most one robot file")) << two.err;
  Outcome r = sinew("simulate " + quote(file("box.json")) + " --out " + quote(file("t.json")));
  EXPECT_EXIT_CODE(r, 2);
  EXPECT_TRUE(contains(r.err, "--headless")) << r.err;
}

TEST_F(CliTest, UnknownCommandsAndOptionsAreBadInput) {
  Outcome r = sinew("--headless frobnicate " + quote(file("box.json")));
  EXPECT_EXIT_CODE(r, 2);
  EXPECT_TRUE(contains(r.err, "unknown command 'frobnicate'")) << r.err;
  EXPECT_TRUE(contains(r.err, "simulate")) << r.err;
  Outcome none = sinew("--headless");
  EXPECT_EXIT_CODE(none, 2);
  EXPECT_TRUE(contains(none.err, "no command")) << none.err;
  Outcome opt = sinew("--headless simulate " + quote(file("box.json")) + " --out " + quote(file("t.json")) + " --fast");
  EXPECT_EXIT_CODE(opt, 2);
  EXPECT_TRUE(contains(opt.err, "--fast")) << opt.err;
  Outcome missing_out = sinew("--headless simulate " + quote(file("box.json")));
  EXPECT_EXIT_CODE(missing_out, 2);
  EXPECT_TRUE(contains(missing_out.err, "--out")) << missing_out.err;
  Outcome bad_steps = sinew("--headless simulate " + quote(file("box.json")) + " --out " + quote(file("t.json")) +
                        " --steps -3");
  EXPECT_EXIT_CODE(bad_steps, 2);
}

TEST_F(CliTest, SimulateWritesTheTrajectory) {
  Outcome r = sinew("--headless simulate " + quote(file("box.json")) + " --steps 5 --out " + quote(file("traj.json")));
  EXPECT_EXIT_CODE(r, 0);
  EXPECT_TRUE(contains(r.out, "settled in")) << r.out;
  EXPECT_TRUE(contains(r.out, "centre of mass")) << r.out;
  EXPECT_TRUE(contains(r.out, "Newton iterations per step")) << r.out;
  EXPECT_TRUE(contains(r.out, "ms")) << r.out;
  EXPECT_TRUE(contains(r.err, "step 5/5")) << r.err;  // progress (stderr is not a terminal here)

  const nlohmann::json j = nlohmann::json::parse(slurp(file("traj.json")));
  const int nodes = 5 * 3 * 3;  // make_box_robot: 4 x 2 x 2 cells
  EXPECT_EQ(j["format"], "sinew-trajectory");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["robot_name"], "box");
  EXPECT_EQ(j["steps"], 5);
  EXPECT_EQ(j["nodes"], nodes);
  EXPECT_EQ(j["complete"], true);
  EXPECT_DOUBLE_EQ(j["dt"].get<double>(), spec_.simulation.time_step);
  ASSERT_EQ(j["states"].size(), 6u);
  EXPECT_EQ(j["states"][5].size(), static_cast<size_t>(3 * nodes));
  EXPECT_EQ(j["com"].size(), 6u);
  ASSERT_EQ(j["reports"].size(), 5u);
  EXPECT_EQ(j["reports"][4]["status"], "converged");
}

TEST_F(CliTest, SimulateDefaultsToTheRobotsStepsAndWritesParaViewFrames) {
  Outcome r = sinew("--headless simulate " + quote(file("box.json")) + " --no-settle --out " + quote(file("traj.json")) +
                " --vtu " + quote(file("frames")));
  EXPECT_EXIT_CODE(r, 0);
  EXPECT_FALSE(contains(r.out, "settled in")) << r.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(file("traj.json")));
  EXPECT_EQ(j["steps"], 8);  // simulation.steps of the robot file
  for (int k = 0; k <= 8; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frames/frame_%04d.vtu", k);
    EXPECT_TRUE(fs::exists(file(name))) << name;
  }
  const std::string pvd = slurp(file("frames/motion.pvd"));
  EXPECT_TRUE(contains(pvd, "frame_0008.vtu")) << pvd;
}

TEST_F(CliTest, SimulateReadsJsonResultAndCsvControls) {
  write("u.json", R"({"dt": 0.033, "motors": [{"name": "m0", "u": [0.0, 0.001, 0.002, 0.003]}]})");
  write("result.json", R"({"objective": 2.0, "controls": {"dt": 0.033, "motors": [{"name": "m0", "u": [0.001]}]}})");
  write("u.csv", "step,m0\n1,0.0\n2,0.002\n3,0.004\n");
  Outcome json = sinew("--headless simulate " + quote(file("box.json")) + " --controls " + quote(file("u.json")) +
                   " --out " + quote(file("a.json")));
  EXPECT_EXIT_CODE(json, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(file("a.json")))["steps"], 4);  // the controls' length
  Outcome result = sinew("--headless simulate " + quote(file("box.json")) + " --controls " + quote(file("result.json")) +
                     " --steps 3 --out " + quote(file("b.json")));
  EXPECT_EXIT_CODE(result, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(file("b.json")))["steps"], 3);  // --steps wins, the last value is held
  Outcome csv = sinew("--headless simulate " + quote(file("box.json")) + " --controls " + quote(file("u.csv")) +
                  " --out " + quote(file("c.json")));
  EXPECT_EXIT_CODE(csv, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(file("c.json")))["steps"], 3);
}

TEST_F(CliTest, BadControlsAreBadInput) {
  write("unknown.csv", "step,m0,tail\n0,0,0\n");
  write("missing.json", R"({"dt": 0.033, "motors": []})");
  write("dt.json", R"({"dt": 0.01, "motors": [{"name": "m0", "u": [0]}]})");
  const std::pair<const char*, const char*> cases[] = {
      {"unknown.csv", "motor 'tail' is not in the robot"},
      {"missing.json", "no values for the robot's motor 'm0'"},
      {"dt.json", "dt = 0.01"},
      {"nope.json", "does not exist"},
  };
  for (const auto& [name, expected] : cases) {
    Outcome r = sinew("--headless simulate " + quote(file("box.json")) + " --controls " + quote(file(name)) + " --out " +
                  quote(file("t.json")));
    EXPECT_EXIT_CODE(r, 2);
    EXPECT_TRUE(contains(r.err, expected)) << name << ": " << r.err;
    EXPECT_FALSE(fs::exists(file("t.json"))) << name;
  }
}

TEST_F(CliTest, MissingAndInvalidRobotFilesAreBadInput) {
  Outcome missing = sinew("--headless simulate " + quote(file("nope.json")) + " --out " + quote(file("t.json")));
  EXPECT_EXIT_CODE(missing, 2);
  EXPECT_TRUE(contains(missing.err, "does not exist")) << missing.err;

  write("garbage.json", "{ this is not json");
  Outcome garbage = sinew("--headless simulate " + quote(file("garbage.json")) + " --out " + quote(file("t.json")));
  EXPECT_EXIT_CODE(garbage, 2);
  EXPECT_TRUE(contains(garbage.err, "garbage.json")) << garbage.err;

  // valid JSON, invalid robot: a negative Young's modulus
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(slurp(file("box.json")));
  j["material"]["youngs_modulus"] = -1.0;
  write("invalid.json", j.dump(2));
  Outcome invalid = sinew("--headless simulate " + quote(file("invalid.json")) + " --out " + quote(file("t.json")));
  EXPECT_EXIT_CODE(invalid, 2);
  EXPECT_TRUE(contains(invalid.err, "youngs_modulus")) << invalid.err;

  // valid robot file whose mesh is missing
  fs::remove(file("box.mesh"));
  Outcome no_mesh = sinew("--headless check-derivatives " + quote(file("box.json")));
  EXPECT_EXIT_CODE(no_mesh, 2);
  EXPECT_TRUE(contains(no_mesh.err, "box.mesh")) << no_mesh.err;
  EXPECT_FALSE(fs::exists(file("t.json")));
}

TEST_F(CliTest, UnwritableOutputIsReportedBeforeSimulating) {
  Outcome r = sinew("--headless simulate " + quote(file("box.json")) + " --out " + quote(file("no/such/folder/t.json")));
  EXPECT_EXIT_CODE(r, 2);
  EXPECT_TRUE(contains(r.err, "does not exist")) << r.err;
  EXPECT_FALSE(contains(r.out, "simulating")) << r.out;
}

TEST_F(CliTest, AStepThatDoesNotConvergeStopsAndKeepsTheTrajectory) {
  // one Newton iteration and an unreachable tolerance: the first step cannot converge
  RobotSpec s = spec_;
  s.simulation.max_newton_iterations = 1;
  s.simulation.newton_tolerance = 1e-14;
  ASSERT_TRUE(save_robot(file("strict.json"), s).ok());
  Outcome r = sinew("--headless simulate " + quote(file("strict.json")) + " --no-settle --steps 5 --out " +
                quote(file("t.json")));
  EXPECT_EXIT_CODE(r, 1);
  EXPECT_TRUE(contains(r.err, "step 1 of 5 did not converge")) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(file("t.json")));
  EXPECT_EQ(j["complete"], false);
  EXPECT_EQ(j["steps"], 1);
  EXPECT_EQ(j["states"].size(), 2u);
  EXPECT_EQ(j["reports"][0]["status"], "iteration limit");
}

TEST_F(CliTest, CheckDerivativesPassesOnTheBox) {
  Outcome r = sinew("--headless check-derivatives " + quote(file("box.json")) + " --columns 12 --seed 3");
  EXPECT_EXIT_CODE(r, 0);
  EXPECT_TRUE(contains(r.out, "PASS")) << r.out;
  EXPECT_FALSE(contains(r.out, "FAIL")) << r.out;
  EXPECT_TRUE(contains(r.out, "checks passed")) << r.out;
}

TEST_F(CliTest, MeshWritesTetMeshesAndARobotSkeleton) {
  const RowMatrixX3i surface = boundary_triangles(make_box_tets({2, 1, 1}, 2, 1, 1));
  const TetMesh box = make_box_tets({2, 1, 1}, 2, 1, 1);
  std::string obj;
  for (Eigen::Index i = 0; i < box.nodes.rows(); ++i)
    obj += "v " + std::to_string(box.nodes(i, 0)) + " " + std::to_string(box.nodes(i, 1)) + " " +
           std::to_string(box.nodes(i, 2)) + "\n";
  for (Eigen::Index f = 0; f < surface.rows(); ++f)
    obj += "f " + std::to_string(surface(f, 0) + 1) + " " + std::to_string(surface(f, 1) + 1) + " " +
           std::to_string(surface(f, 2) + 1) + "\n";
  write("block.obj", obj);

  Outcome vtu = sinew("--headless mesh " + quote(file("block.obj")) + " --scale 0.02 --out " + quote(file("block.vtu")));
  EXPECT_EXIT_CODE(vtu, 0);
  EXPECT_TRUE(contains(vtu.out, "closed")) << vtu.out;
  EXPECT_TRUE(contains(vtu.out, "tets")) << vtu.out;
  EXPECT_TRUE(fs::exists(file("block.vtu")));

  Outcome medit = sinew("--headless mesh " + quote(file("block.obj")) + " --scale 0.02 --out " + quote(file("b.mesh")));
  EXPECT_EXIT_CODE(medit, 0);
  EXPECT_TRUE(read_medit(file("b.mesh")).ok());

  Outcome robot = sinew("--headless mesh " + quote(file("block.obj")) + " --scale 0.02 --up z --max-volume 1e-6 --out " +
                    quote(file("block.json")));
  EXPECT_EXIT_CODE(robot, 0);
  auto spec = load_robot(file("block.json"));
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  EXPECT_EQ(spec->body.tet_mesh_path, "block.mesh");
  EXPECT_TRUE(spec->cables.empty());
  EXPECT_TRUE(fs::exists(file("block.mesh")));
  Outcome sim = sinew("--headless simulate " + quote(file("block.json")) + " --steps 2 --out " + quote(file("t.json")));
  EXPECT_EXIT_CODE(sim, 0);
}

TEST_F(CliTest, MeshInputErrors) {
  Outcome missing = sinew("--headless mesh " + quote(file("nope.obj")));
  EXPECT_EXIT_CODE(missing, 2);
  EXPECT_TRUE(contains(missing.err, "does not exist")) << missing.err;
  write("junk.obj", "this is not a mesh\n");
  Outcome junk = sinew("--headless mesh " + quote(file("junk.obj")));
  EXPECT_EXIT_CODE(junk, 2);
  Outcome ext = sinew("--headless mesh " + quote(file("nope.obj")) + " --out " + quote(file("x.stl")));
  EXPECT_EXIT_CODE(ext, 2);
  EXPECT_TRUE(contains(ext.err, ".vtu")) << ext.err;
  Outcome up = sinew("--headless mesh " + quote(file("nope.obj")) + " --up w");
  EXPECT_EXIT_CODE(up, 2);
  // an open surface (one triangle) cannot be meshed: the job fails
  write("open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  Outcome open = sinew("--headless mesh " + quote(file("open.obj")));
  EXPECT_EXIT_CODE(open, 1);
}

// a surface as exporters often write it (every triangle with its own vertices, some
// inside out, one repeated and one collapsed) cannot be meshed as it is; --repair welds,
// cleans and orients it, and the mesh that comes out has only positive tets
TEST_F(CliTest, MeshRepairMakesATriangleSoupMeshable) {
  const TetMesh box = make_box_tets({2, 1, 1}, 2, 1, 1);
  const RowMatrixX3i surface = boundary_triangles(box);
  std::string obj;
  int v = 0;
  // each copy of a corner a little off (1e-9 of the size, as float round-off leaves it),
  // so the importer's exact join leaves them apart and only the repair's weld joins them
  auto vertex = [&](int node) {
    char line[128];
    const double e = 1e-9 * (v % 5);
    std::snprintf(line, sizeof line, "v %.12f %.12f %.12f\n", box.nodes(node, 0) + e, box.nodes(node, 1) - e,
                  box.nodes(node, 2) + e);
    obj += line;
    return ++v;
  };
  auto face = [&](int a, int b, int c) {
    const int i = vertex(a), j = vertex(b), k = vertex(c);
    obj += "f " + std::to_string(i) + " " + std::to_string(j) + " " + std::to_string(k) + "\n";
  };
  for (Eigen::Index f = 0; f < surface.rows(); ++f) {
    if (f % 3 == 1) face(surface(f, 0), surface(f, 2), surface(f, 1));  // inside out
    else face(surface(f, 0), surface(f, 1), surface(f, 2));
  }
  face(surface(0, 0), surface(0, 1), surface(0, 2));  // repeated
  face(surface(0, 0), surface(0, 0), surface(0, 1));  // collapsed
  write("soup.obj", obj);

  Outcome plain = sinew("--headless mesh " + quote(file("soup.obj")) + " --scale 0.02 --out " + quote(file("plain.mesh")));
  EXPECT_EXIT_CODE(plain, 1);
  EXPECT_TRUE(contains(plain.err, "--repair")) << plain.err;
  EXPECT_FALSE(fs::exists(file("plain.mesh")));

  Outcome fixed = sinew("--headless mesh " + quote(file("soup.obj")) + " --scale 0.02 --repair --out " + quote(file("fixed.mesh")));
  EXPECT_EXIT_CODE(fixed, 0);
  EXPECT_TRUE(contains(fixed.out, "duplicate vertices welded")) << fixed.out;
  EXPECT_TRUE(contains(fixed.out, "degenerate triangles removed")) << fixed.out;
  EXPECT_TRUE(contains(fixed.out, "duplicate triangles removed")) << fixed.out;
  EXPECT_TRUE(contains(fixed.out, "flipped")) << fixed.out;
  auto tets = read_medit(file("fixed.mesh"));
  ASSERT_TRUE(tets.ok()) << tets.error().message;
  ASSERT_GT(tets->tets.rows(), 0);
  double volume = 0;
  for (Eigen::Index t = 0; t < tets->tets.rows(); ++t) {
    const Eigen::Vector3d a = tets->nodes.row(tets->tets(t, 0)), b = tets->nodes.row(tets->tets(t, 1)),
                          c = tets->nodes.row(tets->tets(t, 2)), d = tets->nodes.row(tets->tets(t, 3));
    const double vt = (b - a).cross(c - a).dot(d - a) / 6;
    EXPECT_GT(vt, 0) << "tet " << t;
    volume += vt;
  }
  // the box is 2 x 1 x 1 at a scale of 0.02
  EXPECT_NEAR(volume, 2 * 0.02 * 0.02 * 0.02, 1e-9);
}

}  // namespace
}  // namespace sinew

namespace sinew {
namespace {

// calibrate: the box with markers, tracking simulated at a known modulus and written as a
// plain CSV, the robot file's modulus a factor of 2 off; CAL.json, the plot and --apply
TEST_F(CliTest, CalibrateFitsTheModulusAndAppliesIt) {
  RobotSpec truth = spec_;
  const TetMesh mesh = testing::make_box_robot().mesh;
  truth.markers = spread_markers(mesh);
  truth.cables[0].stiffness = 50;
  truth.simulation.newton_tolerance = 1e-9;
  Eigen::MatrixXd u(20, 1);
  for (int k = 0; k < 20; ++k) u(k, 0) = 0.012 * std::sin(M_PI * k / 19.0);
  auto sim = simulate_markers(truth, mesh, u);
  ASSERT_TRUE(sim) << sim.error().message;
  std::vector<std::string> names;
  for (const auto& m : truth.markers) names.push_back(m.name);
  write("track.csv", tracking_to_csv(synthetic_tracking(*sim, names, truth.simulation.time_step, 1e-5, 4)));
  std::string csv = "step,m0\n";
  for (int k = 0; k < 20; ++k) csv += std::to_string(k + 1) + "," + std::to_string(u(k, 0)) + "\n";
  write("played.csv", csv);
  RobotSpec start = truth;
  start.material.youngs_modulus = 2 * truth.material.youngs_modulus;
  ASSERT_TRUE(save_robot(file("marked.json"), start).ok());

  Outcome run = sinew("--headless calibrate " + quote(file("marked.json")) + " --tracking " + quote(file("track.csv")) +
                      " --controls " + quote(file("played.csv")) + " --fit youngs_modulus --out " + quote(file("cal.json")) +
                      " --apply " + quote(file("fitted.json")));
  EXPECT_EXIT_CODE(run, 0);
  EXPECT_TRUE(contains(run.out, "youngs_modulus")) << run.out;
  const auto cal = nlohmann::json::parse(slurp(file("cal.json")));
  EXPECT_EQ(cal["format"], "sinew-calibration");
  const double fitted = cal["parameters"]["youngs_modulus"]["value"];
  EXPECT_NEAR(fitted / truth.material.youngs_modulus, 1.0, 0.01);
  EXPECT_DOUBLE_EQ(cal["parameters"]["youngs_modulus"]["initial"].get<double>(), start.material.youngs_modulus);
  EXPECT_LT(cal["rms_error_after_m"].get<double>(), cal["rms_error_before_m"].get<double>());
  EXPECT_TRUE(fs::exists(file("cal.svg")));
  auto applied = load_robot(file("fitted.json"));
  ASSERT_TRUE(applied) << applied.error().message;
  EXPECT_DOUBLE_EQ(applied->material.youngs_modulus, fitted);
  EXPECT_EQ(applied->markers, start.markers);

  // bad input: an unknown parameter, a tracking file with a broken line; nothing is written
  Outcome unknown = sinew("--headless calibrate " + quote(file("marked.json")) + " --tracking " + quote(file("track.csv")) +
                          " --controls " + quote(file("played.csv")) + " --fit stiffness --out " + quote(file("x.json")));
  EXPECT_EXIT_CODE(unknown, 2);
  EXPECT_TRUE(contains(unknown.err, "cable_stiffness")) << unknown.err;  // the list of fittable ones
  write("bad.csv", "t,marker,x,y,z\n0,front_low,0,0,0\n0.033,front_low,0,zero,0\n");
  Outcome bad = sinew("--headless calibrate " + quote(file("marked.json")) + " --tracking " + quote(file("bad.csv")) +
                      " --controls " + quote(file("played.csv")) + " --fit youngs_modulus --out " + quote(file("y.json")));
  EXPECT_EXIT_CODE(bad, 2);
  EXPECT_TRUE(contains(bad.err, "line 3, column 4")) << bad.err;
  EXPECT_FALSE(fs::exists(file("x.json")));
  EXPECT_FALSE(fs::exists(file("y.json")));

  // the same fit as a sweep task, over the Poisson ratio held fixed, on two local processes
  write("calib_sweep.json", R"({"robot": "marked.json",
    "task": {"kind": "calibrate", "tracking": "track.csv", "controls": "played.csv", "fit": "youngs_modulus", "iterations": 6},
    "parameters": [{"path": "material.poisson_ratio", "values": [0.3, 0.35]}]})");
  Outcome sweep = sinew("--headless sweep " + quote(file("calib_sweep.json")) + " --out " + quote(file("calib_runs")) + " --jobs 2");
  EXPECT_EXIT_CODE(sweep, 0);
  for (int t = 0; t < 2; ++t) {
    const fs::path result = fs::path(file("calib_runs")) / "tasks" / (t == 0 ? "0000" : "0001") / "result.json";
    ASSERT_TRUE(fs::exists(result)) << result;
    EXPECT_EQ(nlohmann::json::parse(slurp(result))["format"], "sinew-calibration");
  }
  Outcome collect = sinew("--headless sweep-collect " + quote(file("calib_runs")) + " --no-plots");
  EXPECT_EXIT_CODE(collect, 0);
  const std::string table = slurp(fs::path(file("calib_runs")) / "table.csv");
  EXPECT_TRUE(contains(table, "rms_error_after_m,youngs_modulus,youngs_modulus_std_error")) << table;
  EXPECT_FALSE(contains(table, ",,,")) << table;  // every figure filled
}

// two boxes exported as one surface cross each other: TetGen refuses them, and --repair,
// finding that the safe repairs leave the crossings, wraps them into a solid and says the
// shape error; the fitted length and the ground contact survive meshing at a budget
TEST_F(CliTest, MeshRepairWrapsOverlappingPartsIntoASolid) {
  std::string obj;
  int base = 0;
  auto box = [&](double x0, double y0, double z0, double x1, double y1, double z1) {
    for (int i = 0; i < 8; ++i) {
      char line[128];
      std::snprintf(line, sizeof line, "v %g %g %g\n", (i & 1) ? x1 : x0, (i & 2) ? y1 : y0, (i & 4) ? z1 : z0);
      obj += line;
    }
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
      obj += "f " + std::to_string(base + q[0] + 1) + " " + std::to_string(base + q[1] + 1) + " " +
             std::to_string(base + q[2] + 1) + "\n";
      obj += "f " + std::to_string(base + q[0] + 1) + " " + std::to_string(base + q[2] + 1) + " " +
             std::to_string(base + q[3] + 1) + "\n";
    }
    base += 8;
  };
  box(0, 0, 0, 10, 4, 4);
  box(3, 1, 1, 6, 7, 3);  // a mast through the top
  write("crossing.obj", obj);
  const std::string args = " --fit-length 0.13 --on-ground --max-nodes 500";
  Outcome plain = sinew("--headless mesh " + quote(file("crossing.obj")) + args);
  EXPECT_EXIT_CODE(plain, 1);
  EXPECT_TRUE(contains(plain.err, "intersects itself")) << plain.err;
  EXPECT_TRUE(contains(plain.err, "--repair wraps it into a solid")) << plain.err;

  Outcome fixed = sinew("--headless mesh " + quote(file("crossing.obj")) + args + " --repair --out " +
                        quote(file("fixed.mesh")));
  EXPECT_EXIT_CODE(fixed, 0);
  EXPECT_TRUE(contains(fixed.out, "wrapping it into a solid")) << fixed.out;
  EXPECT_TRUE(contains(fixed.out, "shape error: at most")) << fixed.out;
  EXPECT_TRUE(contains(fixed.out, "placement kept")) << fixed.out;
  auto tets = read_medit(file("fixed.mesh"));
  ASSERT_TRUE(tets.ok()) << tets.error().message;
  EXPECT_LE(tets->nodes.rows(), 500);
  const Eigen::RowVector3d size = tets->nodes.colwise().maxCoeff() - tets->nodes.colwise().minCoeff();
  EXPECT_NEAR(std::max(size.x(), size.z()), 0.13, 0.01 * 0.13);
  EXPECT_NEAR(tets->nodes.col(1).minCoeff(), 0.0, 1e-12);
  EXPECT_EQ(analyze_tets(*tets).inverted_or_flat, 0);
}

}  // namespace
}  // namespace sinew

namespace sinew {
namespace {

TEST_F(CliTest, RigSuggestsCablesForThePuppyAndRefusesABodyOffTheGround) {
  const std::string puppy = std::string(SINEW_SOURCE_DIR) + "/robots/puppy.json";
  Outcome r = sinew("--headless rig " + quote(puppy) + " --out " + quote(file("rigged.json")));
  EXPECT_EXIT_CODE(r, 0);
  EXPECT_TRUE(contains(r.out, "4 legs")) << r.out;
  EXPECT_TRUE(contains(r.out, "8 cables, 8 motors (8 with a mirror partner")) << r.out;
  EXPECT_TRUE(contains(r.out, ": it stands")) << r.out;
  auto rigged = load_robot(file("rigged.json"));  // its mesh path is rebased to the new folder
  ASSERT_TRUE(rigged.ok()) << rigged.error().message;
  EXPECT_EQ(rigged->cables.size(), 8u);
  EXPECT_EQ(rigged->cables[0].name, "front_left_fwd");
  EXPECT_TRUE(compile_model(*rigged).ok());
  Outcome one = sinew("--headless rig " + quote(puppy) + " --per-leg 1 --no-settle --out " + quote(file("one.json")));
  EXPECT_EXIT_CODE(one, 0);
  EXPECT_TRUE(contains(one.out, "4 cables, 4 motors")) << one.out;
  EXPECT_TRUE(contains(one.out, "back face")) << one.out;

  // a box 1 cm above the ground: no feet, bad input, and what to do
  RobotSpec lifted = spec_;
  lifted.body.tet_mesh_path = "lifted.mesh";
  ASSERT_TRUE(write_medit(file("lifted.mesh"), make_box_tets({0.04, 0.02, 0.03}, 2, 2, 2, Eigen::Vector3d(0, 0.01, 0))).ok());
  ASSERT_TRUE(save_robot(file("lifted.json"), lifted).ok());
  Outcome off = sinew("--headless rig " + quote(file("lifted.json")) + " --out " + quote(file("x.json")));
  EXPECT_EXIT_CODE(off, 2);
  EXPECT_TRUE(contains(off.err, "touches the ground")) << off.err;
  EXPECT_TRUE(contains(off.err, "--on-ground")) << off.err;
  EXPECT_FALSE(fs::exists(file("x.json")));
  Outcome bad = sinew("--headless rig " + quote(puppy) + " --per-leg 3 --out " + quote(file("y.json")));
  EXPECT_EXIT_CODE(bad, 2);
}

TEST_F(CliTest, CheckSaysWhetherItStandsAndApplyWritesAdviceThatWorks) {
  const std::string puppy = std::string(SINEW_SOURCE_DIR) + "/robots/puppy.json";
  Outcome ok = sinew("--headless check " + quote(puppy));
  EXPECT_EXIT_CODE(ok, 0);
  EXPECT_TRUE(contains(ok.out, "verdict: stands")) << ok.out;
  // a soft slab under a heavy assembly squashes: the advice, applied, stands
  RobotSpec slab = spec_;
  slab.cables.clear();
  slab.motors.clear();
  slab.gaits.clear();
  slab.material.youngs_modulus = 2e3;
  slab.motor_mass.mass = 0.5;
  slab.body.tet_mesh_path = "slab.mesh";
  ASSERT_TRUE(write_medit(file("slab.mesh"), make_box_tets({0.06, 0.015, 0.06}, 4, 2, 4)).ok());
  ASSERT_TRUE(save_robot(file("slab.json"), slab).ok());
  Outcome soft = sinew("--headless check " + quote(file("slab.json")) + " --json");
  EXPECT_EXIT_CODE(soft, 1);
  const nlohmann::json j = nlohmann::json::parse(soft.out);
  EXPECT_EQ(j["verdict"], "squashes");
  ASSERT_FALSE(j["advice"].empty());
  EXPECT_EQ(j["advice"][0]["field"], "material.youngs_modulus");
  EXPECT_TRUE(j["advice_verified"].get<bool>());
  fs::create_directories(file("fixed"));
  Outcome applied = sinew("--headless check " + quote(file("slab.json")) + " --apply " + quote(file("fixed/slab.json")));
  EXPECT_EXIT_CODE(applied, 0);
  Outcome again = sinew("--headless check " + quote(file("fixed/slab.json")) + " --no-advice");  // its mesh path rebased
  EXPECT_EXIT_CODE(again, 0);
  EXPECT_TRUE(contains(again.out, "verdict: stands")) << again.out << again.err;
}


// ---- co-design: optimize --design cable_points, --robot-out, --perturb-points, and their checks ----

// the box with a short walk (a given start: no gait discovery), as walk.json beside box.mesh
std::string write_walking_box(const fs::path& dir, RobotSpec spec, int iterations) {
  GaitSettings g = testing::short_gait();
  g.name = "walk";
  g.iterations = iterations;
  g.initial_keyframes = {{"m0", {0.004, 0.008, 0.004, 0.0}}};
  spec.gaits["walk"] = g;
  const std::string path = (dir / "walk.json").string();
  EXPECT_TRUE(save_robot(path, spec).ok());
  return path;
}

std::vector<Eigen::Vector3d> design_points(const nlohmann::json& cables) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& c : cables)
    for (const auto& p : c.at("points")) out.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  return out;
}

TEST_F(CliTest, CodesignWritesTheDesignItFoundAndTheRobotFile) {
  const std::string robot = write_walking_box(dir_, spec_, 2);
  Outcome r = sinew("--headless optimize " + quote(robot) + " --gait walk --design cable_points --robot-out " +
                    quote(file("new.json")) + " --out " + quote(file("r.json")));
  EXPECT_EXIT_CODE(r, 0);
  EXPECT_TRUE(contains(r.out, "co-design iteration 1 of at most 2")) << r.out;
  EXPECT_TRUE(contains(r.out, "co-design done after")) << r.out;
  EXPECT_TRUE(contains(r.out, "cycles 3-4")) << r.out;
  // the result: the usual record plus the design, where it started and what it found
  const auto j = nlohmann::json::parse(slurp(file("r.json")));
  ASSERT_TRUE(j.contains("design")) << j.dump(1);
  EXPECT_EQ(j["design"]["variables"], "cable_points");
  const auto start = design_points(j["design"]["start"]), found = design_points(j["design"]["found"]);
  ASSERT_EQ(start.size(), 3u);
  ASSERT_EQ(found.size(), 3u);
  EXPECT_TRUE(j.contains("controls") || j.contains("keyframes")) << "a result file the editor and play can read";
  EXPECT_TRUE(fs::exists(file("r.csv")));
  // the robot file: loads, finds its mesh, its points are the design found, on the surface
  auto spec = load_robot(file("new.json"));
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  auto mesh = load_body_mesh(*spec);
  ASSERT_TRUE(mesh.ok()) << mesh.error().message;
  ASSERT_EQ(spec->cables.size(), 1u);
  ASSERT_EQ(spec->cables[0].points.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const auto& p = spec->cables[0].points[i].position;
    ASSERT_TRUE(p.has_value()) << "written by position";
    const Eigen::Vector3d q((*p)[0], (*p)[1], (*p)[2]);
    EXPECT_LT((q - found[i]).norm(), 1e-9);
    EXPECT_LT(closest_surface_point(mesh->nodes, boundary_triangles(*mesh), q).distance, 1e-9);
  }
  EXPECT_TRUE(compile_model(*spec, *mesh).ok());
  // the rest of the robot is the one optimized
  EXPECT_EQ(spec->material, spec_.material);
  EXPECT_EQ(spec->motors.size(), spec_.motors.size());
}

TEST_F(CliTest, CodesignFlagsAreCheckedBeforeAnythingRuns) {
  const std::string robot = write_walking_box(dir_, spec_, 2);
  const std::string base = "--headless optimize " + quote(robot) + " --gait walk --out " + quote(file("r.json"));
  struct Case {
    std::string args, says;
  };
  const std::vector<Case> cases = {
      {" --design spool_radius", "spool_radius and motor_range are not design variables yet"},
      {" --design cable_points,motor_range", "not design variables yet"},
      {" --design cable_pints", "'cable_pints' is not a design variable"},
      {" --design ''", "give the design variables"},
      {" --robot-out " + quote(file("new.json")), "give --design cable_points"},
      {" --trust-radius 1", "give --design cable_points"},
      {" --turning-weight 0.01", "give --design cable_points"},
      {" --perturb-seed 4", "give --perturb-points"},
      {" --design cable_points --trust-radius 0", "--trust-radius"},
      {" --design cable_points --turning-weight -1", "--turning-weight"},
      {" --perturb-points -2", "--perturb-points"},
      {" --design cable_points --robot-out " + quote(file("no/such/folder/new.json")), "does not exist"},
  };
  for (const Case& c : cases) {
    Outcome r = sinew(base + c.args);
    EXPECT_EXIT_CODE(r, 2) << c.args;
    EXPECT_TRUE(contains(r.err, c.says)) << c.args << ": " << r.err;
    EXPECT_FALSE(contains(r.out, "iteration")) << c.args << ": refused before optimizing\n" << r.out;
    EXPECT_FALSE(fs::exists(file("r.json"))) << c.args;
    EXPECT_FALSE(fs::exists(file("new.json"))) << c.args;
  }
  // a robot without cables has nothing to co-design
  RobotSpec bare = spec_;
  bare.cables.clear();
  bare.motors.clear();
  const std::string bare_robot = write_walking_box(dir_, bare, 1);
  Outcome r = sinew("--headless optimize " + quote(bare_robot) + " --gait walk --design cable_points --out " +
                    quote(file("r.json")));
  EXPECT_EXIT_CODE(r, 2);
  EXPECT_TRUE(contains(r.err, "no cables")) << r.err;
  Outcome check = sinew("--headless check-derivatives " + quote(bare_robot) + " --design");
  EXPECT_EXIT_CODE(check, 2);
  EXPECT_TRUE(contains(check.err, "no cables")) << check.err;
}

TEST_F(CliTest, TheTrustRadiusBoundsHowFarAPointMovesAnIteration) {
  const std::string robot = write_walking_box(dir_, spec_, 2);
  const double radius_mm = 0.05;
  Outcome r = sinew("--headless optimize " + quote(robot) + " --gait walk --design cable_points --trust-radius 0.05 --out " +
                    quote(file("r.json")));
  EXPECT_EXIT_CODE(r, 0);
  const auto j = nlohmann::json::parse(slurp(file("r.json")));
  const auto start = design_points(j["design"]["start"]), found = design_points(j["design"]["found"]);
  ASSERT_EQ(start.size(), found.size());
  const int iterations = static_cast<int>(j["iterations"].size()) - 1;
  ASSERT_GE(iterations, 1);
  double farthest = 0;
  for (size_t i = 0; i < start.size(); ++i) farthest = std::max(farthest, (found[i] - start[i]).norm());
  // per iteration at most the radius along each of a point's two tangent axes
  EXPECT_LE(farthest, iterations * std::sqrt(2.0) * radius_mm * 1e-3 + 1e-9) << r.out;
}

TEST_F(CliTest, PerturbPointsGivesBothRunsTheSameSeededStart) {
  const std::string robot = write_walking_box(dir_, spec_, 0);
  auto run = [&](const std::string& extra, const std::string& out) {
    Outcome r = sinew("--headless optimize " + quote(robot) + " --gait walk --design cable_points --out " + quote(file(out)) +
                      extra);
    EXPECT_EXIT_CODE(r, 0) << extra;
    EXPECT_TRUE(contains(r.out, "cable points moved")) << r.out;
    return design_points(nlohmann::json::parse(slurp(file(out)))["design"]["start"]);
  };
  const auto a = run(" --perturb-points 5 --perturb-seed 3", "a.json");
  const auto b = run(" --perturb-points 5 --perturb-seed 3", "b.json");
  const auto c = run(" --perturb-points 5 --perturb-seed 4", "c.json");
  // where the file puts them
  auto model = compile_model(spec_, *load_body_mesh(*load_robot(file("box.json"))));
  ASSERT_TRUE(model.ok());
  std::vector<Eigen::Vector3d> shipped = cable_point_positions(**model, 0, (*model)->rest_positions());
  ASSERT_EQ(a.size(), shipped.size());
  double differs = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_LT((a[i] - b[i]).norm(), 1e-12) << "the same seed, the same start";
    differs = std::max(differs, (a[i] - c[i]).norm());
    const double moved = (a[i] - shipped[i]).norm();
    EXPECT_LE(moved, 5e-3 + 1e-9) << "along the surface, so no farther in a straight line";
    EXPECT_GT(moved, 1e-3) << "point " << i;
  }
  EXPECT_GT(differs, 1e-4) << "another seed, another start";
}

TEST_F(CliTest, CheckDerivativesOfTheDesignPassesOnTheBox) {
  Outcome r = sinew("--headless check-derivatives " + quote(file("box.json")) + " --design --design-columns 2");
  EXPECT_EXIT_CODE(r, 0);
  EXPECT_TRUE(contains(r.out, "design derivatives (cable points, 2 tangent-plane offsets each: 6 parameters)")) << r.out;
  EXPECT_TRUE(contains(r.out, "design: worst relative error")) << r.out;
  EXPECT_TRUE(contains(r.out, "PASS")) << r.out;
}

}  // namespace
}  // namespace sinew
