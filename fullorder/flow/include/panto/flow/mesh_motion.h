// Mesh motion for bodies that move vertically: rigid zones round each body, smooth deformation
// between them and the fixed boundaries.
//
// Every node moves vertically by a weighted sum of the bodies' displacements, dy = sum_k s_k dz_k,
// with weights fixed at construction. A node within `rigid_radius_m` of body k has s_k = 1, so
// the boundary layer cells round a body travel with it undeformed; elsewhere the weights are
// Shepard's inverse-distance weights on the distances beyond the rigid zones,
// s_k = e_k^-p / (sum_j e_j^-p + e_fixed^-p), e_k = d_k - r_k, which vanish on the fixed
// boundaries, reach 1 at the edge of a rigid zone with zero slope (p > 1), and change smoothly
// between. Vertical boundary lines (inflow and outflow sides) are not fixed: their nodes slide
// along them. Weights linear in the displacements keep each step's motion cheap: one pass over
// the nodes.
#pragma once

#include <string>
#include <vector>

#include "panto/flow/mesh.h"

namespace panto::flow {

struct MovingBody {
  std::string name;                 // in messages ("strip_support", "bracket", "roof")
  std::vector<std::string> groups;  // the boundary groups that move with it
  double rigid_radius_m = 0.0;      // >= 0: the zone that moves rigidly with the body
};

class MeshMotion {
 public:
  // Weights for `mesh`'s nodes as they are now (the reference position). The mesh must outlive
  // the motion: NodesAt reads it. Throws panto::Error if a body names a group the mesh lacks, a
  // group belongs to two bodies, or two rigid zones overlap (they would be torn apart by
  // opposite motions).
  MeshMotion(const Mesh& mesh, std::vector<MovingBody> bodies, double exponent = 3.0);

  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  const std::vector<MovingBody>& bodies() const { return bodies_; }
  // Index of a body by name, -1 if absent.
  int FindBody(const std::string& name) const;
  double weight(int body, int node) const { return weights_[body][node]; }

  // Node positions with each body moved up by dz_m[k] from the reference. Throws panto::Error
  // naming the body that moves the offending cell most, with every displacement, if a cell
  // would be inverted. `threads` share out the nodes and the check (the result is the same for
  // any count).
  const std::vector<Vec2>& NodesAt(const std::vector<double>& dz_m, int threads = 1);

 private:
  const Mesh* mesh_;
  std::vector<MovingBody> bodies_;
  std::vector<Vec2> reference_, nodes_;
  std::vector<std::vector<double>> weights_;  // per body, per node
};

}  // namespace panto::flow
