#include "motors/result_trajectory.hpp"

namespace sinew {

Result<MotorTrajectory> trajectory_from_result(const ResultRecord& r, const ResultTrajectoryOptions& o) {
  if (r.mode != ControlMode::kContraction)
    return Error::invalid("this result controls cable tensions, not contracted lengths: the motors play position "
                          "set-points only (optimize a gait with \"control\": \"contraction\")");
  MotorTrajectory t;
  t.dt = r.dt;
  t.motor_names = r.motor_names;
  t.controls = o.zero_slack ? r.controls_post : r.controls;
  // phases from the gait settings; a result without them plays once, start to end
  if (r.gait) {
    t.prep_steps = r.gait->timing.prep_steps;
    t.cycle_steps = r.gait->timing.cycle_steps;
  }
  return t;
}

}  // namespace sinew
