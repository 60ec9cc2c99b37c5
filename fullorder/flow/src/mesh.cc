#include "panto/flow/mesh.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <unordered_map>

#include "panto/core/error.h"
#include "panto/core/keys.h"

namespace panto::flow {
namespace {

double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

std::string PointText(const Vec2& p) {
  return "(" + FormatReal(p.x()) + ", " + FormatReal(p.y()) + ")";
}

// Signed area of a polygon (positive when counter-clockwise).
double SignedArea(const std::vector<Vec2>& nodes, const std::vector<int>& cell) {
  double a = 0;
  for (size_t k = 0; k < cell.size(); ++k)
    a += Cross(nodes[cell[k]], nodes[cell[(k + 1) % cell.size()]]);
  return 0.5 * a;
}

uint64_t EdgeKey(int a, int b) {
  const auto lo = static_cast<uint64_t>(std::min(a, b)), hi = static_cast<uint64_t>(std::max(a, b));
  return lo << 32 | hi;
}

// Position of (x, y) in [0, n)^2 along a Hilbert curve (n a power of two).
uint64_t HilbertIndex(uint32_t n, uint32_t x, uint32_t y) {
  uint64_t d = 0;
  for (uint32_t s = n / 2; s > 0; s /= 2) {
    const uint32_t rx = (x & s) > 0, ry = (y & s) > 0;
    d += static_cast<uint64_t>(s) * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = s - 1 - (x & (s - 1)) + (x & ~(s - 1));
        y = s - 1 - (y & (s - 1)) + (y & ~(s - 1));
        x &= n - 1, y &= n - 1;
      }
      std::swap(x, y);
    }
  }
  return d;
}

// The cells in the order of a Hilbert curve through their centres: neighbours in space are
// neighbours in memory, which the face loops of the solver need (a mesh generator's own order
// can scatter them and make every face a cache miss).
std::vector<int> HilbertOrder(const MeshData& data) {
  const size_t n = data.cells.size();
  std::vector<Vec2> centre(n, Vec2::Zero());
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for (size_t c = 0; c < n; ++c) {
    for (int node : data.cells[c]) centre[c] += data.nodes[node];
    centre[c] /= static_cast<double>(data.cells[c].size());
    lo = lo.cwiseMin(centre[c]);
    hi = hi.cwiseMax(centre[c]);
  }
  const uint32_t grid = 1u << 16;
  const double scale = (grid - 1) / std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-300});
  std::vector<std::pair<uint64_t, int>> keys(n);
  for (size_t c = 0; c < n; ++c) {
    const auto x = static_cast<uint32_t>((centre[c].x() - lo.x()) * scale);
    const auto y = static_cast<uint32_t>((centre[c].y() - lo.y()) * scale);
    keys[c] = {HilbertIndex(grid, x, y), static_cast<int>(c)};
  }
  std::stable_sort(keys.begin(), keys.end());
  std::vector<int> order(n);
  for (size_t k = 0; k < n; ++k) order[k] = keys[k].second;
  return order;
}

struct RawFace {
  int left, right;
  int n0, n1;  // counter-clockwise in the left cell
};

