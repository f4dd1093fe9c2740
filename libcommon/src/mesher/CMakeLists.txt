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
  mesh_order.cpp
  size_field.cpp
  voxel_locator.cpp
  live_progress.cpp
)
if(NOT TARGET CGAL::TBB_support)
  include(CGAL_TBB_support)
endif()
# CGAL's Mesh_3 as every translation unit that builds its complex must see it
# (one definition of each class): mesh_cgal.cpp and one unit test.
add_library(geotet_cgal_mesh_3 INTERFACE)
target_link_libraries(geotet_cgal_mesh_3 INTERFACE CGAL::CGAL CGAL::TBB_support)
target_compile_definitions(geotet_cgal_mesh_3 INTERFACE
  # The vertex cap (--max-vertices) with CGAL::Parallel_tag needs an exact size
  # of the concurrent containers (CGAL's assertion says so; about 3 percent slower).
  CGAL_CONCURRENT_COMPACT_CONTAINER_APPROXIMATE_SIZE=1
  # The sequential refinement's queues as the parallel one's: lazy, sorted
  # (cgal_adapter.hpp, entry 9).
  CGAL_MESH_3_USE_LAZY_SORTED_REFINEMENT_QUEUE=1)
target_link_libraries(geotet_mesher
  PUBLIC geotet_common
  PRIVATE geotet_cgal_mesh_3)
