#include "geotet/flac3d.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <numeric>
#include <utility>

#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "geotet/text_reader.hpp"
#include "buffered_writer.hpp"

namespace geotet {

TetSign tetrahedron_sign(const TetMesh& mesh, const Tetrahedron& t) {
  const Point& p0 = mesh.vertices[t[0]];
  const Point a = mesh.vertices[t[1]] - p0, b = mesh.vertices[t[2]] - p0, c = mesh.vertices[t[3]] - p0;
  const double det = dot(a, cross(b, c));
  // Relative to Hadamard's bound |det| <= |a||b||c|, compared in squares.
  if (det * det <= 1e-26 * dot(a, a) * dot(b, b) * dot(c, c)) return TetSign::flat;
  return det > 0 ? TetSign::positive : TetSign::negative;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// The face of tetrahedron t opposite local vertex f, wound outward.
Triangle outward_face(const Tetrahedron& t, int f, TetSign sign) {
  static constexpr int kPositive[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  const int* k = kPositive[f];
  if (sign == TetSign::negative) return {t[k[0]], t[k[2]], t[k[1]]};
  return {t[k[0]], t[k[1]], t[k[2]]};
}

using FaceKey = std::array<std::uint32_t, 3>;

FaceKey sorted_key(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return {a, b, c};
}

// Element-wise (std::array's operators go through memcmp, a third of the run time).
bool same_key(const FaceKey& x, const FaceKey& y) { return x[0] == y[0] && x[1] == y[1] && x[2] == y[2]; }
bool key_less(const FaceKey& x, const FaceKey& y) {
  if (x[0] != y[0]) return x[0] < y[0];
  if (x[1] != y[1]) return x[1] < y[1];
  return x[2] < y[2];
}

// Every face of every tetrahedron, sorted by its vertex set, so that the uses
// of one face are adjacent: a face used once is on the boundary.
class FaceTable {
 public:
  struct Entry {
    FaceKey key;
    std::uint32_t code;  // tetrahedron * 4 + local face (the vertex opposite)
  };

  FaceTable(const TetMesh& mesh, const std::string& source) {
    entries_.reserve(mesh.tetrahedra.size() * 4);
    for (std::size_t i = 0; i < mesh.tetrahedra.size(); ++i) {
      const Tetrahedron& t = mesh.tetrahedra[i];
      for (int f = 0; f < 4; ++f) {
        const Triangle tri = outward_face(t, f, TetSign::positive);
        entries_.push_back({sorted_key(tri[0], tri[1], tri[2]), static_cast<std::uint32_t>(i * 4 + f)});
      }
    }
    std::sort(entries_.begin(), entries_.end(), [](const Entry& x, const Entry& y) {
      return !same_key(x.key, y.key) ? key_less(x.key, y.key) : x.code < y.code;
    });
    for (std::size_t i = 0; i < entries_.size();) {
      const std::size_t n = uses(i);
      if (n > 2) {
        std::string zones;
        for (std::size_t k = 0; k < n && k < 4; ++k) zones += (k ? ", " : "") + std::to_string(entries_[i + k].code / 4 + 1);
        throw RejectedError(source + ": zones " + zones,
                            "these " + std::to_string(n) +
                                " tetrahedra share one face; a valid mesh has at most two tetrahedra on a face "
                                "(are there duplicate or overlapping tetrahedra?)");
      }
      i += n;
    }
  }

  const std::vector<Entry>& entries() const { return entries_; }
  // How many entries from i on share entries_[i]'s key (i is the first of them).
  std::size_t uses(std::size_t i) const {
    std::size_t j = i + 1;
    while (j < entries_.size() && same_key(entries_[j].key, entries_[i].key)) ++j;
    return j - i;
  }
  // The first entry of the face with these vertices, or npos.
  std::size_t find(const Triangle& t) const {
    const FaceKey key = sorted_key(t[0], t[1], t[2]);
    auto it = std::lower_bound(entries_.begin(), entries_.end(), key,
                               [](const Entry& e, const FaceKey& k) { return key_less(e.key, k); });
    if (it == entries_.end() || !same_key(it->key, key)) return npos;
    return static_cast<std::size_t>(it - entries_.begin());
  }
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

 private:
  std::vector<Entry> entries_;
};

const char* direction_name(const Point& n) {
  const double ax = std::abs(n[0]), ay = std::abs(n[1]), az = std::abs(n[2]);
  if (ax > ay && ax > az) return n[0] > 0 ? "East" : "West";
  if (ay > az) return n[1] > 0 ? "North" : "South";
  return n[2] >= 0 ? "Top" : "Bottom";
}

// The boundary faces of the table (faces used once), in tetrahedron order,
// each with its entry index so callers can find it in the table.
struct BoundaryFace {
  SkinFace face;
  std::size_t entry;
};

std::vector<BoundaryFace> boundary_faces(const TetMesh& mesh, const FaceTable& table, const std::vector<TetSign>& signs) {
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
    return a.face.tetrahedron != b.face.tetrahedron ? a.face.tetrahedron < b.face.tetrahedron : a.face.face < b.face.face;
  });
  return faces;
}

// Splits the boundary faces into sides; side_of[k] is the side of faces[k].
std::vector<BoundarySide> split_skin(const TetMesh& mesh, const std::vector<BoundaryFace>& faces, double break_angle_deg,
                                     std::vector<std::uint32_t>* side_of = nullptr) {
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
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return sides[a].area > sides[b].area; });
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

