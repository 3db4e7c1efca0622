// The editor driven as a user would: a real sinew process on an Xvfb display,
// real pointer and key events from xdotool. It routes a cable by clicking three
// points on the Tripod, gives it a motor, draws a target path on the ground,
// optimizes for two iterations, saves the result and the robot, and quits. The
// saved files are then checked: the cable points lie on the surface where the
// clicks were, the motor drives it, the path has the clicked points, the
// result loads. Where widgets are comes from the editor's probe file
// (ui/probe.hpp), never from guessed pixels. Screenshots of each stage are kept
// in the test's folder (build/tests/ui/gui_run/).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calib/calibrate.hpp"
#include "calib/tracking.hpp"
#include "io/controls_io.hpp"
#include "io/result_io.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/surface_query.hpp"
#include "model/cable_design.hpp"
#include "model/compile.hpp"
#include "opt/gait.hpp"
#include "spec/robot_spec.hpp"
#include "quadruped_mesh.hpp"

namespace sinew {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Json = nlohmann::json;

// A sanitizer build runs the editor's rollouts several times slower; its waits are
// the Release build's, stretched (tests/CMakeLists.txt sets the factor)
#ifndef SINEW_TEST_TIME_SCALE
#define SINEW_TEST_TIME_SCALE 1
#endif
constexpr double kTimeScale = SINEW_TEST_TIME_SCALE;

// ---------------------------------------------------------------- processes

pid_t spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
    if (!log.empty()) {
      FILE* f = std::freopen(log.c_str(), "w", stdout);
      (void)f;
      dup2(fileno(stdout), 2);
    }
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execvp(a[0], a.data());
    _exit(127);
  }
  return pid;
}

