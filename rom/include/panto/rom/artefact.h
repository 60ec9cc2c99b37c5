// The reduced models on disk: each model written under a group of an HDF5 file (core's writer,
// atomic) and read back bit for bit. Complex arrays are stored as their real and imaginary
// parts; matrices column-major with their sizes.
#pragma once

#include <string>

#include "panto/core/io.h"
#include "panto/rom/dmd.h"
#include "panto/rom/pod.h"

namespace panto::rom {

// A real matrix (its sizes and its values, column-major) under `name`; a complex one as its real
// and imaginary parts. Read throws panto::Error naming the file and the dataset.
void WriteMatrix(Hdf5Writer& h5, const std::string& name, const Eigen::MatrixXd& m);
Eigen::MatrixXd ReadMatrix(const Hdf5Reader& h5, const std::string& name);
void WriteComplex(Hdf5Writer& h5, const std::string& name, const Eigen::MatrixXcd& m);
Eigen::MatrixXcd ReadComplex(const Hdf5Reader& h5, const std::string& name);

void WriteDmd(Hdf5Writer& h5, const std::string& group, const DmdModel& model);
// Throws panto::Error naming the file and the dataset for a missing or inconsistent one.
DmdModel ReadDmd(const Hdf5Reader& h5, const std::string& group);

void WritePod(Hdf5Writer& h5, const std::string& group, const Pod& pod);
Pod ReadPod(const Hdf5Reader& h5, const std::string& group);

}  // namespace panto::rom
