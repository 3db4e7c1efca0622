#pragma once
// L-BFGS memory and direction (Nocedal and Wright, Algorithm 7.4: the two-loop recursion),
// as the optimizer uses it after Gauss-Newton hands over and for --method lbfgs.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace sinew {

class LbfgsMemory {
 public:
  explicit LbfgsMemory(std::size_t capacity = 8) : capacity_(capacity) {}

  // keeps the curvature pair (s = z_new - z_old, y = grad_new - grad_old) when s.y > 0
  // (relative to |s||y|); the oldest pair goes once there are more than the capacity.
  // Returns whether the pair was kept.
  bool add(const Eigen::VectorXd& s, const Eigen::VectorXd& y);
  void clear();
  bool empty() const { return s_.empty(); }
  std::size_t size() const { return s_.size(); }

  // the descent direction -H pg for the projected gradient pg. Parameters with pg = 0 (held at a
  // bound) do not move. Empty memory: the gradient scaled so that no parameter moves more than
  // 1e-3 (1 mm of contraction). Every kept pair has s.y > 0, so the model is positive definite
  // and the direction descends; should round-off break that (pg.d >= 0), the scaled gradient.
  Eigen::VectorXd direction(const Eigen::VectorXd& pg) const;

 private:
  std::size_t capacity_;
  std::vector<Eigen::VectorXd> s_, y_;
};

}  // namespace sinew