// an X server on a free display number (one with no socket and no lock file)
struct Xvfb {
  pid_t pid = -1;
  std::string display;
  explicit Xvfb(int width, int height) {
    const std::string screen = std::to_string(width) + std::string("x") + std::to_string(height) + "x24";
    for (int n = 90 + getpid() % 50; n < 400 && display.empty(); ++n) {
      const std::string sock = std::string("/tmp/.X11-unix/X") + std::to_string(n), lock = std::string("/tmp/.X") + std::to_string(n) + "-lock";
      if (fs::exists(sock) || fs::exists(lock)) continue;
      pid = spawn({"Xvfb", std::string(":") + std::to_string(n), "-screen", "0", screen, "-nolisten", "tcp"}, {}, "/dev/null");
      for (int i = 0; i < 100 && !fs::exists(sock); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      int status = 0;
      if (fs::exists(sock) && waitpid(pid, &status, WNOHANG) == 0) display = std::string(":") + std::to_string(n);
      else if (pid > 0) kill(pid, SIGTERM), waitpid(pid, nullptr, 0), pid = -1;
    }
  }
  ~Xvfb() {
    if (pid > 0) {
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
    }
  }
};

bool have(const char* program) {
  return std::system((std::string("command -v ") + program + " >/dev/null 2>&1").c_str()) == 0;
}

// ---------------------------------------------------------------- the editor under test

class EditorSession {
 public:
  EditorSession(const std::string& display, const fs::path& dir) : display_(display), dir_(dir) {}
  ~EditorSession() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  // robot "" opens what the editor opens by itself (the last project, else the Puppy)
  void start(const std::string& robot) {
    std::vector<std::string> argv = {SINEW_BINARY, robot, "--config-dir", (dir_ / "config").string(), "--screenshot-dir", dir_.string(),
                  "--frame-stats", (dir_ / "frame_stats.json").string(), "--size", "1280", "800"};
    if (robot.empty()) argv.erase(argv.begin() + 1);
    pid_ = spawn(argv,
                 {"DISPLAY=" + display_, "SINEW_UI_PROBE=" + (dir_ / "probe.json").string()}, (dir_ / "editor.log").string());
  }
  // the latest probe file
  Json probe() const {
    std::ifstream in(dir_ / "probe.json");
    std::stringstream ss;
    ss << in.rdbuf();
    Json j = Json::parse(ss.str(), nullptr, false);
    return j.is_discarded() ? Json::object() : j;
  }
  // waits until the probe satisfies `ok`. It waits on progress, not on a clock: `seconds` is
  // how long the editor may show no change at all (its state, less the playback frame and the
  // screenshot count, or its log) before the wait fails, so a busy machine that slows every
  // stage does not fail a run that is still moving; ten times that is the hard limit.
  Json wait_for(const std::string& what, const std::function<bool(const Json&)>& ok, double seconds = 60) {
    const auto t0 = Clock::now();
    seconds *= kTimeScale;
    auto last_change = t0;
    std::string last_signature;
    auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
    while (since(last_change) < seconds && since(t0) < 10 * seconds) {
      Json j = probe();
      if (j.contains("state") && ok(j)) return j;
      int status = 0;
      if (pid_ > 0 && waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        ADD_FAILURE() << "the editor exited while waiting for: " << what << "\n" << log();
        return Json::object();
      }
      if (j.contains("state")) {
        Json st = j["state"];
        st.erase("frame");
        st.erase("screenshots");
        std::error_code ec;
        std::string signature = st.dump() + std::to_string(fs::file_size(dir_ / "editor.log", ec));
        if (signature != last_signature) {
          last_signature = std::move(signature);
          last_change = Clock::now();
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ADD_FAILURE() << (since(last_change) >= seconds ? "no progress for " + std::to_string(int(since(last_change))) + " s"
                                                    : "still not done after " + std::to_string(int(since(t0))) + " s")
                  << " waiting for: " << what << "\nlast probe state: " << probe()["state"].dump() << "\n" << log();
    return Json::object();
  }
  bool xdo(const std::string& args) const {
    const std::string cmd = "DISPLAY=" + display_ + " xdotool " + args;
    return std::system(cmd.c_str()) == 0;
  }
  void move_and_click(double x, double y) {
    xdo(std::string("mousemove ") + std::to_string(int(std::lround(x))) + std::string(" ") + std::to_string(int(std::lround(y))));
    pause(0.25);  // a frame sees the hover before the press
    xdo("click 1");
    pause(0.25);
  }
  // clicks the centre of a probed widget
  void click(const std::string& id) {
    Json j = wait_for("widget " + id, [&](const Json& p) { return p["items"].contains(id); });
    if (!j.contains("items")) return;
    // the docked left column settles over a few frames (panels sized to their content):
    // click where the widget was twice in a row
    for (int i = 0; i < 20; ++i) {
      pause(0.15);
      Json k = probe();
      if (!k.contains("items") || !k["items"].contains(id)) continue;
      if (k["items"][id] == j["items"][id]) break;
      j = k;
    }
    const auto& r = j["items"][id];
    move_and_click((r[0].get<double>() + r[2].get<double>()) / 2, (r[1].get<double>() + r[3].get<double>()) / 2);
  }
  void key(const std::string& k) { xdo("key " + k); pause(0.3); }
  // a drag with the right button (the viewport's orbit), in steps a frame can follow
  void right_drag(double x0, double y0, double x1, double y1) {
    auto at = [&](double x, double y) {
      xdo("mousemove " + std::to_string(int(std::lround(x))) + " " + std::to_string(int(std::lround(y))));
    };
    at(x0, y0);
    pause(0.2);
    xdo("mousedown 3");
    pause(0.1);
    for (int i = 1; i <= 20; ++i) {
      at(x0 + (x1 - x0) * i / 20, y0 + (y1 - y0) * i / 20);
      pause(0.05);
    }
    pause(0.1);
    xdo("mouseup 3");
    pause(0.3);
  }
  // gives the editor's window the keyboard: with no window manager, the focus went nowhere
  // when an earlier editor's window closed
  void focus() { xdo("search --sync --onlyvisible --name Sinew windowfocus --sync"); pause(0.3); }
  // a press held across frames (ImGui 1.86 reads Enter's state, not its events)
  void hold(const std::string& k) { xdo("keydown " + k); pause(0.15); xdo("keyup " + k); pause(0.2); }
  void type(const std::string& text) { xdo("type --delay 15 '" + text + "'"); pause(0.2); }
  // types a path into the open file dialog and confirms it
  void answer_dialog(const std::string& path) {
    wait_for("the file dialog", [](const Json& p) { return p["state"]["dialog_open"].get<bool>() && p["items"].contains("dialog.name"); });
    click("dialog.name");
    hold("ctrl+a");  // replaces the suggested name
    type(path);
    screenshot("dialog_" + fs::path(path).stem().string());
    hold("Return");
    wait_for("the dialog to close", [](const Json& p) { return !p["state"]["dialog_open"].get<bool>(); });
  }
  void screenshot(const std::string& stage) {
    const int before = probe()["state"].value("screenshots", 0);
    key("F12");
    wait_for("screenshot " + stage, [&](const Json& p) { return p["state"].value("screenshots", 0) > before; });
    const fs::path shot = dir_ / ("sinew_" + std::string(3 - std::min<size_t>(3, std::to_string(before + 1).size()), '0') + std::to_string(before + 1) + ".png");
    // the file is written after the frame that took the request is drawn
    for (int i = 0; i < 100 && !fs::exists(shot); ++i) pause(0.1);
    pause(0.2);
    std::error_code ec;
    fs::rename(shot, dir_ / ("stage_" + stage + ".png"), ec);
    EXPECT_FALSE(ec) << "screenshot " << shot << ": " << ec.message();
  }
  int wait_exit(double seconds) {
    const auto t0 = Clock::now();
    seconds *= kTimeScale;
    while (std::chrono::duration<double>(Clock::now() - t0).count() < seconds) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      pause(0.1);
    }
    return -1;
  }
  std::string log() const {
    std::ifstream in(dir_ / "editor.log");
    std::stringstream ss;
    ss << in.rdbuf();
    return "editor log:\n" + ss.str();
  }
  static void pause(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

 private:
  std::string display_;
  fs::path dir_;
  pid_t pid_ = -1;
};

// the camera the probe reports: pixel -> ray in the robot's frame, robot point -> pixel
struct ProbeCamera {
  Eigen::Matrix4d vpm;  // projection * view * model
  double width = 0, height = 0;
  explicit ProbeCamera(const Json& cam) {
    auto mat = [&](const char* key) {
      Eigen::Matrix4d m;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m(r, c) = cam[key][4 * r + c].get<double>();
      return m;
    };
    vpm = mat("projection") * mat("view") * mat("model");
    width = cam["width"].get<double>();
    height = cam["height"].get<double>();
  }
  void ray(double px, double py, Eigen::Vector3d& o, Eigen::Vector3d& d) const {
    const double x = 2 * px / width - 1, y = 1 - 2 * py / height;
    const Eigen::Matrix4d inv = vpm.inverse();
    Eigen::Vector4d a = inv * Eigen::Vector4d(x, y, -1, 1), b = inv * Eigen::Vector4d(x, y, 1, 1);
    o = a.head<3>() / a.w();
    d = (b.head<3>() / b.w() - o).normalized();
  }
  Eigen::Vector2d pixel(const Eigen::Vector3d& p) const {
    const Eigen::Vector4d c = vpm * p.homogeneous();
    return {(c.x() / c.w() + 1) * 0.5 * width, (1 - c.y() / c.w()) * 0.5 * height};
  }
};

// Check stand in the Body panel; when the design does not stand, Apply advice, and the check
// that follows says it stands (the advice was tried before it was shown)
void check_stand_and_follow_advice(EditorSession& ed, const std::string& stage) {
  ed.click("body.check_stand");
  Json j = ed.wait_for("the stand check", [](const Json& p) {
    return !p["state"]["stand_busy"].get<bool>() && p["state"]["stand_verdict"] != "";
  }, 180);
  ASSERT_FALSE(j.empty());
  std::printf("stand check: %s, %d advice\n", j["state"]["stand_verdict"].get<std::string>().c_str(),
              j["state"]["stand_advice"].get<int>());
  ed.screenshot(stage);
  if (j["state"]["stand_verdict"] == "stands") return;
  ASSERT_GT(j["state"]["stand_advice"].get<int>(), 0) << "it " << j["state"]["stand_verdict"] << " and got no advice";
  const int rev = j["state"]["revision"].get<int>();
  ed.click("body.apply_stand_advice");
  j = ed.wait_for("the check of the advised design", [&](const Json& p) {
    return p["state"]["revision"].get<int>() > rev && !p["state"]["stand_busy"].get<bool>() && !p["state"]["stand_stale"].get<bool>() &&
           p["state"]["stand_verdict"] != "";
  }, 180);
  ASSERT_FALSE(j.empty());
  EXPECT_EQ(j["state"]["stand_verdict"], "stands") << "after the advice";
  ed.screenshot(stage + "_advice_applied");
}

TEST(EditorGui, RouteACableDrawAPathOptimizeAndSave) {
  ASSERT_TRUE(have("Xvfb") && have("xdotool")) << "the GUI test needs Xvfb and xdotool: run scripts/setup.sh";
  const fs::path dir = fs::path(SINEW_TEST_OUTPUT_DIR) / "gui_run";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Xvfb x(1280, 800);
  ASSERT_FALSE(x.display.empty()) << "Xvfb did not start";

  const std::string robot = std::string(SINEW_SOURCE_DIR) + "/robots/tripod.json";
  auto spec = load_robot(robot);
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  auto model = compile_model(*spec);
  ASSERT_TRUE(model.ok()) << model.error().message;
  const Model& m = **model;
  const int cables_before = static_cast<int>(spec->cables.size()), motors_before = static_cast<int>(spec->motors.size());

  EditorSession ed(x.display, dir);
  ed.start(robot);
  Json j = ed.wait_for("the Tripod to open", [](const Json& p) { return p["state"]["has_mesh"].get<bool>() && !p["camera"].is_null(); });
  ASSERT_FALSE(j.empty());
  ed.screenshot("1_opened");

  // a new cable, routed by three clicks on the body
  ed.click("cables.new");
  j = ed.wait_for("the route tool", [](const Json& p) { return p["state"]["tool"] == "route-cable"; });
  const ProbeCamera cam(j["camera"]);
  // pixels in the free middle of the window that hit the torso's front side (z = max), in one row
  const double zmax = m.mesh.nodes.col(2).maxCoeff(), ymax = m.mesh.nodes.col(1).maxCoeff();
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector3d>> hits;
  for (int py = 60; py <= 740; py += 6) {
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector3d>> row;
    for (int px = 360; px <= 900; px += 4) {
      Eigen::Vector3d o, d;
      cam.ray(px, py, o, d);
      if (auto h = ray_cast_surface(m.mesh.nodes, m.surface, o, d);
          h && h->position.z() > zmax - 1e-4 && h->position.y() > 0.75 * ymax && h->position.y() < 0.95 * ymax)
        row.push_back({Eigen::Vector2d(px, py), h->position});
    }
    if (row.size() > hits.size()) hits = row;
  }
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector3d>> clicks = {hits[hits.size() / 5], hits[hits.size() / 2],
                                                                      hits[hits.size() * 4 / 5]};
  for (size_t i = 0; i < clicks.size(); ++i) {
    ed.move_and_click(clicks[i].first.x(), clicks[i].first.y());
    ed.wait_for(std::string("cable point ") + std::to_string(i + 1),
                [&](const Json& p) { return p["state"]["selected_cable_points"].get<int>() == static_cast<int>(i + 1); });
  }
  // a motor for it
  ed.click("motors.new");
  ed.wait_for("the new motor", [&](const Json& p) { return p["state"]["motors"].get<int>() == motors_before + 1; });
  ed.screenshot("2_cable");

  // a target path: two points clicked on the ground ahead of the robot
  ed.click("path.draw");
  ed.wait_for("the path tool", [](const Json& p) { return p["state"]["tool"] == "draw-path"; });
  const Eigen::Vector3d com = center_of_mass(m, m.rest_positions());
  const std::vector<Eigen::Vector3d> ground = {{com.x() + 0.04, 0, com.z() + 0.005}, {com.x() + 0.08, 0, com.z() + 0.02}};
  for (size_t i = 0; i < ground.size(); ++i) {
    const Eigen::Vector2d px = cam.pixel(ground[i]);
    ASSERT_TRUE(px.x() > 340 && px.x() < 920 && px.y() > 40 && px.y() < 760) << "ground point off the free viewport: " << px.transpose();
    ed.move_and_click(px.x(), px.y());
    ed.wait_for(std::string("path point ") + std::to_string(i + 1), [&](const Json& p) { return p["state"]["target_points"].get<int>() == static_cast<int>(i + 2); });
  }
  ed.key("Escape");
  ed.screenshot("3_path");

  // optimize in the background; the UI keeps drawing
  ed.click("optimize.start");
  ed.wait_for("two iterations", [](const Json& p) { return p["state"]["iterations"].get<int>() >= 2; }, 300);
  ed.screenshot("4_optimizing");
  ed.click("optimize.cancel");
  ed.wait_for("the run to stop with a result", [](const Json& p) {
    return p["state"]["job"] != "running" && p["state"]["job"] != "preparing" && p["state"]["has_result"].get<bool>();
  });
  ed.screenshot("5_result");

  // save the result, then the robot (Ctrl+Shift+S), then quit (Ctrl+Q)
  const fs::path result_path = dir / "tripod_gui_result.json", robot_path = dir / "tripod_gui.json";
  ed.click("playback.save_result");
  ed.answer_dialog(result_path.string());
  ed.key("ctrl+shift+s");
  ed.answer_dialog(robot_path.string());
  ed.wait_for("the robot to be saved", [&](const Json& p) { return p["state"]["path"] == robot_path.string() && !p["state"]["dirty"].get<bool>(); });
  ed.key("ctrl+q");
  EXPECT_EQ(ed.wait_exit(30), 0) << ed.log();

  // the saved robot: the new cable's points are on the surface where the clicks were
  auto saved = load_robot(robot_path.string());
  ASSERT_TRUE(saved.ok()) << saved.error().message;
  ASSERT_EQ(static_cast<int>(saved->cables.size()), cables_before + 1);
  const CableSpec& cable = saved->cables.back();
  ASSERT_EQ(cable.points.size(), 3u);
  auto saved_model = compile_model(*saved);
  ASSERT_TRUE(saved_model.ok()) << saved_model.error().message;
  const Eigen::VectorXd rest = (*saved_model)->rest_positions();
  const auto bound = cable_point_positions(**saved_model, cables_before, rest);  // the editor writes points by position
  ASSERT_EQ(bound.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(cable.points[i].position.has_value()) << "point " << i;
    const Eigen::Vector3d p = bound[i];
    EXPECT_LT((p - clicks[i].second).norm(), 2e-3) << "cable point " << i << " at " << p.transpose() << ", clicked " << clicks[i].second.transpose();
  }
  ASSERT_EQ(static_cast<int>(saved->motors.size()), motors_before + 1);
  EXPECT_EQ(saved->motors.back().cables, std::vector<int>{cables_before});
  const auto& gaits = saved->gaits;  // read (and checked) with the robot file
  ASSERT_TRUE(gaits.count("walk"));
  EXPECT_EQ(gaits.at("walk").target.kind, TargetPath::Kind::kPolyline);
  // the rest COM, then the two clicked points, as offsets from the rest COM
  const auto& poly = gaits.at("walk").target.polyline;
  ASSERT_EQ(poly.size(), 3u);
  EXPECT_LT(poly[0].norm(), 1e-12);
  for (size_t i = 0; i < 2; ++i)
    EXPECT_LT((poly[i + 1] - Eigen::Vector2d(ground[i].x() - com.x(), ground[i].z() - com.z())).norm(), 2e-3) << "path point " << i;
  // the result file exists, loads, and has the iterations
  auto result = load_result(result_path.string());
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_GE(result->iterations.size(), 3u);
  EXPECT_EQ(static_cast<int>(result->motor_names.size()), motors_before + 1);
  for (const char* stage : {"1_opened", "2_cable", "3_path", "4_optimizing", "5_result"})
    EXPECT_TRUE(fs::exists(dir / (std::string("stage_") + std::string(stage) + ".png"))) << stage;

  // frame times while the optimization ran, as the editor measured them
  std::ifstream in(dir / "frame_stats.json");
  std::stringstream ss;
  ss << in.rdbuf();
  std::printf("frame times: %s\n", ss.str().c_str());
}

// A user's own animal whose export crosses itself (its tail a separate part through the rump,
// as exports of separate parts give it), all the way to a saved robot that moves: File > New,
// import (the Body panel counts the crossing pairs, the viewport draws them red), Repair into
// a solid (on a worker), tetrahedralize at the editor's budget, Suggest cables (a front and a
// back cable on each of the four legs, a motor each, the motor assembly that many motors weigh),
// Check stand (and its advice applied when it has some: then it stands), a short Start, save,
// quit, open it again.
TEST(EditorGui, ACrossingAnimalIsRepairedMeshedRiggedOptimizedAndSaved) {
  ASSERT_TRUE(have("Xvfb") && have("xdotool")) << "the GUI test needs Xvfb and xdotool: run scripts/setup.sh";
  const auto t_start = Clock::now();
  const fs::path dir = fs::path(SINEW_TEST_OUTPUT_DIR) / "gui_repair";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Xvfb x(1280, 800);
  ASSERT_FALSE(x.display.empty()) << "Xvfb did not start";
  const fs::path obj = dir / "crossing_animal.obj";
  {
    int vertices = 0;
    std::ofstream out(obj);
    out << test::quadruped_obj(0.03, &vertices);
    // the tail: a box through the rump (tests/ui/quadruped_mesh.hpp: the body's back end is
    // at x = -0.40, its top at y = 0.61), a second closed part crossing the first
    const double x0 = -0.62, x1 = -0.30, y0 = 0.50, y1 = 0.57, z0 = -0.035, z1 = 0.035;
    for (int i = 0; i < 8; ++i)
      out << "v " << ((i & 1) ? x1 : x0) << " " << ((i & 2) ? y1 : y0) << " " << ((i & 4) ? z1 : z0) << "\n";
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    const int b = vertices + 1;
    for (const auto& q : quads)
      out << "f " << b + q[0] << " " << b + q[1] << " " << b + q[2] << "\nf " << b + q[0] << " " << b + q[2] << " " << b + q[3] << "\n";
  }
  EditorSession ed(x.display, dir);
  ed.start("");
  ed.wait_for("the editor to open", [](const Json& p) { return p["state"]["has_mesh"].get<bool>() && !p["camera"].is_null(); });
  ed.key("ctrl+n");
  ed.wait_for("a new design", [](const Json& p) { return !p["state"]["has_mesh"].get<bool>() && p["state"]["path"] == ""; });
  ed.click("body.import");
  ed.answer_dialog(obj.string());
  Json j = ed.wait_for("the import", [](const Json& p) { return p["state"]["imported"].get<bool>(); });
  ASSERT_FALSE(j.empty());
  EXPECT_GT(j["state"]["imported_crossings"].get<int>(), 0);
  ed.key("f");
  ed.screenshot("1_crossing");

  // repaired into one closed solid, fitted again to the length
  ed.click("body.repair");
  j = ed.wait_for("the repair", [](const Json& p) { return p["state"]["repaired"].get<bool>(); }, 120);
  ASSERT_FALSE(j.empty());
  EXPECT_EQ(j["state"]["imported_crossings"].get<int>(), 0);
  EXPECT_TRUE(j["state"]["imported_closed"].get<bool>());
  EXPECT_NEAR(j["state"]["imported_size"][0].get<double>(), 0.13, 1e-9) << "fitted again";
  ed.screenshot("2_repaired");

  // meshed at the editor's budget
  const int budget = j["state"]["tet_budget"].get<int>();
  ed.click("body.tetrahedralize");
  j = ed.wait_for("the tet mesh", [](const Json& p) { return p["state"]["has_mesh"].get<bool>(); }, 120);
  ASSERT_FALSE(j.empty());
  const int nodes = j["state"]["nodes"].get<int>();
  EXPECT_LE(nodes, budget);
  std::printf("repaired and meshed: %d nodes (budget %d)\n", nodes, budget);
  ed.screenshot("3_meshed");

  // a front and a back cable on each of the four legs, a motor each
  ed.click("cables.suggest");
  j = ed.wait_for("the suggested cables", [](const Json& p) { return p["state"]["cables"].get<int>() > 0; }, 60);
  ASSERT_FALSE(j.empty()) << ed.probe()["state"]["status"];
  EXPECT_EQ(j["state"]["cables"].get<int>(), 8) << "two cables on each of the four legs";
  EXPECT_EQ(j["state"]["motors"].get<int>(), j["state"]["cables"].get<int>());
  EXPECT_EQ(j["state"]["design_problem"], "");
  ed.screenshot("4_rigged");

  // does it stand with its motors? If not, the advice it was given (tried before it was shown)
  // makes it stand
  check_stand_and_follow_advice(ed, "5_stand_check");

  // a short run: few iterations, one generation of gait discovery
  ed.click("optimize.settings");
  ed.click("gait.iterations");
  ed.type("2");
  ed.hold("Return");
  ed.click("gait.generations");
  ed.type("1");
  ed.hold("Return");
  ed.click("optimize.settings");
  const auto t_opt = Clock::now();
  ed.click("optimize.start");
  j = ed.wait_for("the result", [](const Json& p) {
    return p["state"]["job"] == "failed" ||
           (p["state"]["job"] != "running" && p["state"]["job"] != "preparing" && p["state"]["has_result"].get<bool>());
  }, 600);
  ASSERT_FALSE(j.empty());
  EXPECT_EQ(j["state"]["job"], "finished") << j["state"]["job_message"];
  std::printf("optimized in %.0f s: %s; %.2f body lengths per minute\n",
              std::chrono::duration<double>(Clock::now() - t_opt).count(), j["state"]["job_message"].get<std::string>().c_str(),
              j["state"].value("result_speed", 0.0));
  ed.key("space");
  ed.screenshot("6_result");

  // saved, and opened again as it was
  const fs::path robot_path = dir / "animal_robot.json";
  ed.key("ctrl+shift+s");
  ed.answer_dialog(robot_path.string());
  ed.wait_for("the robot to be saved", [&](const Json& p) { return p["state"]["path"] == robot_path.string() && !p["state"]["dirty"].get<bool>(); });
  ed.key("ctrl+q");
  EXPECT_EQ(ed.wait_exit(30), 0) << ed.log();
  auto saved = load_robot(robot_path.string());
  ASSERT_TRUE(saved.ok()) << saved.error().message;
  ASSERT_EQ(saved->cables.size(), 8u);
  for (const auto& c : saved->cables)
    for (const auto& p : c.points) EXPECT_TRUE(p.position.has_value()) << c.name << ": the editor writes cable points by position";
  auto model = compile_model(*saved);
  ASSERT_TRUE(model.ok()) << model.error().message;
  EXPECT_EQ((*model)->num_nodes(), nodes);
  EditorSession again(x.display, dir);
  again.start(robot_path.string());
  j = again.wait_for("the saved robot", [](const Json& p) { return p["state"]["has_mesh"].get<bool>() && !p["camera"].is_null(); });
  EXPECT_EQ(j["state"]["nodes"].get<int>(), nodes);
  EXPECT_EQ(j["state"]["cables"].get<int>(), 8);
  EXPECT_FALSE(j["state"]["dirty"].get<bool>());
  EXPECT_EQ(j["state"]["design_problem"], "");
  EXPECT_TRUE(j["state"]["saved_result_current"].get<bool>()) << "Save kept the result with the design";
  j = again.wait_for("the kept result, simulated again", [](const Json& p) { return p["state"]["has_result"].get<bool>(); }, 120);
  EXPECT_FALSE(j.empty());
  again.focus();
  again.screenshot("7_reopened");
  again.key("ctrl+q");
  EXPECT_EQ(again.wait_exit(30), 0) << again.log();
  std::printf("the scenario took %.0f s\n", std::chrono::duration<double>(Clock::now() - t_start).count());
}

// From a mesh that is none of the shipped robots, unit-less and about 1.1 units long, to
// a walking robot, without saving first (issue 13): File > New, import the animal and fit
// it to 12 cm, tetrahedralize it within a node budget typed into the Body panel, route a
// cable down each left leg by clicking, a motor each, a short gait, Start (gait discovery,
// then Gauss-Newton) on the unsaved design, then save, quit, and open the saved robot again.
TEST(EditorGui, AnyMeshToAWalkingRobotWithoutSavingFirst) {
  ASSERT_TRUE(have("Xvfb") && have("xdotool")) << "the GUI test needs Xvfb and xdotool: run scripts/setup.sh";
  const auto t_start = Clock::now();
  const fs::path dir = fs::path(SINEW_TEST_OUTPUT_DIR) / "gui_quadruped";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Xvfb x(1280, 800);
  ASSERT_FALSE(x.display.empty()) << "Xvfb did not start";

  // the animal, as a user would get it: an OBJ in no particular unit
  const fs::path obj = dir / "quadruped.obj";
  int surface_vertices = 0, surface_triangles = 0;
  std::ofstream(obj) << test::quadruped_obj(0.03, &surface_vertices, &surface_triangles);
  const double fit_length = 0.12;  // [m], typed into the Body panel
  const int budget = 400;          // nodes, typed into the Body panel
  // the same surface fitted and placed as the editor does: where the test aims its clicks
  ImportOptions io;
  io.fit_length = fit_length;
  io.on_ground = true;
  auto placed_surface = import_surface(obj.string(), io);
  ASSERT_TRUE(placed_surface.ok()) << placed_surface.error().message;
  auto file_surface = import_surface(obj.string());
  ASSERT_TRUE(file_surface.ok());
  const SurfacePlacement place = place_surface(*file_surface, fit_scale(*file_surface, fit_length), true);
  std::printf("quadruped: %d vertices, %d triangles, %.3f units long\n", surface_vertices, surface_triangles,
              horizontal_extent(*file_surface));

  EditorSession ed(x.display, dir);
  ed.start("");
  ed.wait_for("the editor to open", [](const Json& p) { return p["state"]["has_mesh"].get<bool>() && !p["camera"].is_null(); });
  ed.key("ctrl+n");
  ed.wait_for("a new design", [](const Json& p) { return !p["state"]["has_mesh"].get<bool>() && p["state"]["path"] == ""; });
  ed.screenshot("1_new");

  // import, fitted to the length typed in
  ed.click("body.import");
  ed.answer_dialog(obj.string());
  ed.wait_for("the import", [](const Json& p) { return p["state"]["imported"].get<bool>(); });
  ed.click("body.scale.length");
  ed.type("12");
  ed.hold("Return");
  Json j = ed.wait_for("the fitted size", [&](const Json& p) {
    return p["state"].contains("imported_size") && std::abs(p["state"]["imported_size"][0].get<double>() - fit_length) < 1e-6;
  });
  ASSERT_FALSE(j.empty());
  EXPECT_NEAR(j["state"]["imported_scale"].get<double>(), place.scale, 1e-9 * place.scale);
  ed.key("f");
  ed.screenshot("2_imported");

  // tetrahedralize within the budget
  ed.click("body.budget");
  ed.type(std::to_string(budget));
  ed.hold("Return");
  ed.wait_for("the budget", [&](const Json& p) { return p["state"]["tet_budget"].get<int>() == budget; });
  ed.click("body.tetrahedralize");
  j = ed.wait_for("the tet mesh", [](const Json& p) { return p["state"]["has_mesh"].get<bool>(); }, 120);
  ASSERT_FALSE(j.empty());
  const int nodes = j["state"]["nodes"].get<int>();
  EXPECT_LE(nodes, budget);
  EXPECT_GE(nodes, budget * 3 / 4) << "within the budget and near it (within 25% below)";
  std::printf("tet mesh: %d nodes, %d tets (budget %d)\n", nodes, j["state"]["tets"].get<int>(), budget);
  ed.screenshot("3_meshed");

  // a cable down the front of each leg, three points from below the hip to the ankle, and a
  // motor for each, as a designer who wants a walk would: the left legs from the side the
  // editor shows, then the camera orbited half a turn (a right drag) for the right legs
  constexpr int kLegs = 4;
  std::vector<std::vector<Eigen::Vector3d>> clicked(kLegs);
  ed.click("cables.new");
  j = ed.wait_for("the route tool", [](const Json& p) { return p["state"]["tool"] == "route-cable"; });
  std::optional<ProbeCamera> cam(std::in_place, j["camera"]);
  for (int leg = 0; leg < kLegs; ++leg) {
    if (leg == 2) {
      const Json before = ed.probe()["camera"];
      ed.right_drag(450, 420, 450 + 393, 420);  // 393 px at 0.008 rad/px: half a turn about the vertical
      j = ed.wait_for("the camera to orbit", [&](const Json& p) { return !p["camera"].is_null() && p["camera"] != before; });
      ASSERT_FALSE(j.empty());
      cam.emplace(ed.probe()["camera"]);
      ed.screenshot("4a_orbited");
    }
    if (leg > 0) {
      ed.click("cables.new");
      ed.wait_for("cable " + std::to_string(leg + 1), [&](const Json& p) { return p["state"]["cables"].get<int>() == leg + 1; });
    }
    // legs: 0 front left, 1 hind left, 2 front right, 3 hind right (tests/ui/quadruped_mesh.hpp)
    const double sx = leg % 2 == 0 ? 1.0 : -1.0, sz = leg < 2 ? 1.0 : -1.0;
    for (int i = 0; i < 3; ++i) {
      // on the leg's axis, then out to its surface
      const double t = 0.3 + 0.2 * i;  // from the hip down, clear of the foot (simplified most)
      const Eigen::Vector3d hip(0.25 * sx, 0.42, 0.105 * sz), foot(0.25 * sx + 0.03, 0.09, 0.115 * sz);
      const Eigen::Vector3d axis = hip + t * (foot - hip);
      const Eigen::Vector3d out = Eigen::Vector3d(0.5, 0, 0.866 * sz) * 0.075;  // the front of its outer side
      const Eigen::Vector3d aim = place.apply(axis + out);
      const Eigen::Vector2d px = cam->pixel(aim);
      Eigen::Vector3d o, d;
      cam->ray(px.x(), px.y(), o, d);
      auto hit = ray_cast_surface(placed_surface->vertices, placed_surface->triangles, o, d);
      ASSERT_TRUE(hit) << "leg " << leg << " point " << i << ": no surface under pixel " << px.transpose();
      ASSERT_LT((hit->position - aim).norm(), 0.2 * 0.075 * place.scale)
          << "leg " << leg << " point " << i << " is hidden from the camera (hit " << hit->position.transpose() << ", aimed at "
          << aim.transpose() << ")";
      ASSERT_TRUE(px.x() > 340 && px.x() < 920 && px.y() > 40 && px.y() < 760) << "off the free viewport: " << px.transpose();
      ed.move_and_click(px.x(), px.y());
      ed.wait_for("cable point " + std::to_string(i + 1),
                  [&](const Json& p) { return p["state"]["selected_cable_points"].get<int>() == i + 1; });
      clicked[leg].push_back(hit->position);
    }
    ed.click("motors.new");
    ed.wait_for("a motor for the cable", [&](const Json& p) { return p["state"]["motors"].get<int>() == leg + 1; });
  }
  ed.key("Escape");
  ed.screenshot("4_cables");
  // a new design carries the paper's motor assembly for its motors: does it stand with it?
  check_stand_and_follow_advice(ed, "4b_stand_check");

  // a short gait: few iterations and one generation of gait discovery
  ed.click("optimize.settings");
  ed.click("gait.iterations");
  ed.type("3");
  ed.hold("Return");
  ed.click("gait.generations");
  ed.type("1");
  ed.hold("Return");
  ed.screenshot("5_gait");
  ed.click("optimize.settings");  // hides the gait settings again

  // Start on the unsaved design: gait discovery (no initial keyframes), then Gauss-Newton
  const auto t_opt = Clock::now();
  ed.click("optimize.start");
  j = ed.wait_for("the run to start", [](const Json& p) { return p["state"]["job"] == "running" || p["state"]["job"] == "finished" || p["state"]["job"] == "failed"; }, 120);
  ASSERT_NE(j["state"]["job"], "failed") << j["state"]["job_message"];
  ed.wait_for("an iteration", [](const Json& p) { return p["state"]["iterations"].get<int>() >= 1 || p["state"]["job"] != "running"; }, 400);
  ed.screenshot("6_optimizing");
  j = ed.wait_for("the result", [](const Json& p) {
    return p["state"]["job"] != "running" && p["state"]["job"] != "preparing" && p["state"]["has_result"].get<bool>();
  }, 400);
  ASSERT_FALSE(j.empty());
  const double opt_seconds = std::chrono::duration<double>(Clock::now() - t_opt).count();
  EXPECT_EQ(j["state"]["job"], "finished") << j["state"]["job_message"];
  const double speed = j["state"].value("result_speed", 0.0), com_dx = j["state"].value("com_dx", 0.0);
  std::printf("optimized the unsaved design in %.0f s: %s; %.2f body lengths per minute, COM moved %.1f mm along x\n",
              opt_seconds, j["state"]["job_message"].get<std::string>().c_str(), speed, com_dx * 1e3);
  // seen: 0.75 body lengths per minute, 4.6 mm in 3 iterations after one generation of discovery
  EXPECT_GT(speed, 0.3) << "the result should walk the robot forward";
  EXPECT_GT(com_dx, 0.002);
  ed.key("space");  // pause, to look at it
  ed.screenshot("7_result");

  // save, quit, and open it again
  const fs::path robot_path = dir / "quadruped_robot.json";
  ed.key("ctrl+shift+s");
  ed.answer_dialog(robot_path.string());
  ed.wait_for("the robot to be saved", [&](const Json& p) { return p["state"]["path"] == robot_path.string() && !p["state"]["dirty"].get<bool>(); });
  ed.key("ctrl+q");
  EXPECT_EQ(ed.wait_exit(30), 0) << ed.log();

  auto saved = load_robot(robot_path.string());
  ASSERT_TRUE(saved.ok()) << saved.error().message;
  EXPECT_TRUE(fs::exists(dir / "quadruped_robot.mesh")) << "the mesh made in the editor is saved beside the robot";
  auto model = compile_model(*saved);
  ASSERT_TRUE(model.ok()) << model.error().message;
  const Model& m = **model;
  EXPECT_EQ(m.num_nodes(), nodes);
  EXPECT_NEAR(m.mesh.nodes.col(0).maxCoeff() - m.mesh.nodes.col(0).minCoeff(), fit_length, 0.03 * fit_length);
  EXPECT_NEAR(m.mesh.nodes.col(1).minCoeff(), 0.0, 1e-9) << "on the ground";
  ASSERT_EQ(saved->cables.size(), static_cast<size_t>(kLegs));
  ASSERT_EQ(saved->motors.size(), static_cast<size_t>(kLegs));
  const Eigen::VectorXd rest = m.rest_positions();
  for (int c = 0; c < kLegs; ++c) {
    EXPECT_EQ(saved->motors[c].cables, std::vector<int>{c});
    // New motor sized the range to the cable: half its length in, a tenth out
    EXPECT_NEAR(saved->motors[c].max_contraction, 0.5 * m.cables[c].assembly_length, 2e-4) << "motor " << c;
    EXPECT_NEAR(saved->motors[c].min_contraction, -0.1 * m.cables[c].assembly_length, 2e-4) << "motor " << c;
    ASSERT_EQ(saved->cables[c].points.size(), 3u);
    const auto bound = cable_point_positions(m, c, rest);
    ASSERT_EQ(bound.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d p = bound[i];
      // the body is the simplified surface, scaled back to the fitted length after meshing (keep_placement):
      // within 5% of the length of where the click hit the file's surface (CI saw 5.9 mm, 4.5%)
      EXPECT_LT((p - clicked[c][i]).norm(), 0.05 * fit_length) << "cable " << c << " point " << i;
    }
  }
  EXPECT_TRUE(saved->gaits.count("walk"));

  EditorSession again(x.display, dir);
  again.start(robot_path.string());
  j = again.wait_for("the saved robot", [](const Json& p) { return p["state"]["has_mesh"].get<bool>() && !p["camera"].is_null(); });
  EXPECT_EQ(j["state"]["nodes"].get<int>(), nodes);
  EXPECT_EQ(j["state"]["cables"].get<int>(), kLegs);
  EXPECT_EQ(j["state"]["motors"].get<int>(), kLegs);
  EXPECT_FALSE(j["state"]["dirty"].get<bool>());
  EXPECT_EQ(j["state"]["design_problem"], "");
  again.focus();
  again.screenshot("8_reopened");
  again.key("ctrl+q");
  EXPECT_EQ(again.wait_exit(30), 0) << again.log();
  for (const char* stage : {"1_new", "2_imported", "3_meshed", "4_cables", "5_gait", "6_optimizing", "7_result", "8_reopened"})
    EXPECT_TRUE(fs::exists(dir / (std::string("stage_") + std::string(stage) + ".png"))) << stage;
  std::printf("the scenario took %.0f s\n", std::chrono::duration<double>(Clock::now() - t_start).count());
}

// unsaved work survives a crash: an edit is autosaved, the editor is killed
// (SIGKILL, no chance to clean up), and the next start offers the design back
TEST(EditorGui, AutosavedWorkIsOfferedBackAfterACrash) {
  ASSERT_TRUE(have("Xvfb") && have("xdotool")) << "the GUI test needs Xvfb and xdotool: run scripts/setup.sh";
  const fs::path dir = fs::path(SINEW_TEST_OUTPUT_DIR) / "gui_recovery";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Xvfb x(1280, 800);
  ASSERT_FALSE(x.display.empty()) << "Xvfb did not start";
  const std::string robot = std::string(SINEW_SOURCE_DIR) + "/robots/tripod.json";
  auto spec = load_robot(robot);
  ASSERT_TRUE(spec.ok());
  const int cables_before = static_cast<int>(spec->cables.size());
  {
    EditorSession ed(x.display, dir);
    ed.start(robot);
    ed.wait_for("the Tripod to open", [](const Json& p) { return p["state"]["has_mesh"].get<bool>(); });
    ed.click("cables.new");
    ed.wait_for("the new cable", [&](const Json& p) { return p["state"]["cables"].get<int>() == cables_before + 1; });
    const fs::path autosave = dir / "config" / "autosave" / "robot.json";
    for (int i = 0; i < 200 && !fs::exists(autosave); ++i) EditorSession::pause(0.1);
    ASSERT_TRUE(fs::exists(autosave)) << "no autosave after 20 s";
  }  // the session's destructor kills the editor with SIGKILL
  EditorSession ed(x.display, dir);
  ed.start(robot);
  ed.wait_for("the recovery offer", [](const Json& p) { return p["state"]["recovery_offered"].get<bool>() && p["items"].contains("recovery.recover"); });
  ed.screenshot("recovery");
  ed.click("recovery.recover");
  Json j = ed.wait_for("the recovered design", [](const Json& p) { return !p["state"]["recovery_offered"].get<bool>(); });
  EXPECT_EQ(j["state"]["cables"].get<int>(), cables_before + 1);
  EXPECT_TRUE(j["state"]["dirty"].get<bool>()) << "recovered work is unsaved until the user saves it";
  EXPECT_EQ(j["state"]["path"], robot) << "it belongs to the file it came from";
}


// Co-design in the editor (issue 27, item 3): on a Tripod whose cable points were moved 10 mm
// (a copy with a short walk), tick "Optimize the cables too", Start, and watch the cables move
// while it runs; when it ends, Accept makes the found points the design's in one undo step, and
// Ctrl+Z brings the old ones back.
TEST(EditorGui, CodesignTheCablesThenAcceptAndUndo) {
  ASSERT_TRUE(have("Xvfb") && have("xdotool")) << "the GUI test needs Xvfb and xdotool: run scripts/setup.sh";
  const fs::path dir = fs::path(SINEW_TEST_OUTPUT_DIR) / "gui_codesign";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Xvfb x(1280, 800);
  ASSERT_FALSE(x.display.empty()) << "Xvfb did not start";
  const std::string shipped = std::string(SINEW_SOURCE_DIR) + "/robots/tripod.json";
  auto spec = load_robot(shipped);
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  auto model = compile_model(*spec);
  ASSERT_TRUE(model.ok()) << model.error().message;
  RobotSpec moved = perturb_cable_points(*spec, **model, 0.01, 1);
  moved.body.tet_mesh_path = (fs::path(SINEW_SOURCE_DIR) / "robots" / spec->body.tet_mesh_path).lexically_normal().string();
  GaitSettings& g = moved.gaits.at("walk");
  g.timing = {6, 12, 4};
  g.iterations = 2;
  g.initial_keyframes = {{"front", {0.010, 0.004, 0.010, 0.004}}, {"back", {0.004, 0.010, 0.004, 0.010}}};
  const std::string robot = (dir / "tripod_moved.json").string();
  ASSERT_TRUE(save_robot(robot, moved).ok());

  EditorSession ed(x.display, dir);
  ed.start(robot);
  Json j = ed.wait_for("the moved Tripod to open", [](const Json& p) { return p["state"]["has_mesh"].get<bool>(); });
  ASSERT_FALSE(j.empty());
  const Json before = j["state"]["cable_points"];
  ASSERT_GT(before.size(), 0u);
  ed.click("optimize.cables_too");
  ed.wait_for("the co-design box ticked", [](const Json& p) { return p["state"]["optimize_cables"].get<bool>(); });
  ed.click("optimize.start");
  ed.wait_for("a co-design iteration", [](const Json& p) {
    return p["state"]["codesign_run"].get<bool>() && p["state"]["iterations"].get<int>() >= 1;
  }, 300);
  ed.screenshot("codesign_running");
  j = ed.wait_for("the cables found", [](const Json& p) { return p["state"]["design_pending"].get<bool>(); }, 600);
  ASSERT_FALSE(j.empty());
  EXPECT_TRUE(j["state"]["candidate_cables_shown"].get<bool>());
  EXPECT_EQ(j["state"]["cable_points"], before) << "nothing changes before Accept";
  const double moved_mm = j["state"]["point_displacement_mm"].get<double>();
  // stop the motion at its start, so the viewport shows the found cables at rest over the old ones
  ed.focus();
  ed.key("space");
  ed.screenshot("codesign_found");
  ed.click("optimize.accept_design");
  j = ed.wait_for("the accepted cables", [](const Json& p) {
    return p["state"]["undo_label"] == "Accept co-designed cables" && !p["state"]["design_pending"].get<bool>();
  });
  ASSERT_FALSE(j.empty());
  const Json after = j["state"]["cable_points"];
  ASSERT_EQ(after.size(), before.size());
  double farthest = 0;
  for (size_t i = 0; i < after.size(); ++i) {
    const Eigen::Vector3d a(after[i][0].get<double>(), after[i][1].get<double>(), after[i][2].get<double>());
    const Eigen::Vector3d b(before[i][0].get<double>(), before[i][1].get<double>(), before[i][2].get<double>());
    farthest = std::max(farthest, (a - b).norm());
  }
  EXPECT_NEAR(farthest * 1e3, moved_mm, 1e-6) << "the points the panel said moved are the design's now";
  EXPECT_GT(farthest, 1e-5) << "co-design moved no point";
  EXPECT_FALSE(j["state"]["candidate_cables_shown"].get<bool>());
  EXPECT_TRUE(j["state"]["dirty"].get<bool>());
  ed.screenshot("codesign_accepted");
  // one undo step
  ed.focus();
  ed.key("ctrl+z");
  j = ed.wait_for("the old cables back", [&](const Json& p) { return p["state"]["cable_points"] == before; });
  EXPECT_FALSE(j.empty());
}

// Markers, tracking and calibration (issue 14), on the Tripod: three markers clicked on the
// body, undone and redone, one deleted and brought back; a short optimization gives a motion;
// the tracking of that motion as a stiffer foam would play it (made here from the saved
// result, 0.2 mm of noise) is opened through File > Open tracking, and the tracked markers
// are drawn beside the simulated ones with the RMS error; Calibrate fits Young's modulus in
// the background; Apply changes the design in one undo step.
TEST(EditorGui, MarkersTrackingAndCalibration) {
  ASSERT_TRUE(have("Xvfb") && have("xdotool")) << "the GUI test needs Xvfb and xdotool: run scripts/setup.sh";
  const fs::path dir = fs::path(SINEW_TEST_OUTPUT_DIR) / "gui_calibration";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Xvfb x(1280, 800);
  ASSERT_FALSE(x.display.empty()) << "Xvfb did not start";
  const std::string robot = std::string(SINEW_SOURCE_DIR) + "/robots/tripod.json";
  auto spec = load_robot(robot);
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  auto model = compile_model(*spec);
  ASSERT_TRUE(model.ok()) << model.error().message;
  const Model& m = **model;

  EditorSession ed(x.display, dir);
  ed.start(robot);
  ed.wait_for("the Tripod to open", [](const Json& p) { return p["state"]["has_mesh"].get<bool>() && !p["camera"].is_null(); });
  ed.key("m");
  Json j = ed.wait_for("the marker tool", [](const Json& p) { return p["state"]["tool"] == "place-marker" && p["items"].contains("markers.place"); });
  ASSERT_FALSE(j.empty());
  const ProbeCamera cam(j["camera"]);
  // three points on the torso's front side, apart along one row of pixels
  const double zmax = m.mesh.nodes.col(2).maxCoeff(), ymax = m.mesh.nodes.col(1).maxCoeff();
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector3d>> hits;
  for (int py = 60; py <= 740; py += 6) {
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector3d>> row;
    for (int px = 360; px <= 900; px += 4) {
      Eigen::Vector3d o, d;
      cam.ray(px, py, o, d);
      if (auto h = ray_cast_surface(m.mesh.nodes, m.surface, o, d);
          h && h->position.z() > zmax - 1e-4 && h->position.y() > 0.75 * ymax && h->position.y() < 0.95 * ymax)
        row.push_back({Eigen::Vector2d(px, py), h->position});
    }
    if (row.size() > hits.size()) hits = row;
  }
  ASSERT_GE(hits.size(), 10u) << "no row of the torso's front side in view";
  const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector3d>> clicks = {hits[hits.size() / 6], hits[hits.size() / 2],
                                                                            hits[hits.size() * 5 / 6]};
  for (size_t i = 0; i < clicks.size(); ++i) {
    ed.move_and_click(clicks[i].first.x(), clicks[i].first.y());
    ed.wait_for(std::string("marker ") + std::to_string(i + 1), [&](const Json& p) { return p["state"]["markers"].get<int>() == static_cast<int>(i + 1); });
  }
  // undone and redone like cables; deleted and brought back
  ed.key("ctrl+z");
  ed.wait_for("the undo", [](const Json& p) { return p["state"]["markers"].get<int>() == 2; });
  ed.key("ctrl+y");
  ed.wait_for("the redo", [](const Json& p) { return p["state"]["markers"].get<int>() == 3; });
  ed.click("markers.delete1");
  ed.wait_for("the deletion", [](const Json& p) { return p["state"]["markers"].get<int>() == 2; });
  ed.key("ctrl+z");
  ed.wait_for("the marker back", [](const Json& p) { return p["state"]["markers"].get<int>() == 3; });
  ed.screenshot("1_markers");

  // a motion: an optimization of one iteration, cancelled, and its result saved
  ed.key("Escape");
  ed.click("optimize.start");
  ed.wait_for("an iteration", [](const Json& p) { return p["state"]["iterations"].get<int>() >= 1 || p["state"]["job"] == "failed"; }, 400);
  ed.click("optimize.cancel");
  j = ed.wait_for("the result", [](const Json& p) {
    return p["state"]["job"] != "running" && p["state"]["job"] != "preparing" && p["state"]["has_result"].get<bool>();
  }, 120);
  ASSERT_FALSE(j.empty());
  const fs::path result_path = dir / "tripod_result.json";
  ed.click("playback.save_result");
  ed.answer_dialog(result_path.string());
  for (int i = 0; i < 100 && !fs::exists(result_path); ++i) EditorSession::pause(0.1);
  ASSERT_TRUE(fs::exists(result_path));

  // the "real" robot: the same markers, 20% stiffer foam, the result's controls played
  RobotSpec with_markers = *spec;
  for (size_t i = 0; i < clicks.size(); ++i) {
    const Eigen::Vector3d& p = clicks[i].second;
    with_markers.markers.push_back({std::string("m") + std::to_string(i + 1), {p.x(), p.y(), p.z()}});
  }
  auto seq = load_controls(result_path.string());
  ASSERT_TRUE(seq.ok()) << seq.error().message;
  auto u = match_controls(*seq, m, seq->length(), result_path.string());
  ASSERT_TRUE(u.ok()) << u.error().message;
  RobotSpec real = with_markers;
  real.material.youngs_modulus *= 1.2;
  auto mesh = load_body_mesh(real);
  ASSERT_TRUE(mesh.ok());
  auto sim = simulate_markers(real, *mesh, *u);
  ASSERT_TRUE(sim.ok()) << sim.error().message;
  const TrackingData tracked = synthetic_tracking(*sim, {"m1", "m2", "m3"}, real.simulation.time_step, 2e-4, 11);
  const fs::path track_path = dir / "tripod_tracking.csv";
  std::ofstream(track_path) << tracking_to_csv(tracked);

  ed.click("menu.file");
  ed.click("menu.file.open_tracking");
  ed.answer_dialog(track_path.string());
  j = ed.wait_for("the tracking beside the motion", [](const Json& p) {
    return p["state"]["tracking_markers"].get<int>() == 3 && p["state"].contains("marker_rms");
  });
  ASSERT_FALSE(j.empty());
  EXPECT_EQ(j["state"]["tracking_mismatch"], "");
  EXPECT_EQ(j["state"]["markers_compared"].get<int>(), 3);
  const double rms_before = j["state"]["marker_rms"].get<double>();
  EXPECT_LT(rms_before, 0.02) << "the same motion, a stiffer foam: millimetres apart";
  ed.key("space");
  ed.screenshot("2_tracking");

  // Calibrate Young's modulus only (friction is ticked by default), in the background; then Apply
  ed.click("calibrate.fit.friction");
  ed.click("calibrate.start");
  j = ed.wait_for("the calibration", [](const Json& p) {
    return p["state"]["calibration"] == "finished" || p["state"]["calibration"] == "failed";
  }, 600);
  ASSERT_FALSE(j.empty());
  ASSERT_EQ(j["state"]["calibration"], "finished") << j["state"]["calibration_message"];
  EXPECT_TRUE(j["state"]["calibration_can_apply"].get<bool>());
  const int revision = j["state"]["revision"].get<int>();
  ed.screenshot("3_calibrated");
  ed.click("calibrate.apply");
  j = ed.wait_for("the fit applied", [&](const Json& p) {
    return p["state"]["revision"].get<int>() != revision && !p["state"]["calibration_can_apply"].get<bool>();
  });
  ASSERT_FALSE(j.empty());
  EXPECT_NE(j["state"]["status"].get<std::string>().find("applied the calibration"), std::string::npos) << j["state"]["status"];
  const double e0 = spec->material.youngs_modulus;
  EXPECT_NEAR(j["state"]["youngs_modulus"].get<double>(), 1.2 * e0, 0.1 * e0) << "the foam the tracking was made with";
  ed.screenshot("4_applied");
  ed.key("ctrl+z");  // one undo step takes it back
  j = ed.wait_for("the undo of the fit", [&](const Json& p) { return p["state"]["revision"].get<int>() > revision + 1; });
  EXPECT_DOUBLE_EQ(j["state"]["youngs_modulus"].get<double>(), e0);
  for (const char* stage : {"1_markers", "2_tracking", "3_calibrated", "4_applied"})
    EXPECT_TRUE(fs::exists(dir / (std::string("stage_") + std::string(stage) + ".png"))) << stage;
}

}  // namespace
}  // namespace sinew
