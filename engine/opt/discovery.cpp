#include "opt/discovery.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
#include <thread>

#include <Eigen/Eigenvalues>

#include "opt/optimizer.hpp"
#include "sim/rollout_pool.hpp"

namespace sinew {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Candidate {
  Eigen::VectorXd z;
  std::string origin;
  double score = kInf;      // what candidates are ranked by (screening_score)
  double objective = kInf;
  double speed = 0;
  double speed_last = 0;
  std::vector<ObjectiveTermValue> terms;
};

// scores candidates by rollouts on the screening horizon, `threads` at a time
class Evaluator {
 public:
  Evaluator(const OptimizationProblem& prob, const ControlParameterization& param, const DiscoveryOptions& opt)
      : prob_(prob), param_(param), opt_(opt), sims_(prob.model, opt.threads, opt.cancel) {
    const GaitTiming& t = param.timing();
    steps_ = std::min(t.total_steps(), t.prep_steps + std::max(1, opt.screening_cycles) * t.cycle_steps);
    cycles_ = (steps_ - t.prep_steps) / t.cycle_steps;
    // the score: the objective with a free COM offset and without the heading term. A robot
    // that leans or lunges forward once and then stands lowers the fixed-offset COM term at
    // every later step as much as a slow walk does, so against a target it cannot keep up
    // with that term ranks static offsets, not locomotion; up to the offset, a steady walk
    // at speed s scores (s - v)^2 times the target's own spread, and rocking adds its
    // variance. The heading term is left to Gauss-Newton: measured from the default start,
    // the seeds that walk also turn, and with it their scores fell behind standing still
    // (the quadruped of sinew_bench --only designs).
    screening_gait_.com_offset_free = true;
    screening_gait_.heading_weight = 0;
  }

  void evaluate(std::vector<Candidate>& cs, int& evaluations, int& failed) {
    sims_.run(static_cast<int>(cs.size()), [&](Simulator& sim, int i) { score(sim, cs[i]); });
    for (const Candidate& c : cs) {
      ++evaluations;
      if (!std::isfinite(c.score)) ++failed;
    }
  }

 private:
  void score(Simulator& sim, Candidate& c) const {
    c.objective = kInf;
    c.speed = 0;
    if (opt_.cancel && opt_.cancel->load()) return;
    try {
      const Eigen::MatrixXd u = param_.controls(c.z).topRows(steps_);
      sim.reset_warm_start();
      RolloutOptions ro;
      if (opt_.cancel) ro.on_step = [&](int, const StepReport&) { return !opt_.cancel->load(); };
      const Trajectory tr = rollout(sim, prob_.rest_state, prob_.rest_state, u, ro, prob_.gait.mode);
      if (!tr.ok()) return;
      const ObjectiveValue v = evaluate_objective(*prob_.model, tr, prob_.targets, prob_.gait);
      c.objective = v.total;
      c.terms = v.terms;
      c.score = std::isfinite(v.total) ? evaluate_objective(*prob_.model, tr, prob_.targets, screening_gait_).total : kInf;
      c.speed = speed_over_cycles(*prob_.model, tr, param_.timing(), 1, cycles_, &prob_.gait.target);
      c.speed_last = speed_over_cycles(*prob_.model, tr, param_.timing(), cycles_, cycles_, &prob_.gait.target);
    } catch (const std::exception&) {  // an allocation failure in one candidate is that candidate's failure
      c.objective = kInf;
    }
  }