std::vector<TetSign> signs_of(const TetMesh& mesh, const std::string& source, bool reject_flat) {
  std::vector<TetSign> signs(mesh.tetrahedra.size());
  for (std::size_t i = 0; i < mesh.tetrahedra.size(); ++i) {
    const Tetrahedron& t = mesh.tetrahedra[i];
    for (std::uint32_t v : t)
      if (v >= mesh.vertices.size())
        throw RejectedError(source + ": zone " + std::to_string(i + 1),
                            "refers to vertex " + std::to_string(v + 1) + ", the mesh has " +
                                std::to_string(mesh.vertices.size()));
    signs[i] = tetrahedron_sign(mesh, t);
    if (signs[i] == TetSign::flat && reject_flat) {
      const Point& p = mesh.vertices[t[0]];
      throw RejectedError(source + ": zone " + std::to_string(i + 1),
                          "the tetrahedron has zero volume (its four vertices, the first at " + std::to_string(p[0]) +
                              " " + std::to_string(p[1]) + " " + std::to_string(p[2]) +
                              ", are coplanar); FLAC3D rejects such zones: remesh, or remove the tetrahedron");
    }
  }
  return signs;
}

// Ids 20 a line, each line starting with a blank, no blank lines.
void write_id_list(BufferedWriter& w, const std::vector<std::uint32_t>& ids) {
  for (std::size_t i = 0; i < ids.size(); ++i) {
    w << ' ';
    w.number(ids[i]);
    if (i % 20 == 19 || i + 1 == ids.size()) w << '\n';
  }
}

// A group name FLAC3D and meshio can read inside double quotes.
std::string group_name(const std::string& name, std::vector<std::string>& warnings) {
  std::string clean = name;
  for (char& c : clean)
    if (c == '"' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '_';
  if (clean.empty()) clean = "_";
  if (clean != name) warnings.push_back("group name " + quote(name) + " written as " + quote(clean));
  return clean;
}

// Groups keyed by name, in order of first appearance; members as pushed.
struct NamedGroups {
  std::vector<std::string> names;
  std::vector<std::vector<std::uint32_t>> members;
  std::map<std::string, std::size_t> index;

  std::size_t group(const std::string& name) {
    auto [it, inserted] = index.emplace(name, names.size());
    if (inserted) {
      names.push_back(name);
      members.emplace_back();
    }
    return it->second;
  }
};

// For each ref, the index of its group in `groups` (names from `names`, else
// "<fallback>_<ref>"), groups ordered by smallest ref.
std::map<int, std::size_t> groups_by_ref(const std::vector<int>& refs, const std::map<int, std::string>& names,
                                         const char* fallback, NamedGroups& groups, std::vector<std::string>& warnings) {
  std::map<int, std::size_t> by_ref;
  for (int ref : refs) by_ref.emplace(ref, 0);
  for (auto& [ref, group] : by_ref) {
    auto it = names.find(ref);
    const std::string name = it != names.end() && !it->second.empty() ? it->second : fallback + std::string("_") + std::to_string(ref);
    group = groups.group(group_name(name, warnings));
  }
  return by_ref;
}

int legacy_slot(const std::string& slot) {
  if (slot == "Default") return 1;
  int value = 0;
  auto [end, ec] = std::from_chars(slot.data(), slot.data() + slot.size(), value);
  if (ec != std::errc() || end != slot.data() + slot.size() || value < 1 || value > 128)
    throw Error("--slot", "FLAC3D 5 slots are numbers from 1 to 128 (\"Default\" is slot 1), not " + quote(slot));
  return value;
}

void write_groups(BufferedWriter& w, const char* keyword, const NamedGroups& groups, const std::string& slot_text,
                  std::vector<Flac3dGroup>& summary, const std::string& summary_slot) {
  for (std::size_t g = 0; g < groups.names.size(); ++g) {
    if (groups.members[g].empty()) continue;  // never an empty group (meshio cannot read one)
    w << keyword << " \"" << groups.names[g] << "\" SLOT " << slot_text << '\n';
    write_id_list(w, groups.members[g]);
    summary.push_back({groups.names[g], summary_slot, groups.members[g].size()});
  }
}

}  // namespace