// Checks every cell in the file's numbering (messages name the file's cell): node count and
// indices, area, convexity. Returns the sign that makes the cells counter-clockwise: Gmsh writes
// every cell of a surface with the surface's orientation, which may be clockwise. The majority
// sets it; a cell against the majority is inverted.
double CheckedOrientation(const MeshData& data) {
  const std::string& src = data.source;
  const int n_nodes = static_cast<int>(data.nodes.size());
  const int n_cells = static_cast<int>(data.cells.size());
  std::vector<double> signed_area(n_cells);
  int clockwise = 0;
  for (int c = 0; c < n_cells; ++c) {
    const auto& cell = data.cells[c];
    PANTO_CHECK(cell.size() == 3 || cell.size() == 4,
                src + ": cell " + std::to_string(c) + " has " + std::to_string(cell.size()) +
                    " nodes; only triangles and quadrilaterals are supported");
    for (int n : cell)
      PANTO_CHECK(n >= 0 && n < n_nodes, src + ": cell " + std::to_string(c) + " refers to node " +
                                             std::to_string(n) + " of " + std::to_string(n_nodes));
    signed_area[c] = SignedArea(data.nodes, cell);
    if (signed_area[c] < 0) ++clockwise;
  }
  const double sign = 2 * clockwise > n_cells ? -1.0 : 1.0;
  for (int c = 0; c < n_cells; ++c) {
    const std::vector<int>& cell = data.cells[c];
    const double area = sign * signed_area[c];
    const Vec2 at = data.nodes[cell[0]];
    PANTO_CHECK(area > 0,
                src + ": cell " + std::to_string(c) + " near " + PointText(at) +
                    (area == 0 ? " has zero area"
                               : " is inverted (signed area " + FormatReal(area) + " m^2)"));
    // Every corner must turn the same way, or a quadrilateral is a bow-tie or an arrowhead.
    for (size_t k = 0; k < cell.size(); ++k) {
      const Vec2& a = data.nodes[cell[k]];
      const Vec2& b = data.nodes[cell[(k + 1) % cell.size()]];
      const Vec2& d = data.nodes[cell[(k + 2) % cell.size()]];
      PANTO_CHECK(sign * Cross(b - a, d - b) > 0,
                  src + ": cell " + std::to_string(c) + " near " + PointText(at) +
                      " is not convex (a corner turns the wrong way)");
    }
  }
  return sign;
}

// The faces of the stored cells from their shared edges, and each edge's face.
struct RawFaces {
  std::vector<RawFace> faces;
  std::unordered_map<uint64_t, int> by_edge;
};
RawFaces FacesFromSharedEdges(const Mesh& m, const MeshData& data) {
  const std::string& src = data.source;
  const int n_cells = m.num_cells();
  RawFaces r;
  r.by_edge.reserve(static_cast<size_t>(n_cells) * 2);
  r.faces.reserve(static_cast<size_t>(n_cells) * 2);
  for (int c = 0; c < n_cells; ++c) {
    const int* nodes = m.cell_nodes_begin(c);
    const int count = m.cell_node_count(c);
    for (int k = 0; k < count; ++k) {
      const int a = nodes[k], b = nodes[(k + 1) % count];
      const auto [it, inserted] =
          r.by_edge.try_emplace(EdgeKey(a, b), static_cast<int>(r.faces.size()));
      if (inserted) {
        r.faces.push_back({c, -1, a, b});
      } else {
        RawFace& f = r.faces[it->second];
        PANTO_CHECK(f.right < 0, src + ": the edge " + PointText(data.nodes[a]) + "-" +
                                     PointText(data.nodes[b]) +
                                     " is shared by more than two cells");
        PANTO_CHECK(f.n0 == b && f.n1 == a,
                    src + ": cells " + std::to_string(f.left) + " and " + std::to_string(c) +
                        " overlap (their shared edge runs the same way in both)");
        f.right = c;
      }
    }
  }
  return r;
}

// Boundary faces get the group of their edge in the file; every boundary face must have one.
std::vector<int> GroupsOfBoundaryFaces(const MeshData& data, const RawFaces& raw) {
  std::vector<int> face_group(raw.faces.size(), -1);
  for (size_t e = 0; e < data.edges.size(); ++e) {
    const auto it = raw.by_edge.find(EdgeKey(data.edges[e][0], data.edges[e][1]));
    if (it == raw.by_edge.end() || raw.faces[it->second].right >= 0) continue;  // internal line
    face_group[it->second] = data.edge_groups[e];
  }
  int unnamed = 0;
  Vec2 unnamed_at(0, 0);
  for (size_t f = 0; f < raw.faces.size(); ++f) {
    const RawFace& r = raw.faces[f];
    if (r.right < 0 && face_group[f] < 0) {
      if (unnamed++ == 0) unnamed_at = 0.5 * (data.nodes[r.n0] + data.nodes[r.n1]);
    }
  }
  PANTO_CHECK(unnamed == 0,
              data.source + ": " + std::to_string(unnamed) +
                  " boundary edges belong to no named boundary group (the first near " +
                  PointText(unnamed_at) + "); give every boundary curve a physical group");
  return face_group;
}

