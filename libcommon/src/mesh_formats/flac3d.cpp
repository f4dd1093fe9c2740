#include "geotet/flac3d.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <map>
#include <utility>

#include "../buffered_writer.hpp"
#include "../mesh_faces.hpp"
#include "geotet/error.hpp"
#include "geotet/mesh_topology.hpp"
#include "geotet/text_reader.hpp"

namespace geotet {

namespace {

using mesh_faces::BoundaryFace;
using mesh_faces::FaceTable;

// The signs, with a flat zone rejected: FLAC3D cannot take one.
std::vector<TetSign> zone_signs(const TetMesh& mesh, const std::string& source) {
  std::vector<TetSign> signs = mesh_faces::tetrahedron_signs(mesh, source);
  const auto flat = std::find(signs.begin(), signs.end(), TetSign::flat);
  if (flat != signs.end()) {
    const std::size_t i = static_cast<std::size_t>(flat - signs.begin());
    const Point& p = mesh.vertices[mesh.tetrahedra[i][0]];
    throw RejectedError(source + ": zone " + std::to_string(i + 1),
                        "the tetrahedron has zero volume (its four vertices, the first at " + std::to_string(p[0]) +
                            " " + std::to_string(p[1]) + " " + std::to_string(p[2]) +
                            ", are coplanar); FLAC3D rejects such zones: remesh, or remove the tetrahedron");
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
                                         const char* fallback, NamedGroups& groups,
                                         std::vector<std::string>& warnings) {
  std::map<int, std::size_t> by_ref;
  for (int ref : refs) by_ref.emplace(ref, 0);
  for (auto& [ref, group] : by_ref) {
    auto it = names.find(ref);
    const std::string name =
        it != names.end() && !it->second.empty() ? it->second : fallback + std::string("_") + std::to_string(ref);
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

Flac3dSummary write_flac3d(std::ostream& out, const TetMesh& mesh, const Flac3dOptions& options) {
  const std::string& source = options.source;
  if (mesh.tetrahedra.empty())
    throw RejectedError(source, "the mesh has no tetrahedra; FLAC3D needs a volume mesh (T4 zones)");
  if (mesh.tetrahedron_refs.size() != mesh.tetrahedra.size() || mesh.triangle_refs.size() != mesh.triangles.size())
    throw Error(source, "internal error: element and reference counts differ");
  const int slot_number = options.legacy ? legacy_slot(options.slot) : 0;
  Flac3dSummary summary;

  // Checks first, so that nothing is written for a mesh that is rejected.
  const std::vector<TetSign> signs = zone_signs(mesh, source);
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
  const auto zone_group_of =
      groups_by_ref(mesh.tetrahedron_refs, mesh.subdomain_names, "subdomain", zone_groups, summary.warnings);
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
    const auto surface_group_of =
        groups_by_ref(mesh.triangle_refs, mesh.surface_names, "surface", surface_groups, summary.warnings);
    std::vector<std::vector<std::uint32_t>> triangles_of(surface_groups.names.size());
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      triangles_of[surface_group_of.at(mesh.triangle_refs[i])].push_back(static_cast<std::uint32_t>(i));
    for (std::size_t g = 0; g < triangles_of.size(); ++g) {
      for (std::uint32_t i : triangles_of[g]) {
        const Triangle& t = mesh.triangles[i];
        const std::size_t entry = table.find(t);
        if (entry == FaceTable::npos) {
          const auto name = mesh.surface_names.find(mesh.triangle_refs[i]);
          throw RejectedError(
              source + ": triangle " + std::to_string(i + 1),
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
    const std::vector<BoundaryFace> boundary = mesh_faces::boundary_faces(mesh, table, signs);
    std::vector<std::uint32_t> side_of;
    sides = mesh_faces::split_skin(mesh, boundary, options.break_angle_deg, &side_of);
    for (const BoundarySide& side : sides) skin_groups.group(side.name);
    for (std::size_t k = 0; k < boundary.size(); ++k)
      skin_groups.members[side_of[k]].push_back(id_of(boundary[k].entry, boundary[k].face.vertices));
    for (auto& members : skin_groups.members) std::sort(members.begin(), members.end());
    summary.faces = face_vertices.size();
  }

  const auto writing = std::chrono::steady_clock::now();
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
  summary.write_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - writing).count();
  return summary;
}

}  // namespace geotet
