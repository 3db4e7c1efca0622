#pragma once
// Rollouts side by side: one Simulator per worker (each has its own factorization and
// warm start), the calling thread being worker 0. Item i of a batch always runs on worker
// i % T (T = min(workers, n)), so which simulator solved what is fixed by the batch, and a
// caller that resets each simulator's warm start before a rollout gets results that do not
// depend on the number of workers. The optimizer's trials and gait discovery's candidates
// share it.
#include <algorithm>
#include <atomic>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

#include "sim/simulator.hpp"

namespace sinew {

class RolloutPool {
 public:
  // `cancel`, if given, also ends the step a simulator is solving
  RolloutPool(std::shared_ptr<const Model> model, int workers, const std::atomic<bool>* cancel = nullptr) {
    for (int i = 0; i < std::max(1, workers); ++i) {
      sims_.push_back(std::make_unique<Simulator>(model));
      sims_.back()->options().cancel = cancel;
    }
  }
  int workers() const { return static_cast<int>(sims_.size()); }
  Simulator& simulator(int worker) { return *sims_[static_cast<size_t>(worker)]; }

  // job(simulator, i) for every i in [0, n); returns when all are done. A job must not
  // throw (catch what is one item's failure inside it).
  void run(int n, const std::function<void(Simulator&, int)>& job) {
    const int T = std::min(workers(), n);
    auto work = [&](int t) {
      for (int i = t; i < n; i += T) job(*sims_[static_cast<size_t>(t)], i);
    };
    std::vector<std::thread> threads;
    for (int t = 1; t < T; ++t) threads.emplace_back(work, t);
    if (T > 0) work(0);
    for (auto& th : threads) th.join();
  }

 private:
  std::vector<std::unique_ptr<Simulator>> sims_;
};

}  // namespace sinew