// Periodic pairs: match the faces of the two groups under the translation between them and
// snap the second group's nodes onto the first's, translated. Generators place the nodes of
// opposite sides independently (Gmsh to about 1e-11), and without the snap the cells on one
// side would not quite close, which a uniform flow would notice.
struct PeriodicFaces {
  std::vector<bool> glued;                // per group of the file
  std::vector<std::array<int, 2>> faces;  // (face of first, face of second)
  std::vector<Vec2> shift;                // per pair in faces
};
PeriodicFaces GluePeriodicGroups(const MeshData& data, const std::vector<PeriodicPair>& periodic,
                                 const std::vector<RawFace>& raw,
                                 const std::vector<int>& face_group, std::vector<Vec2>* nodes) {
  const std::string& src = data.source;
  std::vector<Vec2>& n = *nodes;
  PeriodicFaces p;
  p.glued.assign(data.group_names.size(), false);
  auto group_index = [&](const std::string& name) {
    const auto it = std::find(data.group_names.begin(), data.group_names.end(), name);
    PANTO_CHECK(it != data.group_names.end(),
                src + ": periodic group '" + name + "' is not a boundary group of the mesh");
    return static_cast<int>(it - data.group_names.begin());
  };
  auto mid = [&](int f) { return Vec2(0.5 * (n[raw[f].n0] + n[raw[f].n1])); };
  for (const PeriodicPair& pair : periodic) {
    const int ga = group_index(pair.first), gb = group_index(pair.second);
    PANTO_CHECK(ga != gb && !p.glued[ga] && !p.glued[gb],
                src + ": periodic pair " + pair.first + "/" + pair.second + " repeats a group");
    std::vector<int> fa, fb;
    Vec2 ca(0, 0), cb(0, 0);
    double extent = 0;
    for (size_t f = 0; f < raw.size(); ++f) {
      if (raw[f].right >= 0) continue;
      extent = std::max(extent, (n[raw[f].n0] - n[raw[f].n1]).norm());
      if (face_group[f] == ga) fa.push_back(static_cast<int>(f)), ca += mid(static_cast<int>(f));
      if (face_group[f] == gb) fb.push_back(static_cast<int>(f)), cb += mid(static_cast<int>(f));
    }
    PANTO_CHECK(!fa.empty() && fa.size() == fb.size(),
                src + ": periodic groups " + pair.first + " (" + std::to_string(fa.size()) +
                    " faces) and " + pair.second + " (" + std::to_string(fb.size()) +
                    " faces) do not match");
    const Vec2 shift = cb / static_cast<double>(fb.size()) - ca / static_cast<double>(fa.size());
    // Match by position along the groups.
    std::multimap<double, int> by_position;
    const Vec2 along = (n[raw[fa[0]].n1] - n[raw[fa[0]].n0]).normalized();
    for (int f : fb) by_position.emplace((mid(f) - shift).dot(along), f);
    const double tolerance = 1e-6 * extent;
    for (int f : fa) {
      auto it = by_position.lower_bound(mid(f).dot(along) - tolerance);
      const bool found =
          it != by_position.end() && (mid(it->second) - shift - mid(f)).norm() < tolerance;
      PANTO_CHECK(found, src + ": the face of periodic group " + pair.first + " at " +
                             PointText(mid(f)) + " has no partner in " + pair.second +
                             " (the groups' nodes must match under a translation)");
      const int g = it->second;
      PANTO_CHECK(raw[g].left != raw[f].left,
                  src + ": periodic groups " + pair.first + "/" + pair.second +
                      " are one cell apart; a periodic direction needs at least two cells");
      for (int node : {raw[g].n0, raw[g].n1}) {
        const Vec2 a0 = n[raw[f].n0] + shift, a1 = n[raw[f].n1] + shift;
        n[node] = (n[node] - a0).norm() < (n[node] - a1).norm() ? a0 : a1;
      }
      p.faces.push_back({f, g});
      p.shift.push_back(shift);
      by_position.erase(it);
    }
    p.glued[ga] = p.glued[gb] = true;
  }
  return p;
}

}  // namespace

