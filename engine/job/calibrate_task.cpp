#include "job/calibrate_task.hpp"

#include <cstdio>

#include "model/compile.hpp"

namespace sinew {

Result<CalibrationInputs> load_calibration_inputs(const RobotSpec& spec, const std::string& tracking_path,
                                                  const std::string& controls_path, bool use_u) {
  CalibrationInputs in;
  auto tracking = read_tracking_file(tracking_path);
  if (!tracking) return tracking.error();
  in.tracking = std::move(*tracking);
  auto mesh = load_body_mesh(spec);
  if (!mesh) return mesh.error();
  in.mesh = std::move(*mesh);
  auto model = compile_model(spec, in.mesh);
  if (!model) return model.error();
  in.model = *model;
  auto seq = load_controls(controls_path);
  if (!seq) return seq.error();
  in.controls_file = *seq;
  ControlSequence played = *seq;
  in.used_post = !use_u && !seq->values_post.empty() && !seq->values_post.front().empty();
  if (in.used_post) played.values = seq->values_post;
  auto u = match_controls(played, *in.model, played.length(), controls_path);
  if (!u) return u.error();
  in.controls = std::move(*u);
  return in;
}

std::string calibration_progress_text(const CalibrationIteration& it, const std::vector<ModelParameter>& fit) {
  std::string s;
  char buf[160];
  std::snprintf(buf, sizeof buf, "iteration %2d: rms marker error %.3f mm", it.iteration, it.rms_error_m * 1e3);
  s = buf;
  for (size_t j = 0; j < it.values.size() && j < fit.size(); ++j) {
    std::snprintf(buf, sizeof buf, "  %s %.5g", parameter_name(fit[j]), it.values[j]);
    s += buf;
  }
  std::snprintf(buf, sizeof buf, "  (%.1f s)", it.seconds);
  return s + buf;
}

}  // namespace sinew
