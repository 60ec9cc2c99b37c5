// POD of the flow fields a run stored in snapshots.h5 (/fields, with coupling.fields_every > 0):
// each stored field (rho, rho u, rho v, rho E per cell) is one snapshot, the inner product is
// weighted by the cells' areas, and the modes are written for ParaView (`panto rom pod`).
#pragma once

#include <string>

#include "panto/core/snapshots.h"
#include "panto/rom/pod.h"

namespace panto::rom {

// The cells' areas of the set's mesh (shoelace; quadrilaterals and triangles).
Eigen::VectorXd CellAreas(const SnapshotSet& set);

// The POD of the set's fields about their mean, each of the four conserved variables scaled
// by its RMS over the fields first (so that rho E, a hundred thousand times rho, does not
// make the modes its own). Throws panto::Error naming `source` for a set without fields or
// without a mesh that fits them.
struct FieldPod {
  Pod pod;
  Eigen::Vector4d scale;  // each variable's RMS: the fields are divided by it before the POD
  int cells = 0;
};
FieldPod ComputeFieldPod(const SnapshotSet& set, const PodOptions& options,
                         const std::string& source);

// The mean and the first `modes` modes as cell data of a legacy VTK unstructured grid (ASCII,
// written atomically): arrays mean, mode_1, ... with four components each (rho, rho u, rho v,
// rho E, in the variables' units: the scaling undone).
void WriteFieldPodVtk(const std::string& path, const SnapshotSet& set, const FieldPod& pod,
                      int modes);

}  // namespace panto::rom
