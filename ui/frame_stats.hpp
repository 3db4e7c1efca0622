#pragma once
// Where the editor's frame time goes, for bench/editor_frame_time.sh
// (--frame-stats FILE): frame times split by whether an optimization ran.
#include <string>
#include <vector>

namespace sinew::ui {

// Where a frame's time goes [s]: building the ImGui frame (panels, input), building
// and submitting the viewport's scene, submitting ImGui's draw data, and swapping
// (which waits for the rasterizer: with Mesa's llvmpipe, the fill).
struct FramePhases {
  double ui = 0, scene = 0, imgui_gl = 0, swap = 0;
};

// Frame times [s], split by whether an optimization was running: the time to make a
// frame (input to presented), with its phases, and the interval from one frame's start
// to the next for frames drawn back to back (while the user interacts).
struct FrameStats {
  struct Series {
    std::vector<double> frame, interval;
    std::vector<FramePhases> phases;
  };
  Series idle, optimizing;
  std::vector<double> iteration_seconds;  // the optimizer's iterations that ran meanwhile (its own timing)
  // interval < 0: the frame followed a wait, not another frame
  void add(double frame_seconds, double interval, const FramePhases& phases, bool busy) {
    Series& s = busy ? optimizing : idle;
    s.frame.push_back(frame_seconds);
    s.phases.push_back(phases);
    if (interval >= 0) s.interval.push_back(interval);
  }
  std::string to_json() const;
};

}  // namespace sinew::ui