Mesh Mesh::Build(const MeshData& data, const std::vector<PeriodicPair>& periodic) {
  const std::string& src = data.source;
  PANTO_CHECK(!data.cells.empty(), src + ": the mesh has no 2D cells");
  PANTO_CHECK(data.edges.size() == data.edge_groups.size(),
              src + ": boundary edges and their groups differ in number");
  Mesh m;
  m.source_ = src;
  // Cells are checked in the file's numbering and stored in Hilbert order.
  m.nodes_ = data.nodes;
  const int n_cells = static_cast<int>(data.cells.size());
  const double sign = CheckedOrientation(data);
  m.cell_node_offsets_.assign(1, 0);
  m.cell_area_.resize(n_cells);
  m.cell_centroid_.resize(n_cells);
  for (int c : HilbertOrder(data)) {
    std::vector<int> cell = data.cells[c];
    if (sign < 0) std::reverse(cell.begin(), cell.end());
    m.cell_nodes_.insert(m.cell_nodes_.end(), cell.begin(), cell.end());
    m.cell_node_offsets_.push_back(static_cast<int>(m.cell_nodes_.size()));
  }

  const RawFaces raw_faces = FacesFromSharedEdges(m, data);
  const std::vector<RawFace>& raw = raw_faces.faces;
  const std::vector<int> face_group = GroupsOfBoundaryFaces(data, raw_faces);
  PeriodicFaces periodic_faces = GluePeriodicGroups(data, periodic, raw, face_group, &m.nodes_);

  auto make_face = [&](const RawFace& r, int group) {
    Face f;
    f.left = r.left;
    f.right = r.right;
    f.group = group;
    f.nodes = {r.n0, r.n1};
    PANTO_CHECK(m.nodes_[r.n0] != m.nodes_[r.n1],
                src + ": zero-length edge at " + PointText(m.nodes_[r.n0]));
    return f;
  };

  // Interior faces, then the periodic ones seen through their translation.
  for (size_t f = 0; f < raw.size(); ++f)
    if (raw[f].right >= 0) m.faces_.push_back(make_face(raw[f], -1));
  m.first_periodic_face_ = static_cast<int>(m.faces_.size());
  for (size_t k = 0; k < periodic_faces.faces.size(); ++k) {
    Face face = make_face(raw[periodic_faces.faces[k][0]], -1);
    face.right = raw[periodic_faces.faces[k][1]].left;
    m.faces_.push_back(face);
  }
  m.periodic_shift_ = std::move(periodic_faces.shift);
  m.num_interior_faces_ = static_cast<int>(m.faces_.size());

  // Boundary faces, group by group.
  for (size_t g = 0; g < data.group_names.size(); ++g) {
    if (periodic_faces.glued[g]) continue;
    BoundaryGroup group{data.group_names[g], static_cast<int>(m.faces_.size()), 0};
    const int index = static_cast<int>(m.groups_.size());
    for (size_t f = 0; f < raw.size(); ++f)
      if (raw[f].right < 0 && face_group[f] == static_cast<int>(g))
        m.faces_.push_back(make_face(raw[f], index));
    group.end_face = static_cast<int>(m.faces_.size());
    if (group.end_face > group.first_face) m.groups_.push_back(group);
  }

  // Cell -> faces.
  std::vector<int> count(n_cells, 0);
  for (const Face& f : m.faces_) {
    ++count[f.left];
    if (f.right >= 0) ++count[f.right];
  }
  m.cell_face_offsets_.assign(n_cells + 1, 0);
  std::partial_sum(count.begin(), count.end(), m.cell_face_offsets_.begin() + 1);
  m.cell_faces_.resize(m.cell_face_offsets_.back());
  std::vector<int> fill(m.cell_face_offsets_.begin(), m.cell_face_offsets_.end() - 1);
  for (int f = 0; f < m.num_faces(); ++f) {
    m.cell_faces_[fill[m.faces_[f].left]++] = f;
    if (m.faces_[f].right >= 0) m.cell_faces_[fill[m.faces_[f].right]++] = f;
  }
  m.ComputeGeometry();
  return m;
}

