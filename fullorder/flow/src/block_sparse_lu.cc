#include "panto/flow/block_sparse_lu.h"

#include <umfpack.h>
#include <Eigen/SparseCore>

#include "panto/core/error.h"

namespace panto::flow {

// UMFPACK rather than Eigen's SparseLU: on the wall-resolved panhead's mean-flow operator
// (41 160 unknowns) its solves take 7.7 ms against 13.8 and its factorisations 338 ms against
// 572, from fill no larger (docs/design_notes.md, "The direct solver"). The symbolic analysis
// (the ordering, AMD on the pattern plus its transpose) is made once for the pattern; every
// factorisation pivots afresh.
struct BlockSparseLu::Impl {
  Eigen::SparseMatrix<double> matrix;  // compressed columns, as UMFPACK reads them
  void* symbolic = nullptr;
  void* numeric = nullptr;
  double control[UMFPACK_CONTROL];
  mutable double info[UMFPACK_INFO];
  mutable Eigen::VectorXd rhs;        // the right-hand side, when x aliases it
  mutable std::vector<int> int_work;  // umfpack_di_wsolve's workspace, so a solve allocates none
  mutable std::vector<double> work;

  ~Impl() {
    if (numeric) umfpack_di_free_numeric(&numeric);
    if (symbolic) umfpack_di_free_symbolic(&symbolic);
  }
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
  Impl& m = *impl_;
  umfpack_di_defaults(m.control);
  // GMRES and the inner iterations correct what a solve leaves; iterative refinement would
  // cost two more products with the matrix per solve for nothing they need.
  m.control[UMFPACK_IRSTEP] = 0;
  const int n = b * nc;
  const int status = umfpack_di_symbolic(n, n, a.outerIndexPtr(), a.innerIndexPtr(), values_,
                                         &m.symbolic, m.control, m.info);
  PANTO_CHECK(status == UMFPACK_OK, "flow: UMFPACK could not analyse the implicit operator's ",
              "pattern (", n, " unknowns): status ", status);
  m.rhs.resize(n);
  m.int_work.resize(n);
  m.work.resize(5 * static_cast<size_t>(n));
}

BlockSparseLu::~BlockSparseLu() = default;

bool BlockSparseLu::Factorize() {
  Impl& m = *impl_;
  if (m.numeric) umfpack_di_free_numeric(&m.numeric);
  const Eigen::SparseMatrix<double>& a = m.matrix;
  const int status = umfpack_di_numeric(a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(),
                                        m.symbolic, &m.numeric, m.control, m.info);
  if (status == UMFPACK_WARNING_singular_matrix) {
    umfpack_di_free_numeric(&m.numeric);
    return false;
  }
  PANTO_CHECK(status == UMFPACK_OK, "flow: UMFPACK could not factorise the implicit operator (",
              a.rows(), " unknowns): status ", status,
              status == UMFPACK_ERROR_out_of_memory ? " (out of memory)" : "");
  return true;
}

void BlockSparseLu::Solve(const double* rhs, double* x) const {
  Impl& m = *impl_;
  PANTO_ASSERT(m.numeric != nullptr);
  const Eigen::SparseMatrix<double>& a = m.matrix;
  const double* b = rhs;
  if (rhs == x) {
    m.rhs = Eigen::Map<const Eigen::VectorXd>(rhs, a.rows());
    b = m.rhs.data();
  }
  umfpack_di_wsolve(UMFPACK_A, a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), x, b, m.numeric,
                    m.control, m.info, m.int_work.data(), m.work.data());
}

}  // namespace panto::flow
