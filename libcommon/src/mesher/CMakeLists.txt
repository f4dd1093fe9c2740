# geo-mesh's library: the only place CGAL's Mesh_3 headers are compiled
# (mesh_cgal.cpp, one translation unit); the rest needs no Mesh_3.
add_library(geotet_mesher STATIC
  mesher.cpp
  mesh_options.cpp
  hard_places.cpp
  sizing.cpp
  surface_index.cpp
  mesh_cgal.cpp
  improve.cpp
  size_field.cpp
  voxel_locator.cpp
  live_progress.cpp
)
if(NOT TARGET CGAL::TBB_support)
  include(CGAL_TBB_support)
endif()
target_link_libraries(geotet_mesher
  PUBLIC geotet_common
  PRIVATE CGAL::CGAL CGAL::TBB_support)
# The vertex cap (--max-vertices) with CGAL::Parallel_tag needs an exact size of
# the concurrent containers (CGAL's assertion says so; about 3 percent slower).
# tests/CMakeLists.txt sets it too, for the test that builds CGAL's complex.
target_compile_definitions(geotet_mesher PRIVATE CGAL_CONCURRENT_COMPACT_CONTAINER_APPROXIMATE_SIZE=1)
