# libcommon: everything the tools do, so that it is testable in-process.
# The CGAL Mesh_3 headers are confined to src/mesher/ (one translation unit).
add_library(geotet_common STATIC
  src/model.cpp
  src/text_reader.cpp
  src/geometry.cpp
  src/topology.cpp
  src/orient.cpp
  src/validate.cpp
  src/validate_report.cpp
  src/spatial.cpp
  src/label.cpp
  src/model_io.cpp
  src/atomic_output.cpp
  src/tool.cpp
  src/text_format.cpp
  src/json_writer.cpp
  src/cli_io.cpp
  src/mesh_topology.cpp
  src/quality.cpp
  src/quality_requirements.cpp
  src/quality_report.cpp
  src/quality_svg.cpp
  src/fidelity.cpp
  src/fidelity_surfaces.cpp
  src/conform/conform.cpp
  src/conform/cells.cpp
  src/conform/conform_report.cpp
  src/conform/clean.cpp
  src/conform/extend.cpp
  src/conform/intersect_cgal.cpp
  src/conform/trim.cpp
  src/conform/walls_cgal.cpp
  src/formats/gocad.cpp
  src/formats/off.cpp
  src/formats/obj.cpp
  src/formats/stl.cpp
  src/formats/ply.cpp
  src/formats/vtk_polydata.cpp
  src/formats/vtk_size_checks.cpp
  src/mesh_formats/mesh_format.cpp
  src/mesh_formats/medit.cpp
  src/mesh_formats/gmsh.cpp
  src/mesh_formats/vtu.cpp
  src/mesh_formats/flac3d.cpp
  src/mesh_formats/mesh_io.cpp
)
target_include_directories(geotet_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(geotet_common PUBLIC GEOTET_VERSION="${PROJECT_VERSION}")
target_link_libraries(geotet_common
  PUBLIC CLI11::CLI11
  PRIVATE CGAL::CGAL TBB::tbb VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOLegacy)

add_subdirectory(src/mesher)
