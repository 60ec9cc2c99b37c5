#include "panto/rom/field_pod.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "panto/core/error.h"
#include "panto/core/io.h"

namespace panto::rom {

Eigen::VectorXd CellAreas(const SnapshotSet& set) {
  const size_t cells = set.mesh_cells.size() / 4;
  Eigen::VectorXd area(static_cast<Eigen::Index>(cells));
  for (size_t c = 0; c < cells; ++c) {
    double twice = 0;
    const int* v = &set.mesh_cells[4 * c];
    const int corners = v[3] < 0 ? 3 : 4;
    for (int k = 0; k < corners; ++k) {
      const int a = v[k], b = v[(k + 1) % corners];
      twice += set.mesh_nodes[2 * a] * set.mesh_nodes[2 * b + 1] -
               set.mesh_nodes[2 * b] * set.mesh_nodes[2 * a + 1];
    }
    area(static_cast<Eigen::Index>(c)) = 0.5 * std::abs(twice);
  }
  return area;
}

FieldPod ComputeFieldPod(const SnapshotSet& set, const PodOptions& options,
                         const std::string& source) {
  PANTO_CHECK(set.fields.size() >= 2, source, ": ", set.fields.size(),
              " stored fields; a POD needs at least 2 (run with coupling.fields_every > 0)");
  PANTO_CHECK(!set.mesh_cells.empty() && set.mesh_cells.size() % 4 == 0, source,
              ": no mesh beside the fields");
  const size_t cells = set.mesh_cells.size() / 4;
  for (const auto& f : set.fields)
    PANTO_CHECK(f.size() == 4 * cells, source, ": a field of ", f.size(), " values for ", cells,
                " cells");
  for (int node : set.mesh_cells)
    PANTO_CHECK(node >= -1 && 2 * static_cast<size_t>(node + 1) <= set.mesh_nodes.size(), source,
                ": a cell's node ", node, " is not in the mesh");
  FieldPod out;
  out.cells = static_cast<int>(cells);
  const auto n = static_cast<Eigen::Index>(4 * cells);
  const auto m = static_cast<Eigen::Index>(set.fields.size());
  Eigen::MatrixXd x(n, m);
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      x(i, j) = set.fields[static_cast<size_t>(j)][static_cast<size_t>(i)];
  for (int v = 0; v < 4; ++v) {
    double sum2 = 0;
    for (size_t c = 0; c < cells; ++c)
      sum2 += x.row(static_cast<Eigen::Index>(4 * c + v)).squaredNorm();
    out.scale(v) = std::sqrt(sum2 / static_cast<double>(cells * static_cast<size_t>(m)));
    if (out.scale(v) == 0) out.scale(v) = 1;
    for (size_t c = 0; c < cells; ++c) x.row(static_cast<Eigen::Index>(4 * c + v)) /= out.scale(v);
  }
  const Eigen::VectorXd area = CellAreas(set);
  Eigen::VectorXd weights(n);
  for (size_t c = 0; c < cells; ++c)
    weights.segment(static_cast<Eigen::Index>(4 * c), 4)
        .setConstant(area(static_cast<Eigen::Index>(c)));
  out.pod = ComputePod(x, options, weights);
  return out;
}

void WriteFieldPodVtk(const std::string& path, const SnapshotSet& set, const FieldPod& p,
                      int modes) {
  const size_t nodes = set.mesh_nodes.size() / 2, cells = static_cast<size_t>(p.cells);
  modes = std::min(modes, p.pod.rank());
  std::string s =
      "# vtk DataFile Version 3.0\npanto POD of the stored flow fields\nASCII\n"
      "DATASET UNSTRUCTURED_GRID\n";
  char line[160];
  std::snprintf(line, sizeof line, "POINTS %zu double\n", nodes);
  s += line;
  for (size_t i = 0; i < nodes; ++i) {
    std::snprintf(line, sizeof line, "%.10g %.10g 0\n", set.mesh_nodes[2 * i],
                  set.mesh_nodes[2 * i + 1]);
    s += line;
  }
  size_t size = 0;
  for (size_t c = 0; c < cells; ++c) size += set.mesh_cells[4 * c + 3] < 0 ? 4 : 5;
  std::snprintf(line, sizeof line, "CELLS %zu %zu\n", cells, size);
  s += line;
  for (size_t c = 0; c < cells; ++c) {
    const int* v = &set.mesh_cells[4 * c];
    if (v[3] < 0)
      std::snprintf(line, sizeof line, "3 %d %d %d\n", v[0], v[1], v[2]);
    else
      std::snprintf(line, sizeof line, "4 %d %d %d %d\n", v[0], v[1], v[2], v[3]);
    s += line;
  }
  std::snprintf(line, sizeof line, "CELL_TYPES %zu\n", cells);
  s += line;
  for (size_t c = 0; c < cells; ++c) s += set.mesh_cells[4 * c + 3] < 0 ? "5\n" : "9\n";
  std::snprintf(line, sizeof line, "CELL_DATA %zu\nFIELD FieldData %d\n", cells, modes + 1);
  s += line;
  auto array = [&](const std::string& name, const Eigen::VectorXd& values) {
    std::snprintf(line, sizeof line, "%s 4 %zu double\n", name.c_str(), cells);
    s += line;
    for (size_t c = 0; c < cells; ++c) {
      std::snprintf(line, sizeof line, "%.8g %.8g %.8g %.8g\n",
                    values(static_cast<Eigen::Index>(4 * c)) * p.scale(0),
                    values(static_cast<Eigen::Index>(4 * c + 1)) * p.scale(1),
                    values(static_cast<Eigen::Index>(4 * c + 2)) * p.scale(2),
                    values(static_cast<Eigen::Index>(4 * c + 3)) * p.scale(3));
      s += line;
    }
  };
  array("mean", p.pod.mean);
  for (int k = 0; k < modes; ++k) array("mode_" + std::to_string(k + 1), p.pod.modes.col(k));
  WriteTextFileAtomic(path, s);
}

}  // namespace panto::rom
