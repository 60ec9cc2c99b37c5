// Flow fields on disk: VTK .vtu files that open in ParaView (with a .pvd time series), and the
// conservative variables with the mesh in HDF5.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "panto/flow/flow_solver.h"

namespace panto::flow {

// Cell data: density, velocity, pressure, temperature, Mach number, vorticity. Atomic.
void WriteVtu(const std::string& path, const FlowSolver& solver);

// A ParaView collection of (time, file name relative to the .pvd) pairs. Atomic.
void WritePvd(const std::string& path, const std::vector<std::pair<double, std::string>>& files);

// /mesh/nodes (n x 2, m), /mesh/cells (cells x 4 node indices, -1 pads triangles),
// /fields/conservative (cells x 4: rho, rho u, rho v, rho E in SI units), attributes time_s,
// gamma and gas_constant_j_per_kg_k on /fields. Atomic.
void WriteFieldsHdf5(const std::string& path, const FlowSolver& solver);

}  // namespace panto::flow
