#pragma once
// Fixed sparsity for symmetric matrices made of 3x3 node blocks.
// Only blocks (i, j) with i <= j are stored ("upper"); the pattern is built
// once per model from the tets and cable cliques, so every Newton iteration
// and every time step fills the same slots and CHOLMOD's symbolic analysis
// is done once.
#include <array>
#include <vector>

#include <Eigen/Core>

namespace sinew {

class BlockPattern {
 public:
  // node_cliques: each entry is a set of nodes that are all coupled (a tet, a cable)
  BlockPattern(int num_nodes, const std::vector<std::vector<int>>& node_cliques);

  int num_nodes() const { return num_nodes_; }
  int num_blocks() const { return static_cast<int>(block_row_.size()); }

  // slot of block (i, j) with i <= j, or -1 if not in the pattern
  int find(int i, int j) const;

  // column-wise layout: blocks of column j are col_start_[j] .. col_start_[j+1]-1, rows ascending
  const std::vector<int>& col_start() const { return col_start_; }
  const std::vector<int>& block_row() const { return block_row_; }

  // CSC of the upper triangle of the 3N x 3N matrix (what CHOLMOD's stype=1 reads)
  const std::vector<int>& csc_col_ptr() const { return csc_col_ptr_; }
  const std::vector<int>& csc_row_idx() const { return csc_row_idx_; }
  // for each CSC entry, where its value lives: block slot * 9 + (column-major index in block)
  const std::vector<int>& csc_source() const { return csc_source_; }

 private:
  int num_nodes_;
  std::vector<int> col_start_, block_row_;
  std::vector<int> csc_col_ptr_, csc_row_idx_, csc_source_;
};

// values on a BlockPattern: 9 doubles per block, column-major 3x3
class BlockMatrix {
 public:
  explicit BlockMatrix(const BlockPattern* pattern) : pattern_(pattern), values_(9 * pattern->num_blocks(), 0.0) {}

  void set_zero() { std::fill(values_.begin(), values_.end(), 0.0); }
  const BlockPattern& pattern() const { return *pattern_; }

  // adds the 3x3 block coupling node i (rows) and node j (columns); for i > j the
  // transpose is added to (j, i). Adding (i, j) and (j, i) of a symmetric element
  // matrix therefore counts the off-diagonal coupling twice: callers add each
  // unordered pair once, except the diagonal which they add once too.
  void add(int i, int j, const Eigen::Matrix3d& block);
  // the same, when the slot is already known (hot loops)
  void add_at_slot(int slot, bool transpose, const Eigen::Matrix3d& block);

  Eigen::Map<Eigen::Matrix3d> block(int slot) { return Eigen::Map<Eigen::Matrix3d>(&values_[9 * slot]); }
  Eigen::Map<const Eigen::Matrix3d> block(int slot) const {
    return Eigen::Map<const Eigen::Matrix3d>(&values_[9 * slot]);
  }

  // y = A x for the full symmetric matrix
  Eigen::VectorXd multiply(const Eigen::VectorXd& x) const;
  // dense copy of the full symmetric matrix (tests, small problems only)
  Eigen::MatrixXd to_dense() const;

  const std::vector<double>& values() const { return values_; }
  std::vector<double>& values() { return values_; }

 private:
  const BlockPattern* pattern_;
  std::vector<double> values_;
};

// node-local 3x3 blocks (one per node): the couplings of a step to previous
// states (inertia, friction) are all of this shape
using NodeBlocks = std::vector<Eigen::Matrix3d>;

}  // namespace sinew