void Mesh::ComputeGeometry(int threads) {
  const int n_cells = num_cells(), n_faces = num_faces();
  // Every cell and face writes only its own geometry: the same result on any thread count.
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int c = 0; c < n_cells; ++c) {
    const int* nodes = cell_nodes_begin(c);
    const int count = cell_node_count(c);
    double area = 0;
    Vec2 centroid(0, 0);  // of the polygon: exact for any simple polygon
    for (int k = 0; k < count; ++k) {
      const Vec2& a = nodes_[nodes[k]];
      const Vec2& b = nodes_[nodes[(k + 1) % count]];
      area += 0.5 * Cross(a, b);
      centroid += (a + b) * Cross(a, b);
    }
    cell_area_[c] = area;
    cell_centroid_[c] = centroid / (6.0 * area);
  }
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int fi = 0; fi < n_faces; ++fi) {
    Face& f = faces_[fi];
    const Vec2 a = nodes_[f.nodes[0]], b = nodes_[f.nodes[1]];
    const Vec2 t = b - a;
    f.length = t.norm();
    f.normal = Vec2(t.y(), -t.x()) / f.length;  // outward of a counter-clockwise left cell
    f.centroid = 0.5 * (a + b);
    f.from_left = f.centroid - cell_centroid_[f.left];
    if (f.right >= 0) {
      // A periodic face sees its right cell through the translation between the groups.
      const Vec2 shift = fi >= first_periodic_face_ && fi < num_interior_faces_
                             ? periodic_shift_[fi - first_periodic_face_]
                             : Vec2(0, 0);
      f.from_right = f.centroid - (cell_centroid_[f.right] - shift);
    }
  }
}

int Mesh::FirstBadCell(const std::vector<Vec2>& nodes, int threads) const {
  const int n_cells = num_cells();
  int first = n_cells;  // the lowest bad index over the threads, whatever their order
#pragma omp parallel for num_threads(threads) schedule(static) reduction(min : first)
  for (int c = 0; c < n_cells; ++c) {
    const int* cell = cell_nodes_begin(c);
    const int count = cell_node_count(c);
    for (int k = 0; k < count; ++k) {
      const Vec2& a = nodes[cell[k]];
      const Vec2& b = nodes[cell[(k + 1) % count]];
      const Vec2& d = nodes[cell[(k + 2) % count]];
      if (!(Cross(b - a, d - b) > 0)) {  // a corner turning the wrong way, or flat
        first = std::min(first, c);
        break;
      }
    }
  }
  return first < n_cells ? first : -1;
}

int Mesh::MoveNodes(const std::vector<Vec2>& nodes, int threads) {
  PANTO_CHECK(nodes.size() == nodes_.size(), source_ + ": moving " + std::to_string(nodes.size()) +
                                                 " nodes of a mesh with " +
                                                 std::to_string(nodes_.size()));
  const int bad = FirstBadCell(nodes, threads);
  if (bad >= 0) return bad;
  nodes_ = nodes;
  ComputeGeometry(threads);
  return -1;
}

int Mesh::FindGroup(const std::string& name) const {
  for (size_t g = 0; g < groups_.size(); ++g)
    if (groups_[g].name == name) return static_cast<int>(g);
  return -1;
}

int Mesh::FindCell(const Vec2& point) const {
  for (int c = 0; c < num_cells(); ++c) {
    const int* nodes = cell_nodes_begin(c);
    const int count = cell_node_count(c);
    bool inside = true;
    for (int k = 0; k < count && inside; ++k) {
      const Vec2& a = nodes_[nodes[k]];
      const Vec2& b = nodes_[nodes[(k + 1) % count]];
      inside = Cross(b - a, point - a) >= 0;
    }
    if (inside) return c;
  }
  return -1;
}

double Mesh::min_cell_area() const {
  return *std::min_element(cell_area_.begin(), cell_area_.end());
}

double Mesh::total_area() const {
  return std::accumulate(cell_area_.begin(), cell_area_.end(), 0.0);
}

int Mesh::num_triangles() const {
  int n = 0;
  for (int c = 0; c < num_cells(); ++c) n += cell_node_count(c) == 3;
  return n;
}

std::string Mesh::Describe() const {
  std::string s = std::to_string(num_cells()) + " cells (" + std::to_string(num_triangles()) +
                  " triangles, " + std::to_string(num_quadrilaterals()) + " quadrilaterals), " +
                  std::to_string(num_faces()) + " faces; boundary groups:";
  for (const auto& g : groups_) s += " " + g.name + " " + std::to_string(g.end_face - g.first_face);
  return s;
}

}  // namespace panto::flow
