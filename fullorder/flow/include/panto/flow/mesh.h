// The 2D finite-volume mesh: cells (triangles and quadrilaterals), faces with their geometry,
// and the named boundary groups.
//
// A Mesh is built once from raw connectivity (MeshData, as Gmsh or a test produces it). Its
// connectivity is constant afterwards; its nodes may move (MoveNodes), which recomputes the
// geometry of every cell and face. Faces are stored interior first, then the
// boundary faces group by group, so a boundary condition loops over one contiguous range.
// Periodic pairs of boundary groups are joined into interior faces whose right cell is seen
// through a translation (Face::right_shift), so the solver never needs to know about them.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace panto::flow {

using Vec2 = Eigen::Vector2d;

// Connectivity as read from a mesh generator or file.
struct MeshData {
  std::string source;                     // file name or generator, for messages
  std::vector<Vec2> nodes;                // m
  std::vector<std::vector<int>> cells;    // node indices, 3 or 4 per cell, either orientation
  std::vector<std::array<int, 2>> edges;  // boundary edges, node indices
  std::vector<int> edge_groups;           // per edge, index into group_names
  std::vector<std::string> group_names;   // named boundary groups (Gmsh physical curves)
};

// Two boundary groups glued together: the faces of `second` are those of `first` moved by a
// translation (computed from the groups' centroids).
struct PeriodicPair {
  std::string first, second;
};

struct Face {
  int left = -1;   // cell on the side the normal points away from
  int right = -1;  // the other cell; -1 for a boundary face
  int group = -1;  // boundary group index (boundary faces only)
  std::array<int, 2> nodes{};
  Vec2 normal{0, 0};    // unit normal, from left to right (outward at a boundary)
  Vec2 centroid{0, 0};  // m
  double length = 0;    // m
  // Vectors from the left and right cell centroids to the face centroid (m); for a periodic face
  // the right one is taken through the translation, so reconstruction needs no special case.
  Vec2 from_left{0, 0}, from_right{0, 0};
  bool boundary() const { return right < 0; }
};

struct BoundaryGroup {
  std::string name;
  int first_face = 0, end_face = 0;  // faces [first_face, end_face)
};

class Mesh {
 public:
  // Builds the faces and geometry. Throws panto::Error naming `data.source` for: a cell with
  // fewer than 3 or more than 4 nodes, a node index out of range, a degenerate or inverted cell
  // (inverted = orientation opposite to the mesh's majority, or a non-convex quadrilateral), an
  // edge shared by more than two cells, a boundary edge in no named group, or a periodic pair
  // whose faces do not match.
  static Mesh Build(const MeshData& data, const std::vector<PeriodicPair>& periodic = {});

  // Moves every node to `nodes` (same count and order) and recomputes the geometry on
  // `threads` OpenMP threads (the result does not depend on them). Returns -1, or, if a cell
  // would be inverted, flat or non-convex at the new positions, that cell's index, leaving the
  // mesh as it was.
  int MoveNodes(const std::vector<Vec2>& nodes, int threads = 1);
  // The first cell that `nodes` would invert or flatten, -1 if none.
  int FirstBadCell(const std::vector<Vec2>& nodes, int threads = 1) const;

  int num_cells() const { return static_cast<int>(cell_area_.size()); }
  int num_faces() const { return static_cast<int>(faces_.size()); }
  int num_interior_faces() const { return num_interior_faces_; }
  int num_nodes() const { return static_cast<int>(nodes_.size()); }

  const std::vector<Vec2>& nodes() const { return nodes_; }
  const std::vector<Face>& faces() const { return faces_; }
  const Face& face(int f) const { return faces_[f]; }
  double cell_area(int c) const { return cell_area_[c]; }  // m^2
  const Vec2& cell_centroid(int c) const { return cell_centroid_[c]; }
  // Nodes of cell c, counter-clockwise.
  const int* cell_nodes_begin(int c) const { return &cell_nodes_[cell_node_offsets_[c]]; }
  int cell_node_count(int c) const { return cell_node_offsets_[c + 1] - cell_node_offsets_[c]; }
  // Faces of cell c.
  const int* cell_faces_begin(int c) const { return &cell_faces_[cell_face_offsets_[c]]; }
  int cell_face_count(int c) const { return cell_face_offsets_[c + 1] - cell_face_offsets_[c]; }
  // Cell c's faces occupy slots [cell_face_slot(c), cell_face_slot(c + 1)) of one list of all
  // cells' faces: per-slot data (a weight of each face as seen from each of its cells) can be
  // kept in an array of num_cell_face_slots().
  int cell_face_slot(int c) const { return cell_face_offsets_[c]; }
  int num_cell_face_slots() const { return static_cast<int>(cell_faces_.size()); }

  const std::vector<BoundaryGroup>& groups() const { return groups_; }
  // Index of a boundary group, -1 if absent.
  int FindGroup(const std::string& name) const;
  // The cell containing `point`, -1 if none.
  int FindCell(const Vec2& point) const;

  double min_cell_area() const;
  double total_area() const;
  int num_triangles() const;
  int num_quadrilaterals() const { return num_cells() - num_triangles(); }
  const std::string& source() const { return source_; }
  // "12345 cells (12000 triangles, 345 quadrilaterals), 18600 faces; groups: inlet 40, ..."
  std::string Describe() const;

 private:
  void ComputeGeometry(int threads = 1);

  std::string source_;
  std::vector<Vec2> nodes_;
  std::vector<int> cell_node_offsets_, cell_nodes_;
  std::vector<double> cell_area_;
  std::vector<Vec2> cell_centroid_;
  std::vector<Face> faces_;
  int num_interior_faces_ = 0;
  int first_periodic_face_ = 0;       // periodic faces: [first_periodic_face_, interior end)
  std::vector<Vec2> periodic_shift_;  // per periodic face: the right cell's translation
  std::vector<int> cell_face_offsets_, cell_faces_;
  std::vector<BoundaryGroup> groups_;
};

}  // namespace panto::flow
