#pragma once
// Tracking files: marker positions seen by a motion-capture system, over time.
//   - plain CSV with the header `t,marker,x,y,z` (seconds, metres, one row per marker and
//     frame, the robot's frame: x forward, y up);
//   - OptiTrack Motive's CSV export (header rows name the markers, the coordinate rows say
//     Position X/Y/Z, the settings row gives the length unit; blank cells are occluded
//     markers: missing, never zero).
// Errors name the line and column.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"

namespace sinew {

struct TrackingData {
  std::string path;                  // where it was read from ("" if built in memory)
  std::string format;                // "csv" or "motive"
  std::vector<std::string> markers;  // names, in column order
  std::vector<double> times;         // per frame [s], strictly increasing
  // frames by 3 * #markers [m]: marker j of frame f at (f, 3j..3j+2); NaN where the marker was not seen
  Eigen::MatrixXd positions;
  int frames() const { return static_cast<int>(times.size()); }
  int marker_index(const std::string& name) const;  // -1 if absent
  bool seen(int frame, int marker) const;
  int observations() const;          // seen (frame, marker) pairs
};

// reads either format (told apart by the first line)
Result<TrackingData> read_tracking_file(const std::string& path);
Result<TrackingData> parse_tracking(const std::string& text, const std::string& name_for_errors = "tracking file");
// tracking data from simulated markers (rows: frames at 0, dt, 2 dt, ...; columns 3 per
// marker), with Gaussian noise of `noise` metres per coordinate from `seed`: synthetic data
// for checking a fit, and for a user to try calibration before the camera is set up
TrackingData synthetic_tracking(const Eigen::MatrixXd& markers, const std::vector<std::string>& names, double dt,
                                double noise, unsigned seed);

// the plain format (t,marker,x,y,z); NaN positions are left out
std::string tracking_to_csv(const TrackingData& data);

}  // namespace sinew
