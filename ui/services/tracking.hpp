#pragma once
// The tracking service: a tracking file of the real robot beside the design, and its markers.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calib/tracking.hpp"
#include "model/model.hpp"
#include "spec/robot_spec.hpp"
#include "ui/services/log.hpp"

namespace sinew::ui {

// a tracking file opened beside the design (File > Open tracking): what a camera saw of the
// real robot, drawn beside the simulated markers during playback
struct Tracking {
  std::shared_ptr<const TrackingData> data;
  std::string path;
  // in words: the robot's markers the file lacks and the file's markers the robot lacks ("" if they match)
  std::string mismatch;
  // reads the file; a bad file is logged with its line and column and nothing changes
  bool open(const std::string& file, const RobotSpec& spec, Log& log);
  void check(const RobotSpec& spec);  // the names again (markers added, renamed, deleted)
  void clear();
};
// the mismatch between the robot's marker names and the tracking file's, in words ("" if none)
std::string marker_mismatch(const RobotSpec& spec, const TrackingData& tracking);
// marker `column` of the tracking at time t [s]: linear between the two frames around t, if both
// saw it (an occluded marker is missing, never zero); none outside the tracked time
std::optional<Eigen::Vector3d> tracked_position(const TrackingData& tracking, int column, double t);

// the simulated markers of a motion at step k against the tracking at time k * time_step
struct MarkerComparison {
  std::vector<Eigen::Vector3d> simulated;               // per model marker
  std::vector<std::optional<Eigen::Vector3d>> tracked;  // per model marker, if the tracking has it then
  double rms_m = 0;                                     // over the markers compared
  int compared = 0;
};
MarkerComparison compare_markers(const Model& model, const Eigen::VectorXd& x, int step, const TrackingData* tracking);

}  // namespace sinew::ui
