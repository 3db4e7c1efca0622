#pragma once
#include <stdexcept>
// Sparse Cholesky through CHOLMOD on a fixed BlockPattern: the symbolic
// analysis (fill-reducing ordering, supernodes) runs once in the constructor;
// each factorize() only refills the numeric values.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "model/block_pattern.hpp"

namespace sinew {

// testing: make the n-th CHOLMOD solve from now (n >= 1) fail as an allocation failure
// would, once; 0 disarms. Failures throw CholmodError, which every worker thread catches
// and reports as an error (nothing of the design is lost).
void inject_cholmod_failure_for_testing(int nth_solve);

struct CholmodError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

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
