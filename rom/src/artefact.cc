#include "panto/rom/artefact.h"

#include <vector>

#include "panto/core/error.h"

namespace panto::rom {

void WriteMatrix(Hdf5Writer& h5, const std::string& name, const Eigen::MatrixXd& m) {
  h5.WriteScalar(name + "/rows", static_cast<double>(m.rows()));
  h5.WriteScalar(name + "/cols", static_cast<double>(m.cols()));
  h5.WriteVector(name + "/values", {m.data(), m.data() + m.size()});
}

Eigen::MatrixXd ReadMatrix(const Hdf5Reader& h5, const std::string& name) {
  const auto rows = static_cast<Eigen::Index>(h5.Scalar(name + "/rows"));
  const auto cols = static_cast<Eigen::Index>(h5.Scalar(name + "/cols"));
  const std::vector<double> v = h5.Vector(name + "/values");
  PANTO_CHECK(static_cast<Eigen::Index>(v.size()) == rows * cols, h5.path(), ": ", name, " holds ",
              v.size(), " values, not ", rows, " x ", cols);
  return Eigen::Map<const Eigen::MatrixXd>(v.data(), rows, cols);
}

void WriteComplex(Hdf5Writer& h5, const std::string& name, const Eigen::MatrixXcd& m) {
  WriteMatrix(h5, name + "/real", m.real());
  WriteMatrix(h5, name + "/imag", m.imag());
}

Eigen::MatrixXcd ReadComplex(const Hdf5Reader& h5, const std::string& name) {
  const Eigen::MatrixXd re = ReadMatrix(h5, name + "/real"), im = ReadMatrix(h5, name + "/imag");
  PANTO_CHECK(re.rows() == im.rows() && re.cols() == im.cols(), h5.path(), ": ", name,
              ": real and imaginary parts of different sizes");
  Eigen::MatrixXcd m(re.rows(), re.cols());
  m.real() = re;
  m.imag() = im;
  return m;
}

void WriteDmd(Hdf5Writer& h5, const std::string& g, const DmdModel& model) {
  h5.WriteString(g + "/kind", "dmd");
  h5.WriteScalar(g + "/t0_s", model.t0_s);
  WriteComplex(h5, g + "/eigenvalues", model.eigenvalues);
  WriteComplex(h5, g + "/modes", model.modes);
  WriteComplex(h5, g + "/amplitudes", model.amplitudes);
}

DmdModel ReadDmd(const Hdf5Reader& h5, const std::string& g) {
  const std::string kind = h5.String(g + "/kind");
  PANTO_CHECK(kind == "dmd", h5.path(), ": ", g, " holds a ", kind, " model, not a DMD");
  DmdModel m;
  m.t0_s = h5.Scalar(g + "/t0_s");
  m.eigenvalues = ReadComplex(h5, g + "/eigenvalues");
  m.modes = ReadComplex(h5, g + "/modes");
  m.amplitudes = ReadComplex(h5, g + "/amplitudes");
  PANTO_CHECK(m.modes.cols() == m.eigenvalues.size() && m.amplitudes.size() == m.eigenvalues.size(),
              h5.path(), ": ", g, ": ", m.eigenvalues.size(), " eigenvalues, ", m.modes.cols(),
              " modes and ", m.amplitudes.size(), " amplitudes");
  return m;
}

void WritePod(Hdf5Writer& h5, const std::string& g, const Pod& pod) {
  h5.WriteString(g + "/kind", "pod");
  h5.WriteVector(g + "/mean", {pod.mean.data(), pod.mean.data() + pod.mean.size()});
  WriteMatrix(h5, g + "/modes", pod.modes);
  h5.WriteVector(g + "/singular_values", {pod.singular_values.data(),
                                          pod.singular_values.data() + pod.singular_values.size()});
  h5.WriteVector(
      g + "/energy_fractions",
      {pod.energy_fractions.data(), pod.energy_fractions.data() + pod.energy_fractions.size()});
  WriteMatrix(h5, g + "/coefficients", pod.coefficients);
  h5.WriteVector(g + "/weights", {pod.weights.data(), pod.weights.data() + pod.weights.size()});
}

Pod ReadPod(const Hdf5Reader& h5, const std::string& g) {
  const std::string kind = h5.String(g + "/kind");
  PANTO_CHECK(kind == "pod", h5.path(), ": ", g, " holds a ", kind, " model, not a POD");
  auto vector = [&](const std::string& name) {
    const std::vector<double> v = h5.Vector(g + "/" + name);
    return Eigen::VectorXd(
        Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  };
  Pod pod;
  pod.mean = vector("mean");
  pod.modes = ReadMatrix(h5, g + "/modes");
  pod.singular_values = vector("singular_values");
  pod.energy_fractions = vector("energy_fractions");
  pod.coefficients = ReadMatrix(h5, g + "/coefficients");
  pod.weights = vector("weights");
  PANTO_CHECK(pod.modes.rows() == pod.mean.size() && pod.coefficients.rows() == pod.modes.cols(),
              h5.path(), ": ", g, ": the POD's arrays do not fit together");
  return pod;
}

}  // namespace panto::rom
