#pragma once
// Co-design of the cable points with the controls (opt/codesign.hpp), the one way the command
// line (optimize --design cable_points), the editor's job ("Optimize the cables too") and
// sinew_bench --only codesign run it: prepare the start design as a control-only run does
// (job/optimize_task.hpp: compile with the gait's incline, parameterize, settle), gait discovery
// when the start is the default one, then the joint Gauss-Newton over keyframes and cable
// points, and the result record of the found design with its speeds over cycles 1-2 and 3-4.
#include <atomic>
#include <functional>
#include <memory>
#include <optional>

#include <Eigen/Core>

#include "common/result.hpp"
#include "job/optimize_task.hpp"
#include "job/result_record.hpp"
#include "opt/codesign.hpp"
#include "opt/optimizer.hpp"

namespace sinew {

// what a caller hears while it runs (any may be empty)
struct CodesignTaskSink {
  std::function<void(const PreparedOptimization&)> prepared;   // the start design, compiled and settled
  std::function<void(const DiscoveryProgress&)> discovery;
  // after every joint iteration (0: the start), with the design and motion it reached
  std::function<void(const CodesignIteration&)> iteration;
};

struct CodesignTaskOutcome {
  PreparedOptimization prepared;        // of the start design
  CodesignResult codesign;              // the designs (start and found), the found spec, the notes
  OptimizationResult result;            // the found design's controls and motion, as a control-only run reports them
  ResultRecord record;                  // of the found design (codesign.model)
};

// request.method, quasi_newton_handover and turn_per_stage_deg do not apply (Gauss-Newton only);
// options.max_iterations is replaced by the gait's iteration cap, options.cancel by `cancel`,
// options.threads by request.threads, options.on_iteration by the sink's.
// A kCancelled error when cancelled before the joint iterations started; cancelled later, the
// best design and controls so far.
Result<CodesignTaskOutcome> run_codesign_task(const OptimizeTaskRequest& request, const CodesignOptions& options,
                                              const CodesignTaskSink& sink, const std::atomic<bool>* cancel = nullptr);

// "co-design iteration 3 of at most 30: objective 1.23e-01 (gait 1.20e-01, regularizer 3.1e-03),
// largest point move 2.10 mm, 1 rebound, 2 trials, 4.87 s (sensitivities 1.22 s)"
std::string codesign_progress_text(const CodesignIteration& it, int max_iterations);

}  // namespace sinew
