#include "panto/flow/block_sparse_lu.h"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "panto/core/error.h"

namespace panto::flow {

struct BlockSparseLu::Impl {
  Eigen::SparseMatrix<double> matrix;
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  mutable Eigen::VectorXd work;
};

BlockSparseLu::BlockSparseLu(const Mesh& mesh, int block)
    : impl_(std::make_unique<Impl>()), block_(block) {
  PANTO_ASSERT(block >= 1);
  const int nc = mesh.num_cells(), b = block;
  const size_t bb = static_cast<size_t>(b) * b;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(bb * static_cast<size_t>(nc + mesh.num_cell_face_slots()));
  auto add_block = [&](int row_cell, int column_cell) {
    for (int i = 0; i < b; ++i)
      for (int j = 0; j < b; ++j) entries.emplace_back(b * row_cell + i, b * column_cell + j, 1.0);
  };
  for (int c = 0; c < nc; ++c) {
    add_block(c, c);
    const int* faces = mesh.cell_faces_begin(c);
    for (int k = 0; k < mesh.cell_face_count(c); ++k) {
      const Face& f = mesh.face(faces[k]);
      if (!f.boundary()) add_block(c, f.left == c ? f.right : f.left);
    }
  }
  Eigen::SparseMatrix<double>& a = impl_->matrix;
  a.resize(b * nc, b * nc);
  a.setFromTriplets(entries.begin(), entries.end());
  a.makeCompressed();
  values_ = a.valuePtr();
  auto offset = [&](int row, int column) {
    return static_cast<int>(&a.coeffRef(row, column) - values_);
  };
  diagonal_.resize(bb * static_cast<size_t>(nc));
  off_diagonal_.assign(bb * static_cast<size_t>(mesh.num_cell_face_slots()), -1);
  for (int c = 0; c < nc; ++c) {
    for (int i = 0; i < b; ++i)
      for (int j = 0; j < b; ++j) diagonal_[Index(c, i, j)] = offset(b * c + i, b * c + j);
    const int* faces = mesh.cell_faces_begin(c);
    const int slot = mesh.cell_face_slot(c);
    for (int k = 0; k < mesh.cell_face_count(c); ++k) {
      const Face& f = mesh.face(faces[k]);
      if (f.boundary()) continue;
      const int other = f.left == c ? f.right : f.left;
      for (int i = 0; i < b; ++i)
        for (int j = 0; j < b; ++j)
          off_diagonal_[Index(slot + k, i, j)] = offset(b * c + i, b * other + j);
    }
  }
  std::fill(values_, values_ + a.nonZeros(), 0.0);
  impl_->lu.analyzePattern(a);
  impl_->work.resize(b * nc);
}

BlockSparseLu::~BlockSparseLu() = default;

bool BlockSparseLu::Factorize() {
  impl_->lu.factorize(impl_->matrix);
  return impl_->lu.info() == Eigen::Success;
}

void BlockSparseLu::Solve(const double* rhs, double* x) const {
  const Eigen::Index n = impl_->matrix.rows();
  impl_->work = Eigen::Map<const Eigen::VectorXd>(rhs, n);
  Eigen::Map<Eigen::VectorXd>(x, n) = impl_->lu.solve(impl_->work);
}

}  // namespace panto::flow
