// A cell-centred implicit operator assembled in blocks and factorised exactly (UMFPACK's
// sparse LU): a B x B block per cell and one per side of each interior face, in the pattern of
// the mesh's cell-face slots. LU-SGS inverts the same operator approximately, one sweep at a
// time, which on cells thousands of times longer than they are high (wall layers at y+ ~ 1)
// converges too slowly to be of use; the exact inverse does not care how stretched they are.
#pragma once

#include <memory>
#include <vector>

#include "panto/flow/mesh.h"

namespace panto::flow {

class BlockSparseLu {
 public:
  // The pattern for `mesh` with blocks of `block` unknowns per cell (unknown b of cell c is
  // row block * c + b). The mesh's connectivity must stay as it is; its geometry may move.
  BlockSparseLu(const Mesh& mesh, int block);
  ~BlockSparseLu();
  BlockSparseLu(const BlockSparseLu&) = delete;
  BlockSparseLu& operator=(const BlockSparseLu&) = delete;

  int block() const { return block_; }
  // Entry (i, j) of cell c's diagonal block, and of the block that couples cell c to the
  // neighbour across its cell-face slot `slot` (Mesh::cell_face_slot; interior faces only).
  double& Diagonal(int c, int i, int j) { return values_[diagonal_[Index(c, i, j)]]; }
  double& OffDiagonal(int slot, int i, int j) { return values_[off_diagonal_[Index(slot, i, j)]]; }
  // Factorises the values set since; false (and the values kept) if the matrix is singular.
  bool Factorize();
  // x = A^-1 rhs, both of block * cells entries (x may alias rhs).
  void Solve(const double* rhs, double* x) const;

 private:
  size_t Index(int k, int i, int j) const {
    return (static_cast<size_t>(k) * block_ + i) * block_ + j;
  }
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int block_;
  double* values_ = nullptr;       // the compressed matrix's values
  std::vector<int> diagonal_;      // per cell, row-major block: index into values_
  std::vector<int> off_diagonal_;  // per cell-face slot, the same (-1 for boundary faces)
};

}  // namespace panto::flow
