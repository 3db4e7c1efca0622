#pragma once
// The self-describing record of one optimization (io/result_io.hpp), built the
// same way by the command line and the editor's background job.
#include <string>

#include "control/parameterization.hpp"
#include "io/result_io.hpp"
#include "opt/gait.hpp"
#include "opt/optimizer.hpp"

namespace sinew {

struct ResultSource {
  std::string robot_path;   // as the user named it ("" for an unsaved design)
  std::string robot_bytes;  // the robot file's bytes (or the design's JSON) for the content hash
};

ResultRecord make_result_record(const Model& model, const GaitSettings& gait, const ControlParameterization& param,
                                const OptimizationProblem& problem, const OptimizationResult& result,
                                const ResultSource& source);

}  // namespace sinew
