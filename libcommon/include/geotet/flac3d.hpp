// FLAC3D grids from tetrahedral meshes: the ASCII .f3grid of FLAC3D 6, 7 and 9
// (gridpoints, T4 zones, zone groups, T3 faces, face groups) and the older
// FLAC3D 5 .flac3d (gridpoints, zones, zone groups). Format facts: see
// man/mesh2flac3d.1.
//
// Zones are right-handed (det[p1-p0, p2-p0, p3-p0] > 0 on their four
// gridpoints); a negative tetrahedron has its vertices 1 and 2 swapped and a
// flat one is rejected. Face groups are the input surfaces (TetMesh
// triangles by ref) and the outer boundary split into sides the way FLAC3D's
// `zone face skin` does it (classify_skin, mesh_topology.hpp).
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "geotet/progress.hpp"
#include "geotet/tet_mesh.hpp"

namespace geotet {

struct Flac3dOptions {
  std::string slot = "Default";  // slot of the zone groups and the surface face groups
  double break_angle_deg = 45.0;
  bool legacy = false;  // FLAC3D 5 .flac3d: no faces, numbered slots
  std::string producer = std::string("GeoTet ") + GEOTET_VERSION;
  std::string source = "mesh";  // names the input in messages ("model.mesh")
  ProgressCallback progress;    // "writing", by lines written
};

// A group as written: its name, slot and member count.
struct Flac3dGroup {
  std::string name;
  std::string slot;
  std::size_t size = 0;
};

struct Flac3dSummary {
  std::size_t gridpoints = 0;
  std::size_t zones = 0;
  std::size_t faces = 0;
  std::size_t reoriented_zones = 0;  // zones whose vertices 1 and 2 were swapped
  std::size_t unused_vertices = 0;   // input vertices no tetrahedron uses (not written)
  std::vector<Flac3dGroup> zone_groups;
  std::vector<Flac3dGroup> face_groups;  // surfaces first, then the skin sides
  std::vector<std::string> warnings;
  double write_seconds = 0;  // wall time of writing the text; the rest was checks, faces and groups
};

// Writes the grid straight to `out` (nothing is written before every check
// has passed). Throws RejectedError for a mesh FLAC3D cannot take: no
// tetrahedra, a flat zone ("zone 17"), a triangle that is no face of any
// zone, a face of three or more zones.
Flac3dSummary write_flac3d(std::ostream& out, const TetMesh& mesh, const Flac3dOptions& options = {});

}  // namespace geotet
