#include "ui/app_window.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <malloc.h>

#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

namespace sinew::ui {
namespace {

Editor* g_editor = nullptr;  // for the GLFW callbacks (one window, one editor)

// the last input event: the window draws continuously for a moment after one (hover
// highlights, drags, tooltips), and otherwise only when the editor's picture changes
double g_last_input = 0;
void touched() { g_last_input = glfwGetTime(); }


void on_drop(GLFWwindow*, int count, const char** paths) {
  touched();
  if (!g_editor) return;
  std::vector<std::string> v(paths, paths + count);
  g_editor->on_drop(v);
}

void on_close(GLFWwindow* w) {
  // closing the window asks about unsaved work first
  glfwSetWindowShouldClose(w, GLFW_FALSE);
  if (g_editor) g_editor->request_quit();
}

// the editor's shortcut keys from GLFW's (the only place that knows GLFW's codes)
Key editor_key(int key) {
  switch (key) {
    case GLFW_KEY_ESCAPE: return Key::kEscape;
    case GLFW_KEY_SPACE: return Key::kSpace;
    case GLFW_KEY_DELETE: return Key::kDelete;
    case GLFW_KEY_BACKSPACE: return Key::kBackspace;
    case GLFW_KEY_F5: return Key::kF5;
    case GLFW_KEY_F12: return Key::kF12;
    case GLFW_KEY_B: return Key::kB;
    case GLFW_KEY_M: return Key::kM;
    case GLFW_KEY_C: return Key::kC;
    case GLFW_KEY_F: return Key::kF;
    case GLFW_KEY_N: return Key::kN;
    case GLFW_KEY_O: return Key::kO;
    case GLFW_KEY_P: return Key::kP;
    case GLFW_KEY_Q: return Key::kQ;
    case GLFW_KEY_S: return Key::kS;
    case GLFW_KEY_Y: return Key::kY;
    case GLFW_KEY_Z: return Key::kZ;
    default: return Key::kNone;
  }
}

// ImGui 1.86 reads the keys' state once a frame, not their events: a key pressed and
// released between two frames (a quick tap, xdotool, a remote desktop) was never seen
// down, so Escape did not close a menu and Ctrl+A did not select. Such a release is held
// back for one frame.
std::vector<int> g_pressed_since_frame, g_release_held;

void set_modifiers(ImGuiIO& io) {
  io.KeyCtrl = io.KeysDown[GLFW_KEY_LEFT_CONTROL] || io.KeysDown[GLFW_KEY_RIGHT_CONTROL];
  io.KeyShift = io.KeysDown[GLFW_KEY_LEFT_SHIFT] || io.KeysDown[GLFW_KEY_RIGHT_SHIFT];
  io.KeyAlt = io.KeysDown[GLFW_KEY_LEFT_ALT] || io.KeysDown[GLFW_KEY_RIGHT_ALT];
  io.KeySuper = io.KeysDown[GLFW_KEY_LEFT_SUPER] || io.KeysDown[GLFW_KEY_RIGHT_SUPER];
}

// before the frame: the keys tapped since the last frame are down for this one
void hold_tapped_keys() {
  ImGuiIO& io = ImGui::GetIO();
  for (int k : g_release_held)
    if (k >= 0 && k < IM_ARRAYSIZE(io.KeysDown)) io.KeysDown[k] = true;
  if (!g_release_held.empty()) set_modifiers(io);
  g_pressed_since_frame.clear();
}

// after the frame: and released
void release_tapped_keys() {
  ImGuiIO& io = ImGui::GetIO();
  for (int k : g_release_held)
    if (k >= 0 && k < IM_ARRAYSIZE(io.KeysDown)) io.KeysDown[k] = false;
  if (!g_release_held.empty()) set_modifiers(io);
  g_release_held.clear();
}

void on_key(GLFWwindow*, int key, int, int action, int mods) {
  touched();
  if (action == GLFW_PRESS) g_pressed_since_frame.push_back(key);
  if (action == GLFW_RELEASE &&
      std::find(g_pressed_since_frame.begin(), g_pressed_since_frame.end(), key) != g_pressed_since_frame.end())
    g_release_held.push_back(key);
  const Key k = editor_key(key);
  if (g_editor && action == GLFW_PRESS && k != Key::kNone)
    g_editor->on_key({k, (mods & GLFW_MOD_CONTROL) != 0, (mods & GLFW_MOD_SHIFT) != 0});
}
void on_cursor(GLFWwindow*, double, double) { touched(); }
void on_button(GLFWwindow*, int, int, int) { touched(); }
void on_scroll(GLFWwindow*, double, double) { touched(); }
void on_char(GLFWwindow*, unsigned) { touched(); }
void on_focus(GLFWwindow*, int) { touched(); }
void on_refresh(GLFWwindow*) { touched(); }
void on_size(GLFWwindow*, int, int) { touched(); }

void on_glfw_error(int code, const char* what) { std::fprintf(stderr, "sinew: GLFW error %d: %s\n", code, what); }

}  // namespace

int run_editor(const EditorOptions& options) {
  // Mesa's software rasterizer allocates and frees megabytes of vertex and bin memory
  // every frame; with glibc's default thresholds each of those is a fresh mmap (or a trim
  // of the heap top) and a few hundred page faults. Keeping freed memory in the heap
  // took 6 ms off a 1280x800 frame of the Puppy under Xvfb (24 -> 17 ms); the cost is
  // that the editor returns freed memory to the system only past 256 MB.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) {
    std::fprintf(stderr,
                 "sinew: cannot open a window (no display?). Run the editor on a desktop, or under xvfb-run, or use the "
                 "headless commands: sinew --help\n");
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GL_TRUE);
  GLFWwindow* window = glfwCreateWindow(options.width, options.height, "Sinew", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "sinew: cannot create an OpenGL 3.3 window; update the graphics driver (Mesa) or use the headless commands\n");
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(options.self_test ? 0 : 1);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  int exit_code = 0;
  {
    Editor editor(options);
    g_editor = &editor;
    // the layout is kept between sessions in the config directory
    static std::string ini;
    ini = options.config_dir.empty() ? Settings("").layout_path() : Settings(options.config_dir).layout_path();
    io.IniFilename = ini.c_str();
    ImGui::StyleColorsDark();
    ImGui::GetStyle().WindowRounding = 3;
    // installed first: the ImGui backend chains to them
    glfwSetKeyCallback(window, on_key);
    glfwSetCursorPosCallback(window, on_cursor);
    glfwSetMouseButtonCallback(window, on_button);
    glfwSetScrollCallback(window, on_scroll);
    glfwSetCharCallback(window, on_char);
    glfwSetWindowFocusCallback(window, on_focus);
    glfwSetWindowRefreshCallback(window, on_refresh);
    glfwSetFramebufferSizeCallback(window, on_size);
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330");
    glfwSetDropCallback(window, on_drop);
    glfwSetWindowCloseCallback(window, on_close);
    if (!editor.init_gl()) exit_code = 1;

    using clock = std::chrono::steady_clock;
    const auto seconds = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
    clock::time_point last_start{};
    bool waited = true;
    int frames = 0;
    touched();
    while (exit_code == 0 && !editor.wants_quit() && !(options.self_test && editor.self_test_done())) {
      // wait for input, or until the picture changes by itself; draw continuously for a
      // second after input
      constexpr double kInteractive = 1.0;
      double wait = editor.seconds_until_next_frame();
      if (glfwGetTime() - g_last_input < kInteractive) wait = 0;
      if (wait > 0) {
        glfwWaitEventsTimeout(wait);
        waited = true;
      } else {
        glfwPollEvents();
      }
      const auto t0 = clock::now();
      hold_tapped_keys();
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      int w = 0, h = 0;
      glfwGetFramebufferSize(window, &w, &h);
      editor.frame(w, h);
      ImGui::Render();
      const auto t1 = clock::now();
      release_tapped_keys();
      editor.render_viewport(w, h);
      const auto t2 = clock::now();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      editor.after_render(w, h);
      const auto t3 = clock::now();
      glfwSwapBuffers(window);
      const auto done = clock::now();
      // the first frames compile shaders
      if (++frames > 3)
        editor.record_frame_time(seconds(t0, done), waited ? -1.0 : seconds(last_start, t0),
                                 FramePhases{seconds(t0, t1), seconds(t1, t2), seconds(t2, t3), seconds(t3, done)});
      last_start = t0;
      waited = false;
      if (options.max_fps > 0 && !options.self_test)
        std::this_thread::sleep_until(t0 + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(1 / options.max_fps)));
    }
    if (options.self_test) {
      exit_code = editor.self_test_result() == 0 ? exit_code : 1;
      std::printf("self-test: %s (%d GL errors)\n", exit_code == 0 ? "passed" : "FAILED", editor.self_test_result());
    }
    editor.on_exit();
    g_editor = nullptr;
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
  }
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return exit_code;
}

}  // namespace sinew::ui
