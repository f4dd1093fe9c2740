// VTK XML unstructured grids (.vtu) and the surface triangles as PolyData
// (.vtp), through VTK's own readers and writers.
//
// Written grids hold the tetrahedra (right-handed, like FLAC3D zones), an
// Int32 cell array "MaterialIDs" (the subdomain id, as OpenGeoSys expects),
// the subdomain ids and names as field data and, on request, per-cell quality
// metrics. Files are binary and appended, zlib-compressed unless asked
// otherwise (VtkCompression).
//
// Names: field data "SubdomainIds" (Int32, the ids) and "SubdomainNames", an
// Int32 array of one tuple with one component per subdomain: component k holds
// the id and is named by the subdomain's name (VTK's ComponentName attribute).
// VTK and ParaView read the names back; meshio 5, which fails on any file with
// a VTK string array, reads the file and sees the ids.
#pragma once

#include <string>
#include <vector>

#include "geotet/mesh_format.hpp"
#include "geotet/tet_mesh.hpp"

namespace geotet {

// A per-tetrahedron cell array written beside MaterialIDs (Float64).
struct CellArray {
  std::string name;
  std::vector<double> values;  // one per tetrahedron
};

// How VTK compresses the appended data. VTK's default, zlib at level 5,
// takes most of the time of writing a .vtu: 2.3 s of mesh2vtu's 3.1 s for the
// 135 MB of data of the 2.7M-tetrahedron bench box, on one core. zlib at level
// 1 gives about the same size in half the time, lz4 files 2.5 times larger in
// 30 percent of it; lzma the smallest files, slowest by far
// (bench/results/convert-2026-12-21-2ca86cd.md). VTK and ParaView read all
// four; meshio 5 reads all but lz4.
struct VtkCompression {
  enum Method { zlib, lz4, lzma, none } method = zlib;
  int level = 5;  // 1 (fastest) to 9 (smallest); ignored without compression
};

struct VtuWriteOptions {
  // Write the "SubdomainNames" array; "SubdomainIds" is written either way.
  bool names = true;
  std::vector<CellArray> cell_arrays;
  VtkCompression compression;
  ProgressCallback progress;  // "writing", from VTK's progress events
};

struct VtuSummary {
  std::size_t points = 0;
  std::size_t cells = 0;
  std::size_t reoriented_cells = 0;
  std::size_t flat_cells = 0;         // kept (VTK can show them), but worth a warning
  std::vector<std::string> warnings;  // names that XML cannot carry as they are
};

// Writes the tetrahedra of `mesh` to the file `path` (a temporary path of an
// AtomicOutput, typically). Throws Error when VTK cannot write it.
VtuSummary write_vtu(const std::string& path, const TetMesh& mesh, const VtuWriteOptions& options = {});

struct VtpSummary {
  std::size_t points = 0;
  std::size_t triangles = 0;
  bool from_skin = false;  // the mesh had no triangles: the skin sides were written
  std::vector<std::string> warnings;
};

// The mesh's surface triangles (boundary and interfaces) as PolyData with an
// Int32 cell array "SurfaceIDs" (the triangle ref) and field data
// "SurfaceNames"/"SurfaceIds" (laid out like the subdomains'). A mesh without triangles gets its boundary,
// one id per skin side (classify_skin) named by the side.
VtpSummary write_surfaces_vtp(const std::string& path, const TetMesh& mesh, bool names = true,
                              double break_angle_deg = 45.0, const VtkCompression& compression = {});

// A .vtu (`content` is the whole file). Tetrahedra and triangles are kept
// (quadratic ones by their corners), vertex and line cells skipped, other
// cells rejected. The ref comes from a MaterialIDs-like integer cell array
// ("MaterialIDs", "medit:ref", "gmsh:physical", "CellEntityIds",
// "SubdomainIds", ...); names from "SubdomainNames"/"SurfaceNames" field data
// (the layout above, or a string array beside "SubdomainIds"/"SurfaceIds").
TetMesh read_vtu(const std::string& content, const std::string& label, const MeshReadOptions& options = {},
                 MeshReadReport* report = nullptr);

}  // namespace geotet
