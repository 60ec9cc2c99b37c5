#include "panto/coupling/acceleration.h"

#include "panto/core/error.h"
#include "panto/core/io.h"
#include "state_io.h"

namespace panto {

const EnumNames<AccelerationKind>& AccelerationNames() {
  static const EnumNames<AccelerationKind> names = {{AccelerationKind::kConstant, "constant"},
                                                    {AccelerationKind::kAitken, "aitken"},
                                                    {AccelerationKind::kIqnIls, "iqn_ils"}};
  return names;
}

bool AccelerationOptions::IsValid(std::string* error) const {
  if (!(relaxation > 0.0 && relaxation <= 1.0)) {
    *error = "coupling.relaxation = " + FormatReal(relaxation) + ": must be in (0, 1]";
    return false;
  }
  if (reuse_windows < 0) {
    *error = "coupling.reuse_windows = " + std::to_string(reuse_windows) + ": must be >= 0";
    return false;
  }
  if (!(filter >= 0.0 && filter < 1.0)) {
    *error = "coupling.filter = " + FormatReal(filter) + ": must be in [0, 1)";
    return false;
  }
  return true;
}

void InterfaceAccelerator::BeginWindow() {
  s_.window_v.clear();
  s_.window_w.clear();
  s_.has_last = false;
  s_.iteration = 0;
  s_.omega = options_.relaxation;
}

void InterfaceAccelerator::EndWindow() {
  if (options_.kind != AccelerationKind::kIqnIls) return;
  if (options_.reuse_windows > 0 && !s_.window_v.empty()) {
    s_.old_v.push_front(s_.window_v);
    s_.old_w.push_front(s_.window_w);
  }
  while (static_cast<int>(s_.old_v.size()) > options_.reuse_windows) {
    s_.old_v.pop_back();
    s_.old_w.pop_back();
  }
  s_.window_v.clear();
  s_.window_w.clear();
}

Eigen::VectorXd InterfaceAccelerator::Next(const Eigen::VectorXd& x, const Eigen::VectorXd& h) {
  const Eigen::VectorXd r = h - x;
  Eigen::VectorXd next;
  switch (options_.kind) {
    case AccelerationKind::kConstant:
      next = x + options_.relaxation * r;
      break;
    case AccelerationKind::kAitken:
      if (s_.has_last) {
        const Eigen::VectorXd dr = r - s_.last_r;
        const double dd = dr.squaredNorm();
        // Two equal residuals carry no slope information: keep the factor.
        if (dd > 0.0) s_.omega = -s_.omega * s_.last_r.dot(dr) / dd;
      }
      next = x + s_.omega * r;
      break;
    case AccelerationKind::kIqnIls:
      next = NextIqnIls(x, h, r);
      break;
  }
  s_.last_r = r;
  s_.last_h = h;
  s_.has_last = true;
  ++s_.iteration;
  return next;
}

Eigen::VectorXd InterfaceAccelerator::NextIqnIls(const Eigen::VectorXd& x, const Eigen::VectorXd& h,
                                                 const Eigen::VectorXd& r) {
  if (s_.has_last) {
    s_.window_v.push_back(r - s_.last_r);
    s_.window_w.push_back(h - s_.last_h);
  }
  // Newest columns first, so the filter drops the older of two nearly dependent columns.
  std::vector<const Eigen::VectorXd*> v, w;
  for (size_t i = s_.window_v.size(); i-- > 0;) {
    v.push_back(&s_.window_v[i]);
    w.push_back(&s_.window_w[i]);
  }
  for (size_t k = 0; k < s_.old_v.size(); ++k)
    for (size_t i = s_.old_v[k].size(); i-- > 0;) {
      v.push_back(&s_.old_v[k][i]);
      w.push_back(&s_.old_w[k][i]);
    }
  // Modified Gram-Schmidt with the filter: Q R = V over the kept columns.
  const Eigen::Index n = r.size();
  const Eigen::Index max_cols = std::min<Eigen::Index>(static_cast<Eigen::Index>(v.size()), n);
  Eigen::MatrixXd q(n, max_cols), rr = Eigen::MatrixXd::Zero(max_cols, max_cols);
  std::vector<const Eigen::VectorXd*> kept_w;
  Eigen::Index m = 0;
  for (size_t j = 0; j < v.size() && m < max_cols; ++j) {
    Eigen::VectorXd col = *v[j];
    const double length = col.norm();
    if (length == 0.0) continue;
    Eigen::VectorXd coef(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      coef(i) = q.col(i).dot(col);
      col -= coef(i) * q.col(i);
    }
    const double rest = col.norm();
    if (rest <= options_.filter * length) continue;
    q.col(m) = col / rest;
    rr.block(0, m, m, 1) = coef;
    rr(m, m) = rest;
    kept_w.push_back(w[j]);
    ++m;
  }
  last_columns_ = static_cast<int>(m);
  if (m == 0) return x + options_.relaxation * r;
  // c = argmin |V c + r|: R c = -Q^T r.
  const Eigen::VectorXd rhs = -q.leftCols(m).transpose() * r;
  const Eigen::VectorXd c = rr.topLeftCorner(m, m).triangularView<Eigen::Upper>().solve(rhs);
  Eigen::VectorXd next = h;
  for (Eigen::Index i = 0; i < m; ++i) next += c(i) * *kept_w[i];
  return next;
}

void InterfaceAccelerator::Save(Hdf5Writer& h5, const std::string& g) const {
  using namespace state_io;
  WriteColumns(h5, g + "/window_v", s_.window_v);
  WriteColumns(h5, g + "/window_w", s_.window_w);
  h5.WriteScalar(g + "/old_windows", static_cast<double>(s_.old_v.size()));
  for (size_t i = 0; i < s_.old_v.size(); ++i) {
    WriteColumns(h5, g + "/old_v/" + std::to_string(i), s_.old_v[i]);
    WriteColumns(h5, g + "/old_w/" + std::to_string(i), s_.old_w[i]);
  }
  h5.WriteVector(g + "/last_r", ToVector(s_.last_r));
  h5.WriteVector(g + "/last_h", ToVector(s_.last_h));
  h5.WriteScalar(g + "/has_last", s_.has_last ? 1 : 0);
  h5.WriteScalar(g + "/omega", s_.omega);
  h5.WriteScalar(g + "/iteration", s_.iteration);
}

void InterfaceAccelerator::Restore(const Hdf5Reader& h5, const std::string& g) {
  using namespace state_io;
  State s;
  s.window_v = ReadColumns(h5, g + "/window_v");
  s.window_w = ReadColumns(h5, g + "/window_w");
  const int old = static_cast<int>(h5.Scalar(g + "/old_windows"));
  for (int i = 0; i < old; ++i) {
    s.old_v.push_back(ReadColumns(h5, g + "/old_v/" + std::to_string(i)));
    s.old_w.push_back(ReadColumns(h5, g + "/old_w/" + std::to_string(i)));
  }
  s.last_r = ToEigen(h5.Vector(g + "/last_r"));
  s.last_h = ToEigen(h5.Vector(g + "/last_h"));
  s.has_last = h5.Scalar(g + "/has_last") != 0;
  s.omega = h5.Scalar(g + "/omega");
  s.iteration = static_cast<int>(h5.Scalar(g + "/iteration"));
  s_ = std::move(s);
}

}  // namespace panto
