// Checks a VTK file before VTK reads it. VTK trusts the sizes a file declares:
// it allocates (and often fills) what they ask for before it reads the data,
// and VTK 9.1's legacy reader crashes after a cell list or an allocation that
// fails. So the declared sizes are checked against the file's size and
// max_elements first, and legacy cell lists against their own declarations,
// each failure a ParseError at "file:line". Used by the VTK readers
// (vtk_polydata.cpp, mesh_formats/vtu.cpp); the checks are in vtk_size_checks.cpp.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace geotet::formats {

// An XML file (.vtp, .vtu): each Piece's counts, each array's size, the
// blocks of compressed arrays and the connectivity lengths.
void check_xml_vtk_sizes(const std::string& content, const std::string& label, std::size_t max_elements);
// A legacy file (.vtk): every count of the geometry and attribute sections,
// and before version 5 each cell list whole and well formed.
void check_legacy_vtk_sizes(std::string_view content, const std::string& label, std::size_t max_elements);

}  // namespace geotet::formats
