#pragma once
// Gait discovery: a global search for a good start before Gauss-Newton, so a new
// design walks from the default start without a hand-made guess. Two stages:
//   1. structured seeds: per independent motor a raised-cosine wave over the cycle's
//      keyframes, with phase lags across the motors (travelling waves both ways,
//      alternating antiphase, seeded random phases) at two amplitudes, plus the
//      default start;
//   2. CMA-ES (Hansen's covariance matrix adaptation, "The CMA Evolution Strategy: A
//      Tutorial", 2016) from the best seed, on keyframes normalized to their bounds.
// Candidates are rollouts on the screening horizon (the gait's own: the preparatory
// phase and two cycles), on `threads` workers, ranked by the gait's objective with its
// COM term taken up to a constant offset (the mean COM error over the horizon) and
// without its heading term (Gauss-Newton's to fix: seeds that walk also turn): against
// a target faster than the design can walk, the plain COM term ranks static offsets (a
// body that leans or lunges forward once, or one that the contractions shift back) above
// slow but sustained walking, and Gauss-Newton from a lean finds a lean. Every rollout
// starts from an exact Hessian (Simulator::reset_warm_start), and candidates are
// ranked by (score, index), so the result depends only on the seed, not on the
// number of threads or their timing.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "control/parameterization.hpp"
#include "opt/objective.hpp"

namespace sinew {

struct OptimizationProblem;

struct DiscoveryOptions {
  unsigned seed = 1;             // the search's random seed (random phases, CMA-ES samples)
  int threads = 2;               // rollouts evaluated at once
  int generations = 6;           // CMA-ES generations after the seeds, at most
  int patience = 2;              // ... stopping after this many in a row found nothing better
  int population = 0;            // CMA-ES population; 0: 4 + 3 ln(#parameters)
  int screening_cycles = 2;      // horizon of a candidate's rollout: the prep phase and this many cycles (2: the gait's own)
  const std::atomic<bool>* cancel = nullptr;
};

struct DiscoveryProgress {
  std::string stage;             // "seeds" or "cma-es"
  int generation = 0;            // 0 for the seeds
  int evaluations = 0;           // rollouts so far
  int failed = 0;                // of which did not simulate
  double best_objective = 0;     // on the screening horizon
  double best_score = 0;         // what the search ranks by
  double best_speed = 0;         // [body lengths / min] over the screened cycles of the best candidate
  double seconds = 0;
};

// one screened candidate, for a designer (or a developer) asking what the search tried
struct DiscoveryCandidate {
  std::string origin;
  double score = 0;              // what the search ranks by (discover_gait)
  double objective = 0;          // on the screening horizon (+inf: did not simulate)
  double speed = 0;              // [body lengths / min] over the screened cycles
  double speed_last_cycle = 0;   // ... over the last screened cycle alone (a lunge has moved on the first only)
  std::vector<ObjectiveTermValue> terms;  // its objective per term
};

struct DiscoveryReport {
  Eigen::VectorXd z;             // the best candidate
  std::string best_origin;       // "default start", "seed: travelling wave ...", "cma-es generation 3"
  double objective = 0;          // its objective on the screening horizon
  double default_objective = 0;  // the default start's, for comparison
  double score = 0, default_score = 0;  // what the search ranks by, the best's and the default start's
  double speed = 0;              // its speed over the screened cycles [body lengths / min]
  int evaluations = 0, failed = 0, generations = 0;
  double seconds = 0;
  std::vector<DiscoveryCandidate> seeds;  // the structured seeds as screened, in order
  bool cancelled = false;
};

// z_default is the default start (one of the candidates). An error only if no candidate
// simulates at all; a cancel returns the best so far with `cancelled` set.
Result<DiscoveryReport> discover_gait(const OptimizationProblem& problem, const ControlParameterization& param,
                                      const Eigen::VectorXd& z_default, const DiscoveryOptions& options,
                                      const std::function<void(const DiscoveryProgress&)>& on_progress = {});

}  // namespace sinew