std::vector<BoundarySide> classify_skin(const TetMesh& mesh, double break_angle_deg) {
  const std::vector<TetSign> signs = signs_of(mesh, "mesh", false);
  const FaceTable table(mesh, "mesh");
  return split_skin(mesh, boundary_faces(mesh, table, signs), break_angle_deg);
}

Flac3dSummary write_flac3d(std::ostream& out, const TetMesh& mesh, const Flac3dOptions& options) {
  const std::string& source = options.source;
  if (mesh.tetrahedra.empty())
    throw RejectedError(source, "the mesh has no tetrahedra; FLAC3D needs a volume mesh (T4 zones)");
  if (mesh.tetrahedron_refs.size() != mesh.tetrahedra.size() || mesh.triangle_refs.size() != mesh.triangles.size())
    throw Error(source, "internal error: element and reference counts differ");
  const int slot_number = options.legacy ? legacy_slot(options.slot) : 0;
  Flac3dSummary summary;

  // Checks first, so that nothing is written for a mesh that is rejected.
  const std::vector<TetSign> signs = signs_of(mesh, source, true);
  summary.reoriented_zones = static_cast<std::size_t>(std::count(signs.begin(), signs.end(), TetSign::negative));

  // Gridpoint ids: the used vertices, in input order.
  std::vector<std::uint32_t> gridpoint(mesh.vertices.size(), 0);
  for (const Tetrahedron& t : mesh.tetrahedra)
    for (std::uint32_t v : t) gridpoint[v] = 1;
  std::uint32_t next_gridpoint = 0;
  for (std::uint32_t& g : gridpoint)
    if (g) g = ++next_gridpoint;
  summary.gridpoints = next_gridpoint;
  summary.unused_vertices = mesh.vertices.size() - next_gridpoint;
  summary.zones = mesh.tetrahedra.size();

  NamedGroups zone_groups;
  const auto zone_group_of = groups_by_ref(mesh.tetrahedron_refs, mesh.subdomain_names, "subdomain", zone_groups, summary.warnings);
  for (std::size_t i = 0; i < mesh.tetrahedra.size(); ++i)
    zone_groups.members[zone_group_of.at(mesh.tetrahedron_refs[i])].push_back(static_cast<std::uint32_t>(i + 1));

  // Faces: the input surfaces' triangles, then the skin; a face in several
  // groups is one F record.
  NamedGroups surface_groups, skin_groups;
  std::vector<Triangle> face_vertices;  // by F id - 1
  std::vector<BoundarySide> sides;
  if (!options.legacy) {
    const FaceTable table(mesh, source);
    std::vector<std::uint32_t> face_id(table.entries().size(), 0);
    auto id_of = [&](std::size_t entry, const Triangle& vertices) {
      if (face_id[entry] == 0) {
        face_vertices.push_back(vertices);
        face_id[entry] = static_cast<std::uint32_t>(face_vertices.size());
      }
      return face_id[entry];
    };
    const auto surface_group_of = groups_by_ref(mesh.triangle_refs, mesh.surface_names, "surface", surface_groups, summary.warnings);
    std::vector<std::vector<std::uint32_t>> triangles_of(surface_groups.names.size());
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      triangles_of[surface_group_of.at(mesh.triangle_refs[i])].push_back(static_cast<std::uint32_t>(i));
    for (std::size_t g = 0; g < triangles_of.size(); ++g) {
      for (std::uint32_t i : triangles_of[g]) {
        const Triangle& t = mesh.triangles[i];
        const std::size_t entry = table.find(t);
        if (entry == FaceTable::npos) {
          const auto name = mesh.surface_names.find(mesh.triangle_refs[i]);
          throw RejectedError(source + ": triangle " + std::to_string(i + 1),
                              "the triangle (vertices " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
                                  std::to_string(t[2] + 1) + ", surface " +
                                  (name != mesh.surface_names.end() ? quote(name->second) : std::to_string(mesh.triangle_refs[i])) +
                                  ") is not a face of any tetrahedron; FLAC3D face groups must be zone faces "
                                  "(was the mesh's surface triangulation changed after meshing?)");
        }
        surface_groups.members[g].push_back(id_of(entry, t));
      }
      std::sort(surface_groups.members[g].begin(), surface_groups.members[g].end());
      surface_groups.members[g].erase(std::unique(surface_groups.members[g].begin(), surface_groups.members[g].end()),
                                      surface_groups.members[g].end());
    }
    const std::vector<BoundaryFace> boundary = boundary_faces(mesh, table, signs);
    std::vector<std::uint32_t> side_of;
    sides = split_skin(mesh, boundary, options.break_angle_deg, &side_of);
    for (const BoundarySide& side : sides) skin_groups.group(side.name);
    for (std::size_t k = 0; k < boundary.size(); ++k)
      skin_groups.members[side_of[k]].push_back(id_of(boundary[k].entry, boundary[k].face.vertices));
    for (auto& members : skin_groups.members) std::sort(members.begin(), members.end());
    summary.faces = face_vertices.size();
  }

  BufferedWriter w(out);
  ThrottledProgress shown(options.progress, "writing");
  const std::size_t lines = mesh.vertices.size() + mesh.tetrahedra.size() + face_vertices.size();
  std::size_t written = 0;
  w << "* FLAC3D " << (options.legacy ? "5 " : "") << "grid produced by " << options.producer << '\n';
  w << "* GRIDPOINTS\n";
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!gridpoint[v]) continue;
    const Point& p = mesh.vertices[v];
    w << "G ";
    w.number(gridpoint[v]) << ' ';
    w.real(p[0]) << ' ';
    w.real(p[1]) << ' ';
    w.real(p[2]) << '\n';
    w.maybe_flush();
    shown.update(++written, lines);
  }
  w << "* ZONES\n";
  for (std::size_t i = 0; i < mesh.tetrahedra.size(); ++i) {
    const Tetrahedron t = right_handed(mesh.tetrahedra[i], signs[i]);
    w << "Z T4 ";
    w.number(i + 1);
    for (std::uint32_t v : t) w << ' ', w.number(gridpoint[v]);
    w << '\n';
    w.maybe_flush();
    shown.update(++written, lines);
  }
  const std::string slot = group_name(options.slot, summary.warnings);
  const std::string zone_slot = options.legacy ? std::to_string(slot_number) : "\"" + slot + "\"";
  w << (options.legacy ? "* GROUPS\n" : "* ZONE GROUPS\n");
  write_groups(w, "ZGROUP", zone_groups, zone_slot, summary.zone_groups, slot);
  if (!options.legacy) {
    w << "* FACES\n";
    for (std::size_t f = 0; f < face_vertices.size(); ++f) {
      w << "F T3 ";
      w.number(f + 1);
      for (std::uint32_t v : face_vertices[f]) w << ' ', w.number(gridpoint[v]);
      w << '\n';
      w.maybe_flush();
      shown.update(++written, lines);
    }
    w << "* FACE GROUPS\n";
    write_groups(w, "FGROUP", surface_groups, zone_slot, summary.face_groups, slot);
    write_groups(w, "FGROUP", skin_groups, "\"Skin\"", summary.face_groups, "Skin");
  }
  w.flush();
  return summary;
}

}  // namespace geotet
