#include "panto/flow/mesh_motion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "panto/core/error.h"
#include "panto/core/keys.h"

namespace panto::flow {
namespace {

double SegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// Distance from every node to the faces in `faces` (infinity if there are none).
std::vector<double> DistanceTo(const Mesh& mesh, const std::vector<int>& faces) {
  std::vector<double> d(mesh.num_nodes(), std::numeric_limits<double>::infinity());
  const auto& nodes = mesh.nodes();
#pragma omp parallel for schedule(static)
  for (int n = 0; n < mesh.num_nodes(); ++n) {
    double best = std::numeric_limits<double>::infinity();
    for (int f : faces) {
      const Face& face = mesh.face(f);
      best = std::min(best, SegmentDistance(nodes[n], nodes[face.nodes[0]], nodes[face.nodes[1]]));
    }
    d[n] = best;
  }
  return d;
}

}  // namespace

MeshMotion::MeshMotion(const Mesh& mesh, std::vector<MovingBody> bodies, double exponent)
    : mesh_(&mesh), bodies_(std::move(bodies)), reference_(mesh.nodes()), nodes_(mesh.nodes()) {
  PANTO_CHECK(exponent > 1, "mesh motion: the inverse-distance exponent must be > 1");
  std::vector<int> owner(mesh.groups().size(), -1);
  for (size_t k = 0; k < bodies_.size(); ++k) {
    const MovingBody& b = bodies_[k];
    PANTO_CHECK(b.rigid_radius_m >= 0,
                "mesh motion: body '" + b.name + "' has a negative rigid radius");
    for (const std::string& g : b.groups) {
      const int index = mesh.FindGroup(g);
      PANTO_CHECK(index >= 0, "mesh motion: body '" + b.name + "' moves boundary group '" + g +
                                  "', which the mesh (" + mesh.source() + ") lacks");
      PANTO_CHECK(owner[index] < 0, "mesh motion: boundary group '" + g +
                                        "' belongs to two bodies ('" + bodies_[owner[index]].name +
                                        "' and '" + b.name + "')");
      owner[index] = static_cast<int>(k);
    }
  }
  // Faces of each body, and the fixed faces: every other boundary face that is not a vertical
  // line (those slide).
  std::vector<std::vector<int>> body_faces(bodies_.size());
  std::vector<int> fixed_faces;
  for (size_t g = 0; g < mesh.groups().size(); ++g) {
    const BoundaryGroup& grp = mesh.groups()[g];
    for (int f = grp.first_face; f < grp.end_face; ++f) {
      if (owner[g] >= 0)
        body_faces[owner[g]].push_back(f);
      else if (std::abs(mesh.face(f).normal.y()) > 1e-9)
        fixed_faces.push_back(f);
    }
  }
  std::vector<std::vector<double>> beyond(bodies_.size());  // e_k = max(d_k - r_k, 0)
  for (size_t k = 0; k < bodies_.size(); ++k) {
    beyond[k] = DistanceTo(mesh, body_faces[k]);
    for (double& e : beyond[k]) e = std::max(e - bodies_[k].rigid_radius_m, 0.0);
  }
  const std::vector<double> fixed = DistanceTo(mesh, fixed_faces);

  const int nn = mesh.num_nodes();
  weights_.assign(bodies_.size(), std::vector<double>(nn, 0.0));
  for (int n = 0; n < nn; ++n) {
    int rigid = -1;
    for (size_t k = 0; k < bodies_.size(); ++k) {
      if (beyond[k][n] > 0) continue;
      PANTO_CHECK(rigid < 0, "mesh motion: the rigid zones of '" + bodies_[rigid].name + "' and '" +
                                 bodies_[k].name + "' overlap at (" +
                                 FormatReal(reference_[n].x()) + ", " +
                                 FormatReal(reference_[n].y()) +
                                 ") m; make their rigid radii smaller than half the gap");
      rigid = static_cast<int>(k);
    }
    if (rigid >= 0) {
      weights_[rigid][n] = 1.0;
      continue;
    }
    if (fixed[n] == 0) continue;  // on a fixed boundary
    double sum = std::pow(fixed[n], -exponent);
    for (size_t k = 0; k < bodies_.size(); ++k) sum += std::pow(beyond[k][n], -exponent);
    for (size_t k = 0; k < bodies_.size(); ++k)
      weights_[k][n] = std::pow(beyond[k][n], -exponent) / sum;
  }
}

int MeshMotion::FindBody(const std::string& name) const {
  for (size_t k = 0; k < bodies_.size(); ++k)
    if (bodies_[k].name == name) return static_cast<int>(k);
  return -1;
}

const std::vector<Vec2>& MeshMotion::NodesAt(const std::vector<double>& dz_m, int threads) {
  PANTO_CHECK(dz_m.size() == bodies_.size(), "mesh motion: " + std::to_string(dz_m.size()) +
                                                 " displacements for " +
                                                 std::to_string(bodies_.size()) + " bodies");
  const int nn = static_cast<int>(reference_.size());
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int n = 0; n < nn; ++n) {
    double dy = 0;
    for (size_t k = 0; k < bodies_.size(); ++k) dy += weights_[k][n] * dz_m[k];
    nodes_[n] = Vec2(reference_[n].x(), reference_[n].y() + dy);
  }
  const int bad = mesh_->FirstBadCell(nodes_, threads);
  if (bad >= 0) {
    // The body that moves this cell's nodes most is the one to blame.
    int culprit = 0;
    double most = -1;
    const int* cell = mesh_->cell_nodes_begin(bad);
    for (size_t k = 0; k < bodies_.size(); ++k)
      for (int j = 0; j < mesh_->cell_node_count(bad); ++j)
        if (std::abs(weights_[k][cell[j]] * dz_m[k]) > most)
          most = std::abs(weights_[k][cell[j]] * dz_m[k]), culprit = static_cast<int>(k);
    std::string all;
    for (size_t k = 0; k < bodies_.size(); ++k)
      all += (all.empty() ? "" : ", ") + bodies_[k].name + " " + FormatReal(dz_m[k]) + " m";
    const Vec2 at = reference_[cell[0]];
    throw Error("mesh motion: displacing body '" + bodies_[culprit].name + "' by " +
                FormatReal(dz_m[culprit]) + " m inverts the cell near (" + FormatReal(at.x()) +
                ", " + FormatReal(at.y()) + ") m (displacements: " + all +
                "); the motion is larger than the mesh between the bodies can absorb");
  }
  return nodes_;
}

}  // namespace panto::flow
