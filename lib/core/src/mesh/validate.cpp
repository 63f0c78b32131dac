#include "cagex/mesh/validate.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "cagex/mesh/error.h"

namespace cagex {
namespace {

class DisjointSets {
 public:
  explicit DisjointSets(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

struct HalfEdge {
  int lo, hi;    // vertex indices, lo < hi
  bool forward;  // the face goes lo -> hi
};

void note(std::vector<int>& list, int& count, int index) {
  if (static_cast<int>(list.size()) < MeshReport::kMaxListed) list.push_back(index);
  ++count;
}

// Does face f use a vertex twice? O(k) with one stamp per vertex, shared by
// all faces (last_face[v] is the last face that used v), so a single polygon
// with 10^5 corners costs 10^5 steps, not 10^10.
bool has_repeated_index(const FaceRef& r, int f, std::vector<int>& last_face) {
  bool repeated = false;
  for (int v : r) {
    repeated = repeated || last_face[v] == f;
    last_face[v] = f;
  }
  return repeated;
}

// Zero area relative to the face's own size (see validate.h).
bool has_zero_area(const SurfaceMesh& mesh, const FaceRef& r) {
  const Eigen::RowVector3d p0 = mesh.V.row(r[0]);
  Eigen::RowVector3d area = Eigen::RowVector3d::Zero();
  double longest2 = 0.0;
  for (int k = 0; k < r.size; ++k) {
    const Eigen::RowVector3d a = mesh.V.row(r[k]), b = mesh.V.row(r[(k + 1) % r.size]);
    longest2 = std::max(longest2, (b - a).squaredNorm());
    area += (a - p0).cross(b - p0);
  }
  if (!std::isfinite(longest2)) return false;  // counted as non-finite instead
  return 0.5 * area.norm() <= 1e-12 * longest2;
}

// Is the link of a vertex (one edge prev-next per incident face) a single
// path or a single cycle? Scratch buffers are reused across vertices.
struct FanScratch {
  std::vector<int> nodes, parent;
};

bool is_single_fan(const std::pair<int, int>* links, int m, FanScratch& s) {
  s.nodes.clear();
  for (int i = 0; i < m; ++i) s.nodes.push_back(links[i].first), s.nodes.push_back(links[i].second);
  std::sort(s.nodes.begin(), s.nodes.end());
  // Each node appears once per incident link edge: at most twice.
  int distinct = 0;
  for (std::size_t i = 0; i < s.nodes.size();) {
    std::size_t j = i;
    while (j < s.nodes.size() && s.nodes[j] == s.nodes[i]) ++j;
    if (j - i > 2) return false;
    ++distinct;
    i = j;
  }
  if (m != distinct && m != distinct - 1) return false;
  s.nodes.erase(std::unique(s.nodes.begin(), s.nodes.end()), s.nodes.end());
  s.parent.resize(distinct);
  std::iota(s.parent.begin(), s.parent.end(), 0);
  auto find = [&](int x) {
    while (s.parent[x] != x) x = s.parent[x] = s.parent[s.parent[x]];
    return x;
  };
  auto id = [&](int v) { return static_cast<int>(std::lower_bound(s.nodes.begin(), s.nodes.end(), v) - s.nodes.begin()); };
  int components = distinct;
  for (int i = 0; i < m; ++i) {
    const int a = find(id(links[i].first)), b = find(id(links[i].second));
    if (a != b) s.parent[a] = b, --components;
  }
  return components == 1;
}

}  // namespace

MeshReport validate(const SurfaceMesh& mesh) {
  MeshReport r;
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  r.num_vertices = nv;
  r.num_faces = nf;

  // Coordinates: non-finite vertices, bounding box of the others.
  bool any_finite = false;
  std::vector<char> finite(nv, 1);
  for (int i = 0; i < nv; ++i) {
    const Eigen::Vector3d p = mesh.V.row(i).transpose();
    if (!p.allFinite()) {
      finite[i] = 0;
      note(r.non_finite_vertices, r.num_non_finite_vertices, i);
      continue;
    }
    if (!any_finite) r.bbox_min = r.bbox_max = p, any_finite = true;
    r.bbox_min = r.bbox_min.cwiseMin(p);
    r.bbox_max = r.bbox_max.cwiseMax(p);
  }
  r.bbox_diagonal = (r.bbox_max - r.bbox_min).norm();

  // Faces: sizes, degenerate faces, components, half-edges.
  DisjointSets components(nv);
  std::vector<char> referenced(nv, 0);
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(mesh.num_corners());
  std::vector<char> repeated_index(nf, 0);
  std::vector<int> last_face(nv, -1);
  for (int f = 0; f < nf; ++f) {
    const FaceRef face = mesh.face(f);
    ++r.face_sizes[face.size];
    const bool repeated = has_repeated_index(face, f, last_face);
    repeated_index[f] = repeated;
    if (repeated || face.size < 3 || has_zero_area(mesh, face)) note(r.degenerate_faces, r.num_degenerate_faces, f);
    for (int k = 0; k < face.size; ++k) {
      const int a = face[k], b = face[(k + 1) % face.size];
      referenced[a] = 1;
      components.unite(a, face[0]);
      if (a != b) half_edges.push_back({std::min(a, b), std::max(a, b), a < b});
    }
  }

  int referenced_count = 0;
  for (int i = 0; i < nv; ++i) {
    if (!referenced[i]) {
      ++r.num_isolated_vertices;
      continue;
    }
    ++referenced_count;
    if (components.find(i) == i) ++r.num_components;
  }

  // Edges: boundary (1 face), interior (2), non-manifold (3+).
  std::sort(half_edges.begin(), half_edges.end(), [](const HalfEdge& a, const HalfEdge& b) {
    return a.lo != b.lo ? a.lo < b.lo : a.hi < b.hi;
  });
  DisjointSets boundary(nv);
  std::vector<char> on_boundary(nv, 0);
  for (std::size_t i = 0; i < half_edges.size();) {
    std::size_t j = i;
    while (j < half_edges.size() && half_edges[j].lo == half_edges[i].lo && half_edges[j].hi == half_edges[i].hi) ++j;
    const int uses = static_cast<int>(j - i);
    const HalfEdge& e = half_edges[i];
    ++r.num_edges;
    if (uses == 1) {
      ++r.num_boundary_edges;
      boundary.unite(e.lo, e.hi);
      on_boundary[e.lo] = on_boundary[e.hi] = 1;
    } else if (uses == 2) {
      if (half_edges[i].forward == half_edges[i + 1].forward) ++r.num_inconsistent_edges;
    } else {
      if (static_cast<int>(r.non_manifold_edges.size()) < MeshReport::kMaxListed)
        r.non_manifold_edges.emplace_back(e.lo, e.hi);
      ++r.num_non_manifold_edges;
    }
    i = j;
  }
  for (int i = 0; i < nv; ++i)
    if (on_boundary[i] && boundary.find(i) == i) ++r.num_boundary_loops;
  r.consistently_oriented = r.num_inconsistent_edges == 0;

  // Vertices: the link of each vertex must be one path or one cycle. Corners
  // of faces with a repeated index are left out (those faces are reported as
  // degenerate).
  std::vector<int> start(nv + 1, 0);
  for (int f = 0; f < nf; ++f) {
    if (repeated_index[f]) continue;
    const FaceRef face = mesh.face(f);
    for (int v : face) ++start[v + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::pair<int, int>> link_of(start[nv]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int f = 0; f < nf; ++f) {
    if (repeated_index[f]) continue;
    const FaceRef face = mesh.face(f);
    for (int k = 0; k < face.size; ++k)
      link_of[fill[face[k]]++] = {face[(k + face.size - 1) % face.size], face[(k + 1) % face.size]};
  }
  FanScratch scratch;
  for (int v = 0; v < nv; ++v) {
    if (start[v] == start[v + 1]) continue;
    if (!is_single_fan(link_of.data() + start[v], start[v + 1] - start[v], scratch))
      note(r.non_manifold_vertices, r.num_non_manifold_vertices, v);
  }

  // Duplicate vertices: equal positions, the later index is the duplicate.
  std::vector<int> order;
  order.reserve(nv);
  for (int i = 0; i < nv; ++i)
    if (finite[i]) order.push_back(i);
  auto less = [&](int a, int b) {
    for (int k = 0; k < 3; ++k)
      if (mesh.V(a, k) != mesh.V(b, k)) return mesh.V(a, k) < mesh.V(b, k);
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<int> duplicates;
  for (std::size_t i = 1; i < order.size(); ++i)
    if (mesh.V.row(order[i]) == mesh.V.row(order[i - 1])) duplicates.push_back(order[i]);
  std::sort(duplicates.begin(), duplicates.end());
  for (int d : duplicates) note(r.duplicate_vertices, r.num_duplicate_vertices, d);

  r.euler_characteristic = referenced_count - r.num_edges + nf;
  r.closed = nf > 0 && r.num_boundary_edges == 0 && r.num_non_manifold_edges == 0 && r.num_non_manifold_vertices == 0;
  // chi = sum over components (2 - 2 g_c) = 2C - 2g.
  const int twice_genus = 2 * r.num_components - r.euler_characteristic;
  if (r.closed && r.consistently_oriented && twice_genus >= 0 && twice_genus % 2 == 0) r.genus = twice_genus / 2;
  return r;
}

void to_json(nlohmann::json& j, const MeshReport& r) {
  nlohmann::json sizes = nlohmann::json::object();
  for (const auto& [size, count] : r.face_sizes) sizes[std::to_string(size)] = count;
  nlohmann::json nm_edges = nlohmann::json::array();
  for (const auto& e : r.non_manifold_edges) nm_edges.push_back({e.first, e.second});
  j = nlohmann::json{
      {"num_vertices", r.num_vertices},
      {"num_faces", r.num_faces},
      {"num_edges", r.num_edges},
      {"face_sizes", sizes},
      {"num_components", r.num_components},
      {"num_isolated_vertices", r.num_isolated_vertices},
      {"num_boundary_edges", r.num_boundary_edges},
      {"num_boundary_loops", r.num_boundary_loops},
      {"euler_characteristic", r.euler_characteristic},
      {"closed", r.closed},
      {"consistently_oriented", r.consistently_oriented},
      {"num_inconsistent_edges", r.num_inconsistent_edges},
      {"genus", r.genus ? nlohmann::json(*r.genus) : nlohmann::json(nullptr)},
      {"num_non_manifold_edges", r.num_non_manifold_edges},
      {"non_manifold_edges", nm_edges},
      {"num_non_manifold_vertices", r.num_non_manifold_vertices},
      {"non_manifold_vertices", r.non_manifold_vertices},
      {"num_degenerate_faces", r.num_degenerate_faces},
      {"degenerate_faces", r.degenerate_faces},
      {"num_duplicate_vertices", r.num_duplicate_vertices},
      {"duplicate_vertices", r.duplicate_vertices},
      {"num_non_finite_vertices", r.num_non_finite_vertices},
      {"non_finite_vertices", r.non_finite_vertices},
      {"bbox_min", {r.bbox_min.x(), r.bbox_min.y(), r.bbox_min.z()}},
      {"bbox_max", {r.bbox_max.x(), r.bbox_max.y(), r.bbox_max.z()}},
      {"bbox_diagonal", r.bbox_diagonal},
  };
}

namespace {
std::string list(const std::vector<int>& items, int count) {
  std::ostringstream s;
  for (std::size_t i = 0; i < items.size(); ++i) s << (i ? " " : "") << items[i];
  if (count > static_cast<int>(items.size())) s << " ...";
  return s.str();
}
}  // namespace

std::string to_text(const MeshReport& r) {
  std::ostringstream s;
  s.precision(6);
  s << "vertices            " << r.num_vertices;
  if (r.num_isolated_vertices) s << " (" << r.num_isolated_vertices << " not used by any face)";
  s << "\nfaces               " << r.num_faces << " (";
  bool first = true;
  for (const auto& [size, count] : r.face_sizes) {
    s << (first ? "" : ", ") << count << " with " << size << " vertices";
    first = false;
  }
  s << ")\nedges               " << r.num_edges << "\ncomponents          " << r.num_components
    << "\nboundary            ";
  if (r.num_boundary_edges == 0) s << "none";
  else s << r.num_boundary_edges << " edges in " << r.num_boundary_loops << " loop(s)";
  s << "\nEuler characteristic " << r.euler_characteristic << "\nclosed              " << (r.closed ? "yes" : "no")
    << "\ngenus               ";
  if (r.genus) s << *r.genus;
  else s << "n/a (not a closed, oriented manifold)";
  s << "\noriented            "
    << (r.consistently_oriented ? std::string("yes")
                                : "no (" + std::to_string(r.num_inconsistent_edges) + " edges with both faces in the same direction)");
  s << "\nnon-manifold edges  " << r.num_non_manifold_edges;
  if (r.num_non_manifold_edges) {
    s << ":";
    for (const auto& e : r.non_manifold_edges) s << " (" << e.first << "," << e.second << ")";
    if (r.num_non_manifold_edges > static_cast<int>(r.non_manifold_edges.size())) s << " ...";
  }
  auto line = [&](const char* label, int count, const std::vector<int>& items) {
    s << "\n" << label << count;
    if (count) s << ": " << list(items, count);
  };
  line("non-manifold verts  ", r.num_non_manifold_vertices, r.non_manifold_vertices);
  line("degenerate faces    ", r.num_degenerate_faces, r.degenerate_faces);
  line("duplicate vertices  ", r.num_duplicate_vertices, r.duplicate_vertices);
  line("non-finite vertices ", r.num_non_finite_vertices, r.non_finite_vertices);
  s << "\nbounding box        [" << r.bbox_min.x() << ", " << r.bbox_min.y() << ", " << r.bbox_min.z() << "] - ["
    << r.bbox_max.x() << ", " << r.bbox_max.y() << ", " << r.bbox_max.z() << "], diagonal " << r.bbox_diagonal
    << "\n";
  return s.str();
}

namespace {
std::string face_text(const FaceRef& r) {
  std::string s = "(";
  for (int i = 0; i < r.size; ++i) s += (i ? " " : "") + std::to_string(r[i]);
  return s + ")";
}
}  // namespace

void check_isomorphic(const SurfaceMesh& s0, const std::string& name0, const SurfaceMesh& s1,
                      const std::string& name1) {
  if (s0.num_vertices() != s1.num_vertices())
    throw Error(ErrorKind::Mismatch, name1 + " has " + std::to_string(s1.num_vertices()) + " vertices, " + name0 +
                                         " has " + std::to_string(s0.num_vertices()) +
                                         ": the two poses must have the same vertices");
  const int nf = std::min(s0.num_faces(), s1.num_faces());
  for (int f = 0; f < nf; ++f) {
    const FaceRef a = s0.face(f), b = s1.face(f);
    if (a.size != b.size || !std::equal(a.begin(), a.end(), b.begin()))
      throw Error(ErrorKind::Mismatch, "face " + std::to_string(f) + ": " + name0 + " has " + face_text(a) + ", " +
                                           name1 + " has " + face_text(b) +
                                           " (0-based vertex indices): the two poses must have the same faces");
  }
  if (s0.num_faces() != s1.num_faces())
    throw Error(ErrorKind::Mismatch, name1 + " has " + std::to_string(s1.num_faces()) + " faces, " + name0 +
                                         " has " + std::to_string(s0.num_faces()) + " (the first " +
                                         std::to_string(nf) + " are the same)");
}

}  // namespace cagex
