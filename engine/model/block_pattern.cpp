#include "model/block_pattern.hpp"

#include <algorithm>
#include <cassert>

namespace sinew {

BlockPattern::BlockPattern(int num_nodes, const std::vector<std::vector<int>>& node_cliques)
    : num_nodes_(num_nodes) {
  // collect, per column j, the rows i <= j coupled to it (always including the diagonal)
  std::vector<std::vector<int>> rows(num_nodes);
  for (int j = 0; j < num_nodes; ++j) rows[j].push_back(j);
  for (const auto& clique : node_cliques) {
    for (int a : clique)
      for (int b : clique) {
        assert(a >= 0 && a < num_nodes && b >= 0 && b < num_nodes && "clique node out of range");
        if (a < b) rows[b].push_back(a);
      }
  }
  col_start_.assign(num_nodes + 1, 0);
  for (int j = 0; j < num_nodes; ++j) {
    auto& r = rows[j];
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    col_start_[j + 1] = col_start_[j] + static_cast<int>(r.size());
  }
  block_row_.reserve(col_start_.back());
  for (int j = 0; j < num_nodes; ++j) block_row_.insert(block_row_.end(), rows[j].begin(), rows[j].end());

  // scalar CSC of the upper triangle: column 3j+b holds rows 3i+a of blocks (i, j), i < j,
  // then rows 3j+0 .. 3j+b of the diagonal block
  csc_col_ptr_.assign(3 * num_nodes + 1, 0);
  for (int j = 0; j < num_nodes; ++j) {
    for (int b = 0; b < 3; ++b) {
      const int col = 3 * j + b;
      for (int s = col_start_[j]; s < col_start_[j + 1]; ++s) {
        const int i = block_row_[s];
        const int amax = (i == j) ? b : 2;
        for (int a = 0; a <= amax; ++a) {
          csc_row_idx_.push_back(3 * i + a);
          csc_source_.push_back(9 * s + 3 * b + a);
        }
      }
      csc_col_ptr_[col + 1] = static_cast<int>(csc_row_idx_.size());
    }
  }
}

int BlockPattern::find(int i, int j) const {
  if (i > j) std::swap(i, j);
  auto begin = block_row_.begin() + col_start_[j];
  auto end = block_row_.begin() + col_start_[j + 1];
  auto it = std::lower_bound(begin, end, i);
  if (it == end || *it != i) return -1;
  return static_cast<int>(it - block_row_.begin());
}

void BlockMatrix::add(int i, int j, const Eigen::Matrix3d& block) {
  const int slot = pattern_->find(i, j);
  assert(slot >= 0 && "block not in the sparsity pattern");
  add_at_slot(slot, i > j, block);
}

void BlockMatrix::add_at_slot(int slot, bool transpose, const Eigen::Matrix3d& b) {
  double* v = &values_[9 * slot];
  if (!transpose) {
    for (int k = 0; k < 9; ++k) v[k] += b.data()[k];
  } else {
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) v[3 * c + r] += b(c, r);
  }
}

Eigen::VectorXd BlockMatrix::multiply(const Eigen::VectorXd& x) const {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(x.size());
  const auto& cs = pattern_->col_start();
  const auto& br = pattern_->block_row();
  for (int j = 0; j < pattern_->num_nodes(); ++j) {
    for (int s = cs[j]; s < cs[j + 1]; ++s) {
      const int i = br[s];
      auto B = block(s);
      y.segment<3>(3 * i) += B * x.segment<3>(3 * j);
      if (i != j) y.segment<3>(3 * j) += B.transpose() * x.segment<3>(3 * i);
    }
  }
  return y;
}

Eigen::MatrixXd BlockMatrix::to_dense() const {
  const int n = 3 * pattern_->num_nodes();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  const auto& cs = pattern_->col_start();
  const auto& br = pattern_->block_row();
  for (int j = 0; j < pattern_->num_nodes(); ++j) {
    for (int s = cs[j]; s < cs[j + 1]; ++s) {
      const int i = br[s];
      A.block<3, 3>(3 * i, 3 * j) += block(s);
      if (i != j) A.block<3, 3>(3 * j, 3 * i) += block(s).transpose();
    }
  }
  return A;
}

}  // namespace sinew
