#include "opt/lbfgs.hpp"

#include <algorithm>

namespace sinew {

bool LbfgsMemory::add(const Eigen::VectorXd& s, const Eigen::VectorXd& y) {
  if (!(s.dot(y) > 1e-12 * s.norm() * y.norm())) return false;
  s_.push_back(s);
  y_.push_back(y);
  if (s_.size() > capacity_) {
    s_.erase(s_.begin());
    y_.erase(y_.begin());
  }
  return true;
}

void LbfgsMemory::clear() {
  s_.clear();
  y_.clear();
}

Eigen::VectorXd LbfgsMemory::direction(const Eigen::VectorXd& pg) const {
  Eigen::VectorXd q = pg;
  std::vector<double> alphas(s_.size());
  for (int i = static_cast<int>(s_.size()) - 1; i >= 0; --i) {
    alphas[i] = s_[i].dot(q) / y_[i].dot(s_[i]);
    q -= alphas[i] * y_[i];
  }
  const double gamma = s_.empty() ? 1e-3 / std::max(pg.cwiseAbs().maxCoeff(), 1e-300)
                                  : s_.back().dot(y_.back()) / y_.back().squaredNorm();
  q *= gamma;
  for (std::size_t i = 0; i < s_.size(); ++i) {
    const double beta = y_[i].dot(q) / y_[i].dot(s_[i]);
    q += (alphas[i] - beta) * s_[i];
  }
  Eigen::VectorXd dir = -q;
  for (Eigen::Index p = 0; p < pg.size(); ++p)
    if (pg[p] == 0) dir[p] = 0;
  if (dir.dot(pg) >= 0) dir = -gamma * pg;  // not a descent direction: fall back to the gradient
  return dir;
}

}  // namespace sinew
