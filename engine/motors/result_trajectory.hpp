#pragma once
// The motor trajectory of an optimization result file (io/result_io.hpp):
// u_post (zero slack) by default, or u; the prep and cycle lengths from the
// gait settings stored in the result.
#include "common/result.hpp"
#include "io/result_io.hpp"
#include "motors/playback.hpp"

namespace sinew {

struct ResultTrajectoryOptions {
  bool zero_slack = true;  // u_post (paper III-B-2); false: the optimizer's u
};

Result<MotorTrajectory> trajectory_from_result(const ResultRecord& result, const ResultTrajectoryOptions& options = {});

}  // namespace sinew
