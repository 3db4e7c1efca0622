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
#include <sstream>
#include <string>
#include <thread>

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/result_io.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/surface_query.hpp"
#include "model/compile.hpp"
#include "opt/gait.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Json = nlohmann::json;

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
  void start(const std::string& robot) {
    pid_ = spawn({SINEW_BINARY, robot, "--config-dir", (dir_ / "config").string(), "--screenshot-dir", dir_.string(),
                  "--frame-stats", (dir_ / "frame_stats.json").string(), "--size", "1280", "800"},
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
  // waits until the probe satisfies `ok`
  Json wait_for(const std::string& what, const std::function<bool(const Json&)>& ok, double seconds = 60) {
    const auto t0 = Clock::now();
    while (std::chrono::duration<double>(Clock::now() - t0).count() < seconds) {
      Json j = probe();
      if (j.contains("state") && ok(j)) return j;
      int status = 0;
      if (pid_ > 0 && waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        ADD_FAILURE() << "the editor exited while waiting for: " << what << "\n" << log();
        return Json::object();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ADD_FAILURE() << "timed out waiting for: " << what << "\nlast probe state: " << probe()["state"].dump() << "\n" << log();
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
    const auto& r = j["items"][id];
    move_and_click((r[0].get<double>() + r[2].get<double>()) / 2, (r[1].get<double>() + r[3].get<double>()) / 2);
  }
  void key(const std::string& k) { xdo("key " + k); pause(0.3); }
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
  for (size_t i = 0; i < 3; ++i) {
    const Eigen::Vector3d p = surface_point_position((*saved_model)->surface, cable.points[i].triangle, cable.points[i].barycentric, rest);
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

}  // namespace
}  // namespace sinew
