// The snapshot file, snapshots.h5: what a full-order run hands to the reduced models, and the
// only thing they read (docs/file_formats.md). One sample per coupling window end.
//
//   /meta/case_yaml      the case file as written (string)
//   /meta/case_name      string
//   /meta/code_version   string
//   /meta/parameters/<name>  one real each: speed_mps, tunnel_length_m, tunnel_area_m2, ...
//   /meta/parameter_names    their names, one per line (string)
//   /meta/input_names    the datasets under /inputs, one name per line (string)
//   /meta/output_names   the datasets under /outputs, one name per line (string)
//   /time                s, one per sample
//   /inputs/<name>       inflow state, body positions and velocities, roof motion
//   /outputs/<name>      lift and drag per body (N)
//   /fields/time         s, one per stored field (optional)
//   /fields/conservative float32, fields x (4 cells): rho, rho u, rho v, rho E per cell
//   /mesh/nodes, /mesh/cells   the flow mesh at rest (with /fields only)
#pragma once

#include <map>
#include <string>
#include <vector>

#include "panto/core/aero.h"

namespace panto {

class Hdf5Writer;
class Hdf5Reader;

struct SnapshotSet {
  std::string case_yaml, case_name, code_version;
  std::map<std::string, double> parameters;
  std::vector<double> time_s;
  std::map<std::string, std::vector<double>> inputs, outputs;  // each as long as time_s
  // Optional fields: each row holds 4 x cells values (cell-major).
  std::vector<double> field_time_s;
  std::vector<std::vector<float>> fields;
  std::vector<double> mesh_nodes;  // x0, y0, x1, y1, ...
  std::vector<int> mesh_cells;     // 4 per cell, -1 padding for triangles

  size_t size() const { return time_s.size(); }
  // Appends one sample of every input and output (the maps' names must already be there, or
  // the set still be empty).
  void Append(double t_s, const std::map<std::string, double>& in,
              const std::map<std::string, double>& out);
  // Drops the samples after the first `n` (and the fields after them).
  void Truncate(size_t n);
};

// The inputs of a window's end by their snapshot names (u_rel_mps, p_pa, rho_kgm3,
// z_strip_support_m, w_strip_support_mps, z_bracket_m, w_bracket_mps, z_roof_m, w_roof_mps):
// the one list a coupled run, a run with prescribed motion and a reduced model all read.
std::map<std::string, double> WindowInputs(const AeroWindow& window);
// Appends the sample of an accepted window: its inputs, the model's outputs and, when the
// model stores one then, its field (and the mesh, with the first field). `windows` counts the
// accepted windows so far.
void AppendWindowSample(const AeroWindow& window, const WindowedAeroLoadModel& model, long windows,
                        SnapshotSet* set);

// Writes the set atomically (temporary name, then rename). Throws panto::Error naming the file.
void WriteSnapshots(const std::string& path, const SnapshotSet& set);
// Reads a snapshot file back; throws panto::Error naming the file and the missing dataset.
SnapshotSet ReadSnapshots(const std::string& path);

// The same layout under `group` ("" = the file's root) of a file being written or read: a
// checkpoint keeps the snapshots so far this way, in the format of snapshots.h5.
void WriteSnapshots(Hdf5Writer& h5, const std::string& group, const SnapshotSet& set);
SnapshotSet ReadSnapshots(const Hdf5Reader& h5, const std::string& group);

}  // namespace panto
