// Checkpoint helpers of the coupling folder (private): Eigen vectors and lists of them as named
// HDF5 datasets.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "panto/core/error.h"
#include "panto/core/io.h"

namespace panto::state_io {

inline std::vector<double> ToVector(const Eigen::VectorXd& v) {
  return {v.data(), v.data() + v.size()};
}
inline Eigen::VectorXd ToEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// A list of equally long vectors: `name`/count and `name`/values (all of them, one after
// another).
inline void WriteColumns(Hdf5Writer& h5, const std::string& name,
                         const std::vector<Eigen::VectorXd>& cols) {
  std::vector<double> flat;
  for (const auto& c : cols) flat.insert(flat.end(), c.data(), c.data() + c.size());
  h5.WriteScalar(name + "/count", static_cast<double>(cols.size()));
  h5.WriteVector(name + "/values", flat);
}

inline std::vector<Eigen::VectorXd> ReadColumns(const Hdf5Reader& h5, const std::string& name) {
  const size_t count = static_cast<size_t>(h5.Scalar(name + "/count"));
  const std::vector<double> flat = h5.Vector(name + "/values");
  std::vector<Eigen::VectorXd> cols;
  if (count == 0) return cols;
  PANTO_CHECK(flat.size() % count == 0, h5.path(), ": ", name, " holds ", flat.size(),
              " values, not a multiple of its ", count, " columns");
  const size_t n = flat.size() / count;
  for (size_t i = 0; i < count; ++i)
    cols.push_back(
        Eigen::Map<const Eigen::VectorXd>(flat.data() + i * n, static_cast<Eigen::Index>(n)));
  return cols;
}

}  // namespace panto::state_io
