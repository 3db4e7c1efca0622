#include "sim/cholesky.hpp"

#include <algorithm>
#include <atomic>

#include <cassert>
#include <cstring>
#include <stdexcept>

#include <cholmod.h>

namespace sinew {
namespace {
std::atomic<int> g_injected_failure{0};  // solves until an injected failure, 0: none
bool injected_failure_due() {
  int n = g_injected_failure.load(std::memory_order_relaxed);
  while (n > 0)
    if (g_injected_failure.compare_exchange_weak(n, n - 1)) return n == 1;
  return false;
}
}  // namespace

void inject_cholmod_failure_for_testing(int nth_solve) { g_injected_failure.store(std::max(0, nth_solve)); }


struct SparseCholesky::Impl {
  cholmod_common common;
  cholmod_sparse* A = nullptr;
  cholmod_factor* L = nullptr;
  const BlockPattern* pattern = nullptr;
};

SparseCholesky::SparseCholesky(const BlockPattern& pattern) : impl_(std::make_unique<Impl>()) {
  auto& c = impl_->common;
  cholmod_start(&c);
  c.print = 0;
  c.error_handler = nullptr;
  c.quick_return_if_not_posdef = 1;
  // always LL' (supernodal): CHOLMOD's simplicial LDL' "succeeds" on indefinite
  // matrices with negative pivots, which would hand Newton an ascent direction
  c.supernodal = CHOLMOD_SUPERNODAL;
  // the analysis runs once per mesh, so let it try AMD, METIS and nested dissection
  // and keep the ordering with the least fill
  c.nmethods = 3;  // a failed factorization is a signal, not work to finish
  impl_->pattern = &pattern;
  n_ = 3 * pattern.num_nodes();
  const auto& colp = pattern.csc_col_ptr();
  const auto& rowi = pattern.csc_row_idx();
  const size_t nnz = rowi.size();
  impl_->A = cholmod_allocate_sparse(n_, n_, nnz, /*sorted=*/1, /*packed=*/1, /*stype=*/1, CHOLMOD_REAL, &c);
  if (!impl_->A) throw CholmodError("CHOLMOD could not allocate the system matrix (out of memory?)");
  std::memcpy(impl_->A->p, colp.data(), sizeof(int) * colp.size());
  std::memcpy(impl_->A->i, rowi.data(), sizeof(int) * nnz);
  std::memset(impl_->A->x, 0, sizeof(double) * nnz);
  // symbolic analysis once per pattern: CHOLMOD tries AMD (and METIS where built) and keeps the best
  impl_->L = cholmod_analyze(impl_->A, &c);
  if (!impl_->L) throw CholmodError("CHOLMOD symbolic analysis failed");
}

SparseCholesky::~SparseCholesky() {
  auto& c = impl_->common;
  if (impl_->L) cholmod_free_factor(&impl_->L, &c);
  if (impl_->A) cholmod_free_sparse(&impl_->A, &c);
  cholmod_finish(&c);
}

bool SparseCholesky::factorize(const BlockMatrix& M, const std::vector<char>& pinned) {
  assert(&M.pattern() == impl_->pattern && "matrix on a different pattern than the analysis");
  const auto& src = impl_->pattern->csc_source();
  const auto& colp = impl_->pattern->csc_col_ptr();
  const auto& rowi = impl_->pattern->csc_row_idx();
  const double* v = M.values().data();
  double* x = static_cast<double*>(impl_->A->x);
  if (pinned.empty()) {
    for (size_t k = 0; k < src.size(); ++k) x[k] = v[src[k]];
  } else {
    for (int col = 0; col < n_; ++col)
      for (int k = colp[col]; k < colp[col + 1]; ++k) {
        const int row = rowi[k];
        if (pinned[row] || pinned[col]) x[k] = (row == col) ? 1.0 : 0.0;
        else x[k] = v[src[k]];
      }
  }
  auto& c = impl_->common;
  cholmod_factorize(impl_->A, impl_->L, &c);
  factorized_ = (c.status == CHOLMOD_OK) && (impl_->L->minor == static_cast<size_t>(n_));
  return factorized_;
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& B) const {
  assert(factorized_ && "solve before a successful factorization");
  assert(B.rows() == n_);
  auto& c = const_cast<cholmod_common&>(impl_->common);
  cholmod_dense b;
  b.nrow = n_;
  b.ncol = B.cols();
  b.nzmax = b.nrow * b.ncol;
  b.d = n_;
  b.x = const_cast<double*>(B.data());
  b.z = nullptr;
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  if (injected_failure_due()) throw CholmodError("CHOLMOD solve failed (out of memory?; injected for testing)");
  cholmod_dense* X = cholmod_solve(CHOLMOD_A, impl_->L, &b, &c);
  if (!X) throw CholmodError("CHOLMOD solve failed (out of memory?)");
  Eigen::MatrixXd out = Eigen::Map<Eigen::MatrixXd>(static_cast<double*>(X->x), n_, B.cols());
  cholmod_free_dense(&X, &c);
  return out;
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& b) const {
  Eigen::MatrixXd B = b;
  return solve(B).col(0);
}

long SparseCholesky::factor_nonzeros() const {
  const cholmod_factor* L = impl_->L;
  if (L->is_super) return static_cast<long>(L->xsize);
  return static_cast<long>(L->nzmax);
}

}  // namespace sinew