  const OptimizationProblem& prob_;
  GaitSettings screening_gait_ = prob_.gait;
  const ControlParameterization& param_;
  const DiscoveryOptions& opt_;
  int steps_ = 0, cycles_ = 0;
  RolloutPool sims_;
};

// the structured seeds: raised-cosine waves over the cycle's keyframes with phase lags
std::vector<Candidate> structured_seeds(const ControlParameterization& param, const Eigen::VectorXd& z_default,
                                        std::mt19937& rng) {
  const int P = param.num_parameters(), K = param.timing().keyframes;
  const Eigen::VectorXd lo = param.lower_bounds(), hi = param.upper_bounds();
  // the independent motors, in order (a mirrored motor follows its partner)
  std::vector<int> motors;
  for (int p = 0; p < P; ++p)
    if (std::find(motors.begin(), motors.end(), param.parameter_motor(p)) == motors.end())
      motors.push_back(param.parameter_motor(p));
  const int M = static_cast<int>(motors.size());
  std::vector<Candidate> seeds;
  seeds.push_back({z_default.cwiseMax(lo).cwiseMin(hi), "default start", kInf, kInf, 0, 0, {}});
  struct Pattern {
    std::string name;
    std::vector<double> phase;  // per independent motor [rad]
  };
  std::vector<Pattern> patterns(4);
  std::uniform_real_distribution<double> turn(0, 2 * M_PI);
  for (int i = 0; i < M; ++i) {
    patterns[0].phase.push_back(2 * M_PI * i / M);
    patterns[1].phase.push_back(-2 * M_PI * i / M);
    patterns[2].phase.push_back(M_PI * (i % 2));
    patterns[3].phase.push_back(M_PI * (i % 2) + 0.5 * M_PI * (i / 2));
  }
  patterns[0].name = "travelling wave";
  patterns[1].name = "reverse travelling wave";
  patterns[2].name = "alternating antiphase";
  patterns[3].name = "antiphase pairs, quarter lag";
  // with few motors several patterns are the same phases (two motors: all four are
  // antiphase); a repeat is dropped and seeded random phases fill the six patterns
  auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    for (size_t i = 0; i < a.size(); ++i)
      if (std::abs(std::remainder(a[i] - b[i], 2 * M_PI)) > 1e-9) return false;
    return true;
  };
  std::vector<Pattern> distinct;
  for (const Pattern& p : patterns)
    if (std::none_of(distinct.begin(), distinct.end(), [&](const Pattern& q) { return same(p.phase, q.phase); }))
      distinct.push_back(p);
  for (int r = 1; static_cast<int>(distinct.size()) < 6 && r <= 6; ++r) {
    Pattern p;
    p.name = "random phases " + std::to_string(r);
    for (int i = 0; i < M; ++i) p.phase.push_back(turn(rng));
    distinct.push_back(p);
  }
  patterns = distinct;
  for (double amplitude : {1.0, 0.5})
    for (const Pattern& pat : patterns) {
      Eigen::VectorXd z(P);
      for (int p = 0; p < P; ++p) {
        const int i = static_cast<int>(std::find(motors.begin(), motors.end(), param.parameter_motor(p)) - motors.begin());
        const double base = std::max(lo[p], std::min(0.0, hi[p]));  // rest (no contraction) where the bounds allow
        const double s = 0.5 - 0.5 * std::cos(2 * M_PI * param.parameter_keyframe(p) / K + pat.phase[i]);
        z[p] = base + amplitude * (hi[p] - base) * s;
      }
      char name[96];
      std::snprintf(name, sizeof name, "seed: %s, amplitude %.0f%%", pat.name.c_str(), amplitude * 100);
      seeds.push_back({z.cwiseMax(lo).cwiseMin(hi), name, kInf, kInf, 0, 0, {}});
    }
  return seeds;
}

bool better(const Candidate& a, const Candidate& b) { return a.score < b.score; }

}  // namespace

