#pragma once
// What an optimization reports, iteration by iteration and for a continuation towards a
// sharp turn, with the fields the result file stores (io/result_io.hpp). Apart from the
// optimizer so that what reads results (plots, motors, sweeps) does not depend on it.
#include <string>
#include <vector>

#include "common/field.hpp"

namespace sinew {

struct ObjectiveTermValue {
  std::string name;
  double value = 0;
  bool operator==(const ObjectiveTermValue&) const = default;
};
template <class V, FieldsOf<ObjectiveTermValue> T>
void visit_fields(V& v, T& t) {
  v(Field("name"), t.name);
  v(Field("value"), t.value);
}

struct IterationReport {
  int iteration = 0;              // 0 is the initial guess
  double objective = 0, com = 0, slack = 0;
  std::vector<ObjectiveTermValue> terms;  // every active objective term, in objective_terms() order
  double step_norm = 0;           // |z_new - z_old|
  double gradient_norm = 0;       // projected gradient
  int line_search_trials = 0;
  int failed_rollouts = 0;        // trials whose rollout did not simulate (diverged) or gave a non-finite objective
  double seconds = 0;             // wall time of this iteration (sensitivities + line search)
  double rollout_seconds = 0;     // mean rollout time of its trials
  double sensitivity_seconds = 0;
  bool accepted = false;
  bool quasi_newton = false;      // an L-BFGS iteration (OptimizerMethod::kLbfgs, or after Gauss-Newton crawled)
  // the run this iteration belongs to when a continuation towards a sharp turn ran
  // (OptimizerOptions::turn_per_stage_deg): stage 0 the direct run, 1..stages the
  // continuation, whose last stage is on the gait's own targets; 1 of 1 without one
  int stage = 1, stages = 1;
  double stage_turn_deg = 0;      // how far that run's targets turn [deg]
  bool operator==(const IterationReport&) const = default;
};
template <class V, FieldsOf<IterationReport> T>
void visit_fields(V& v, T& it) {
  v(Field("iteration").ge(0), it.iteration);
  v(Field("objective"), it.objective);
  v(Field("com"), it.com);
  v(Field("slack"), it.slack);
  v(Field("terms").omit_default(), it.terms);
  v(Field("step"), it.step_norm);
  v(Field("gradient"), it.gradient_norm);
  v(Field("line_search_trials").ge(0), it.line_search_trials);
  v(Field("failed_rollouts").ge(0), it.failed_rollouts);
  v(Field("seconds").in("s"), it.seconds);
  v(Field("rollout_seconds").in("s"), it.rollout_seconds);
  v(Field("sensitivity_seconds").in("s"), it.sensitivity_seconds);
  v(Field("accepted"), it.accepted);
  v(Field("quasi_newton"), it.quasi_newton);
  v(Field("stage").ge(0), it.stage);
  v(Field("stages").ge(1), it.stages);
  v(Field("stage_turn_deg").in("deg"), it.stage_turn_deg);
}

// the continuation towards a sharp turn (OptimizerOptions::turn_per_stage_deg): the direct
// run's figures, each stage's, and which was kept
struct ContinuationStage {
  double target_turn_deg = 0;     // how far this stage's targets turn
  int iterations = 0;
  double objective = 0;           // on this stage's targets (the last stage's: the gait's own)
  double heading_change_deg = 0;  // of its best controls
  double seconds = 0;
  bool operator==(const ContinuationStage&) const = default;
};
template <class V, FieldsOf<ContinuationStage> T>
void visit_fields(V& v, T& s) {
  v(Field("target_turn_deg").in("deg"), s.target_turn_deg);
  v(Field("iterations").ge(0), s.iterations);
  v(Field("objective"), s.objective);
  v(Field("heading_change_deg").in("deg"), s.heading_change_deg);
  v(Field("seconds").in("s"), s.seconds);
}

struct ContinuationReport {
  double direct_objective = 0, direct_heading_change_deg = 0, direct_seconds = 0;
  std::vector<ContinuationStage> stages;
  bool kept = false;    // the last stage's objective was lower than the direct run's: its result is the one returned
  std::string failure;  // why a stage could not run, if one could not (the direct result is then kept)
  bool operator==(const ContinuationReport&) const = default;
};
template <class V, FieldsOf<ContinuationReport> T>
void visit_fields(V& v, T& c) {
  v(Field("direct_objective"), c.direct_objective);
  v(Field("direct_heading_change_deg").in("deg"), c.direct_heading_change_deg);
  v(Field("direct_seconds").in("s"), c.direct_seconds);
  v(Field("stages"), c.stages);
  v(Field("kept"), c.kept);
  v(Field("failure"), c.failure);
}

}  // namespace sinew
