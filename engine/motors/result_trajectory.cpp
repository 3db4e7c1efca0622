#include "motors/result_trajectory.hpp"

#include <nlohmann/json.hpp>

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
  const auto gait = nlohmann::json::parse(r.gait_json.empty() ? "{}" : r.gait_json, nullptr, false);
  if (gait.is_object()) {
    const auto prep = gait.find("prep_steps"), cycle = gait.find("cycle_steps");
    if (prep != gait.end() && cycle != gait.end() && prep->is_number_integer() && cycle->is_number_integer()) {
      t.prep_steps = prep->get<int>();
      t.cycle_steps = cycle->get<int>();
    }
  }
  return t;
}

}  // namespace sinew
