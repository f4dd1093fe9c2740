#include "geotet/mesh_topology.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <utility>

#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "mesh_faces.hpp"

namespace geotet {

TetSign tetrahedron_sign(const TetMesh& mesh, const Tetrahedron& t) {
  const Point& p0 = mesh.vertices[t[0]];
  const Point a = mesh.vertices[t[1]] - p0, b = mesh.vertices[t[2]] - p0, c = mesh.vertices[t[3]] - p0;
  const double det = dot(a, cross(b, c));
  // Relative to Hadamard's bound |det| <= |a||b||c|, compared in squares.
  if (det * det <= 1e-26 * dot(a, a) * dot(b, b) * dot(c, c)) return TetSign::flat;
  return det > 0 ? TetSign::positive : TetSign::negative;
}

namespace mesh_faces {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The face of tetrahedron t opposite local vertex f, wound outward.
Triangle outward_face(const Tetrahedron& t, int f, TetSign sign) {
  static constexpr int kPositive[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  const int* k = kPositive[f];
  if (sign == TetSign::negative) return {t[k[0]], t[k[2]], t[k[1]]};
  return {t[k[0]], t[k[1]], t[k[2]]};
}

const char* direction_name(const Point& n) {
  const double ax = std::abs(n[0]), ay = std::abs(n[1]), az = std::abs(n[2]);
  if (ax > ay && ax > az) return n[0] > 0 ? "East" : "West";
  if (ay > az) return n[1] > 0 ? "North" : "South";
  return n[2] >= 0 ? "Top" : "Bottom";
}

}  // namespace

FaceTable::FaceTable(const TetMesh& mesh, const std::string& source) {
  // A counting sort on the smallest vertex, then a sort of each bucket (a few
  // dozen faces): the order of one std::sort of all the entries, which took a
  // third of mesh2flac3d's time (1.0 s for the 11M entries of a 2.7M-tetrahedron
  // mesh against 0.2 s).
  auto key_of = [&](std::size_t i, int f) {
    const Triangle tri = outward_face(mesh.tetrahedra[i], f, TetSign::positive);
    return sorted_key(tri[0], tri[1], tri[2]);
  };
  std::uint32_t top = 0;
  for (const Tetrahedron& t : mesh.tetrahedra)
    for (std::uint32_t v : t) top = std::max(top, v);
  // end[k]: first the count of bucket k - 1, then where bucket k starts, and
  // after the scatter where it ends.
  std::vector<std::size_t> end(mesh.tetrahedra.empty() ? 1 : std::size_t{top} + 2, 0);
  for (std::size_t i = 0; i < mesh.tetrahedra.size(); ++i)
    for (int f = 0; f < 4; ++f) ++end[key_of(i, f)[0] + 1];
  for (std::size_t k = 1; k < end.size(); ++k) end[k] += end[k - 1];
  entries_.resize(mesh.tetrahedra.size() * 4);
  for (std::size_t i = 0; i < mesh.tetrahedra.size(); ++i)
    for (int f = 0; f < 4; ++f) {
      const FaceKey key = key_of(i, f);
      entries_[end[key[0]]++] = {key, static_cast<std::uint32_t>(i * 4 + f)};
    }
  for (std::size_t k = 0, first = 0; k + 1 < end.size(); first = end[k++])
    std::sort(entries_.begin() + static_cast<std::ptrdiff_t>(first),
              entries_.begin() + static_cast<std::ptrdiff_t>(end[k]), [](const Entry& x, const Entry& y) {
                return !same_key(x.key, y.key) ? key_less(x.key, y.key) : x.code < y.code;
              });
  for (std::size_t i = 0; i < entries_.size();) {
    const std::size_t n = uses(i);
    if (n > 2) {
      std::string zones;
      for (std::size_t k = 0; k < n && k < 4; ++k)
        zones += (k ? ", " : "") + std::to_string(entries_[i + k].code / 4 + 1);
      throw RejectedError(source + ": zones " + zones,
                          "these " + std::to_string(n) +
                              " tetrahedra share one face; a valid mesh has at most two tetrahedra on a face "
                              "(are there duplicate or overlapping tetrahedra?)");
    }
    i += n;
  }
}

std::vector<TetSign> tetrahedron_signs(const TetMesh& mesh, const std::string& source) {
  std::vector<TetSign> signs(mesh.tetrahedra.size());
  for (std::size_t i = 0; i < mesh.tetrahedra.size(); ++i) {
    const Tetrahedron& t = mesh.tetrahedra[i];
    for (std::uint32_t v : t)
      if (v >= mesh.vertices.size())
        throw RejectedError(
            source + ": zone " + std::to_string(i + 1),
            "refers to vertex " + std::to_string(v + 1) + ", the mesh has " + std::to_string(mesh.vertices.size()));
    signs[i] = tetrahedron_sign(mesh, t);
  }
  return signs;
}

std::vector<BoundaryFace> boundary_faces(const TetMesh& mesh, const FaceTable& table,
                                         const std::vector<TetSign>& signs) {
  std::vector<BoundaryFace> faces;
  const auto& entries = table.entries();
  for (std::size_t i = 0; i < entries.size();) {
    const std::size_t n = table.uses(i);
    if (n == 1) {
      const std::uint32_t tet = entries[i].code / 4;
      const int f = static_cast<int>(entries[i].code % 4);
      faces.push_back({{tet, static_cast<std::uint8_t>(f), outward_face(mesh.tetrahedra[tet], f, signs[tet])}, i});
    }
    i += n;
  }
  std::sort(faces.begin(), faces.end(), [](const BoundaryFace& a, const BoundaryFace& b) {
    return a.face.tetrahedron != b.face.tetrahedron ? a.face.tetrahedron < b.face.tetrahedron
                                                    : a.face.face < b.face.face;
  });
  return faces;
}

std::vector<BoundarySide> split_skin(const TetMesh& mesh, const std::vector<BoundaryFace>& faces,
                                     double break_angle_deg, std::vector<std::uint32_t>* side_of) {
  std::vector<Point> normals(faces.size());
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const Triangle& t = faces[k].face.vertices;
    normals[k] = area_normal(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
  }
  // Edges of the boundary faces, sorted so the uses of one edge are adjacent.
  struct EdgeUse {
    std::uint32_t lo, hi, face;
  };
  std::vector<EdgeUse> edges;
  edges.reserve(faces.size() * 3);
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const Triangle& t = faces[k].face.vertices;
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = t[e], b = t[(e + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), static_cast<std::uint32_t>(k)});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.face < y.face;
  });
  // Faces joined across an edge: at most one neighbour per edge of a face.
  constexpr std::uint32_t kNone = static_cast<std::uint32_t>(-1);
  const double cos_break = std::cos(std::clamp(break_angle_deg, 0.0, 180.0) * kPi / 180.0);
  std::vector<std::array<std::uint32_t, 3>> joined(faces.size(), {kNone, kNone, kNone});
  auto link = [&](std::uint32_t a, std::uint32_t b) {
    for (std::uint32_t& slot : joined[a])
      if (slot == kNone) {
        slot = b;
        return;
      }
  };
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    // Only a manifold boundary edge joins; where more faces meet, the sides break.
    if (j - i == 2) {
      const std::uint32_t a = edges[i].face, b = edges[i + 1].face;
      if (dot(normals[a], normals[b]) > cos_break * norm(normals[a]) * norm(normals[b])) link(a, b), link(b, a);
    }
    i = j;
  }
  // Flood fill from each face not reached yet, in face order.
  std::vector<std::uint32_t> assigned(faces.size(), kNone);
  std::vector<BoundarySide> sides;
  std::vector<std::uint32_t> stack;
  for (std::uint32_t start = 0; start < faces.size(); ++start) {
    if (assigned[start] != kNone) continue;
    const auto side = static_cast<std::uint32_t>(sides.size());
    sides.emplace_back();
    assigned[start] = side;
    stack.assign(1, start);
    while (!stack.empty()) {
      const std::uint32_t f = stack.back();
      stack.pop_back();
      for (std::uint32_t g : joined[f])
        if (g != kNone && assigned[g] == kNone) assigned[g] = side, stack.push_back(g);
    }
  }
  for (std::size_t k = 0; k < faces.size(); ++k) {
    BoundarySide& side = sides[assigned[k]];
    side.faces.push_back(faces[k].face);
    side.normal = side.normal + normals[k];
    side.area += 0.5 * norm(normals[k]);
  }
  // Sides by decreasing area (stable: ties keep the order of their first face).
  std::vector<std::uint32_t> order(sides.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return sides[a].area > sides[b].area; });
  std::vector<BoundarySide> sorted;
  std::vector<std::uint32_t> new_index(sides.size());
  std::map<std::string, int> used_names;
  for (std::uint32_t old : order) {
    new_index[old] = static_cast<std::uint32_t>(sorted.size());
    BoundarySide side = std::move(sides[old]);
    const std::string base = direction_name(side.normal);
    const int count = ++used_names[base];
    side.name = count == 1 ? base : base + std::to_string(count);
    const double length = norm(side.normal);
    if (length > 0) side.normal = (1.0 / length) * side.normal;
    sorted.push_back(std::move(side));
  }
  if (side_of) {
    side_of->resize(faces.size());
    for (std::size_t k = 0; k < faces.size(); ++k) (*side_of)[k] = new_index[assigned[k]];
  }
  return sorted;
}

}  // namespace mesh_faces

std::vector<BoundarySide> classify_skin(const TetMesh& mesh, double break_angle_deg) {
  const std::vector<TetSign> signs = mesh_faces::tetrahedron_signs(mesh, "mesh");
  const mesh_faces::FaceTable table(mesh, "mesh");
  return mesh_faces::split_skin(mesh, mesh_faces::boundary_faces(mesh, table, signs), break_angle_deg);
}

}  // namespace geotet
