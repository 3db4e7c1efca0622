#pragma once
// What the io tests share: a temporary folder, error messages of results, a short simulation.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "sim/rollout.hpp"

namespace sinew::io_test {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    static int counter = 0;  // shared by every test file (an inline function's static)
    std::string name = "sinew_io_test_";
    name += std::to_string(getpid());
    name += '_';
    name += std::to_string(counter++);
    path_ = fs::temp_directory_path() / name;
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream(file(name), std::ios::binary) << content;
    return file(name);
  }

 private:
  fs::path path_;
};

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// the error message of a failed result, and a test failure if it succeeded
template <class T>
std::string error_of(const Result<T>& r) {
  if (r.ok()) {
    ADD_FAILURE() << "expected an error";
    return "";
  }
  return r.error().message;
}

// "line L, column C" of the character at `pos` of `text` (both from 1), as the parser says it
inline std::string line_column_at(const std::string& text, size_t pos) {
  EXPECT_LT(pos, text.size());
  size_t line = 1, start = 0;
  for (size_t i = 0; i < pos && i < text.size(); ++i)
    if (text[i] == '\n') {
      ++line;
      start = i + 1;
    }
  std::string s = "line ";
  s += std::to_string(line);
  s += ", column ";
  s += std::to_string(pos - start + 1);
  return s;
}

struct Simulated {
  std::shared_ptr<const Model> model;
  Trajectory trajectory;
};

inline Simulated simulate_box(int steps) {
  auto robot = testing::make_box_robot();
  Simulated s;
  s.model = testing::compile_or_die(robot.spec, robot.mesh);
  if (!s.model) return s;
  Simulator sim(s.model);
  const Eigen::VectorXd x0 = s.model->rest_positions();
  Eigen::MatrixXd u(steps, 1);
  for (int k = 0; k < steps; ++k) u(k, 0) = 0.001 * k;
  s.trajectory = rollout(sim, x0, x0, u);
  return s;
}

}  // namespace sinew::io_test
