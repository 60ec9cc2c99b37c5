// Flow fields on disk: VTK .vtu files that open in ParaView (with a .pvd time series), and the
// conservative variables with the mesh in HDF5.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "panto/flow/flow_solver.h"

namespace panto {
class Hdf5Writer;
class Hdf5Reader;
}  // namespace panto

namespace panto::flow {

// Cell data: density, velocity, pressure, temperature, Mach number, vorticity. Atomic.
void WriteVtu(const std::string& path, const FlowSolver& solver);

// A ParaView collection of (time, file name relative to the .pvd) pairs. Atomic.
void WritePvd(const std::string& path, const std::vector<std::pair<double, std::string>>& files);

// /mesh/nodes (n x 2, m), /mesh/cells (cells x 4 node indices, -1 pads triangles),
// /fields/conservative (cells x 4: rho, rho u, rho v, rho E in SI units), attributes time_s,
// gamma and gas_constant_j_per_kg_k on /fields. Atomic.
void WriteFieldsHdf5(const std::string& path, const FlowSolver& solver);

// A solver checkpoint in the HDF5 group `g` (u, u_n, u_nm1, time_s, dt_previous_s, steps_taken,
// moving, nodes, swept_previous, area_n, area_nm1, incoming, and nu_tilde* for a turbulent
// flow): what the coupled flow's and a flow run's checkpoint files hold of the flow.
void WriteFlowCheckpoint(Hdf5Writer& h5, const std::string& g, const FlowSolver::Checkpoint& f);
// Reads it back; FlowSolver::Restore checks it against the solver's mesh.
FlowSolver::Checkpoint ReadFlowCheckpoint(const Hdf5Reader& h5, const std::string& g);

}  // namespace panto::flow