Result<DiscoveryReport> discover_gait(const OptimizationProblem& prob, const ControlParameterization& param,
                                      const Eigen::VectorXd& z_default, const DiscoveryOptions& opt,
                                      const std::function<void(const DiscoveryProgress&)>& on_progress) {
  const auto t0 = Clock::now();
  const int n = param.num_parameters();
  if (n == 0) return Error::invalid("gait discovery: the robot has no motors to drive");
  const Eigen::VectorXd lo = param.lower_bounds(), hi = param.upper_bounds();
  const Eigen::VectorXd range = (hi - lo).cwiseMax(1e-12);
  std::mt19937 rng(opt.seed);
  Evaluator eval(prob, param, opt);
  DiscoveryReport rep;
  Candidate best;
  auto cancelled = [&] { return opt.cancel && opt.cancel->load(); };
  auto progress = [&](const char* stage, int generation) {
    if (!on_progress) return;
    DiscoveryProgress p;
    p.stage = stage;
    p.generation = generation;
    p.evaluations = rep.evaluations;
    p.failed = rep.failed;
    p.best_objective = best.objective;
    p.best_score = best.score;
    p.best_speed = best.speed;
    p.seconds = since(t0);
    on_progress(p);
  };

  // 1. structured seeds
  std::vector<Candidate> seeds = structured_seeds(param, z_default, rng);
  eval.evaluate(seeds, rep.evaluations, rep.failed);
  rep.default_objective = seeds[0].objective;
  rep.default_score = seeds[0].score;
  for (const Candidate& c : seeds) rep.seeds.push_back({c.origin, c.score, c.objective, c.speed, c.speed_last, c.terms});
  for (const Candidate& c : seeds)
    if (better(c, best)) best = c;
  progress("seeds", 0);

  // 2. CMA-ES on y = (z - lo) / range in [0, 1]^n, from the best seed
  const int lambda = opt.population > 0 ? opt.population : 4 + static_cast<int>(std::floor(3 * std::log(n)));
  const int mu = lambda / 2;
  Eigen::VectorXd w(mu);
  for (int i = 0; i < mu; ++i) w[i] = std::log(mu + 0.5) - std::log(i + 1.0);
  w /= w.sum();
  const double mu_eff = 1.0 / w.squaredNorm();
  const double c_sigma = (mu_eff + 2) / (n + mu_eff + 5);
  const double d_sigma = 1 + 2 * std::max(0.0, std::sqrt((mu_eff - 1) / (n + 1)) - 1) + c_sigma;
  const double c_c = (4 + mu_eff / n) / (n + 4 + 2 * mu_eff / n);
  const double c_1 = 2 / ((n + 1.3) * (n + 1.3) + mu_eff);
  const double c_mu = std::min(1 - c_1, 2 * (mu_eff - 2 + 1 / mu_eff) / ((n + 2) * (n + 2) + mu_eff));
  const double chi_n = std::sqrt(n) * (1 - 1.0 / (4 * n) + 1.0 / (21.0 * n * n));
  Eigen::VectorXd mean = std::isfinite(best.score) ? Eigen::VectorXd(((best.z - lo).array() / range.array()).matrix())
                                                       : Eigen::VectorXd::Constant(n, 0.3);
  double sigma = 0.2;
  Eigen::MatrixXd C = Eigen::MatrixXd::Identity(n, n), B = C;
  Eigen::VectorXd D = Eigen::VectorXd::Ones(n), p_sigma = Eigen::VectorXd::Zero(n), p_c = p_sigma;
  std::normal_distribution<double> gauss;
  int stagnant = 0;  // generations without a better candidate
  for (int gen = 1; gen <= opt.generations && !cancelled(); ++gen) {
    std::vector<Candidate> pop(lambda);
    std::vector<Eigen::VectorXd> ys(lambda);
    for (int k = 0; k < lambda; ++k) {
      Eigen::VectorXd s(n);
      for (int i = 0; i < n; ++i) s[i] = gauss(rng);
      // sampled in the unit box; a sample outside is evaluated (and learnt from) at its projection
      const Eigen::VectorXd y = (mean + sigma * (B * D.asDiagonal() * s)).cwiseMax(0.0).cwiseMin(1.0);
      ys[k] = (y - mean) / sigma;
      pop[k].z = lo + (y.array() * range.array()).matrix();
      pop[k].origin = "cma-es generation " + std::to_string(gen);
    }
    eval.evaluate(pop, rep.evaluations, rep.failed);
    if (cancelled()) break;
    rep.generations = gen;
    std::vector<int> order(lambda);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return better(pop[a], pop[b]); });
    if (better(pop[order[0]], best)) {
      best = pop[order[0]];
      stagnant = 0;
    } else if (++stagnant >= opt.patience) {  // Gauss-Newton takes it from here
      progress("cma-es", gen);
      break;
    }
    if (!std::isfinite(pop[order[mu - 1]].score)) {  // too few candidates simulate: search closer
      sigma *= 0.5;
      progress("cma-es", gen);
      continue;
    }
    Eigen::VectorXd step = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < mu; ++i) step += w[i] * ys[order[i]];
    mean += sigma * step;
    // C^{-1/2} step = B D^{-1} B^T step
    const Eigen::VectorXd whitened = B * (B.transpose() * step).cwiseQuotient(D);
    p_sigma = (1 - c_sigma) * p_sigma + std::sqrt(c_sigma * (2 - c_sigma) * mu_eff) * whitened;
    const double h_sigma =
        p_sigma.norm() / std::sqrt(1 - std::pow(1 - c_sigma, 2.0 * gen)) < (1.4 + 2.0 / (n + 1)) * chi_n ? 1 : 0;
    p_c = (1 - c_c) * p_c + h_sigma * std::sqrt(c_c * (2 - c_c) * mu_eff) * step;
    Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < mu; ++i) rank_mu += w[i] * ys[order[i]] * ys[order[i]].transpose();
    C = (1 - c_1 - c_mu) * C + c_1 * (p_c * p_c.transpose() + (1 - h_sigma) * c_c * (2 - c_c) * C) + c_mu * rank_mu;
    sigma *= std::exp((c_sigma / d_sigma) * (p_sigma.norm() / chi_n - 1));
    sigma = std::min(sigma, 0.5);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (C + C.transpose()));
    B = eig.eigenvectors();
    D = eig.eigenvalues().cwiseMax(1e-20).cwiseSqrt();
    progress("cma-es", gen);
  }
  rep.cancelled = cancelled();
  rep.seconds = since(t0);
  if (!std::isfinite(best.score)) {
    if (rep.cancelled) return Error{ErrorCode::kCancelled, "gait discovery cancelled before any candidate simulated"};
    return Error::solver("gait discovery: none of " + std::to_string(rep.evaluations) +
                         " candidate controls simulated; check the material, the cable stiffness and the motors' bounds");
  }
  rep.z = best.z;
  rep.best_origin = best.origin;
  rep.objective = best.objective;
  rep.score = best.score;
  rep.speed = best.speed;
  return rep;
}

}  // namespace sinew
