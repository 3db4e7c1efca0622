#pragma once
// Sparse Cholesky through CHOLMOD on a fixed BlockPattern: the symbolic
// analysis (fill-reducing ordering, supernodes) runs once in the constructor;
// each factorize() only refills the numeric values.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "model/block_pattern.hpp"

namespace sinew {

class SparseCholesky {
 public:
  explicit SparseCholesky(const BlockPattern& pattern);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // factorizes A, with pinned degrees of freedom (flags, 3N or empty) replaced
  // by identity rows and columns. Returns false if A is not positive definite.
  bool factorize(const BlockMatrix& A, const std::vector<char>& pinned);
  bool factorized() const { return factorized_; }

  // solves A X = B for one or many right-hand sides (3N by k)
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;

  int dimension() const { return n_; }
  long factor_nonzeros() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int n_ = 0;
  bool factorized_ = false;
};

}  // namespace sinew
