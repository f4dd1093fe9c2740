# Unit tests (GoogleTest, in-process) and end-to-end tests (the built binaries on real files).
file(GLOB GEOTET_UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(geotet_unit_tests ${GEOTET_UNIT_SOURCES})
target_link_libraries(geotet_unit_tests PRIVATE geotet_common CGAL::CGAL GTest::gtest GTest::gtest_main)
# Where the tests find the project's files and the optional shared models.
set(GEOTET_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder with the shared real models (optional)")
target_compile_definitions(geotet_unit_tests PRIVATE
  GEOTET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GEOTET_SHARED_DATA="${GEOTET_SHARED_DATA}")
include(GoogleTest)
gtest_discover_tests(geotet_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_subdirectory(e2e)

# Every tool's man page documents exactly the options its --help lists.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
get_property(GEOTET_TOOLS GLOBAL PROPERTY GEOTET_TOOLS)
foreach(tool ${GEOTET_TOOLS})
  add_test(NAME man.${tool}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_manpage.py $<TARGET_FILE:${tool}> ${PROJECT_SOURCE_DIR}/man/${tool}.1)
  set_tests_properties(man.${tool} PROPERTIES LABELS man)
endforeach()
add_subdirectory(soak)
# The tree follows .clang-format.
add_test(NAME style.clang_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(style.clang_format PROPERTIES LABELS style SKIP_RETURN_CODE 77)
# docs/RELIABILITY.md's table of malformed inputs is the folder's.
add_test(NAME docs.regression_table COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/regression_table.py --check)
set_tests_properties(docs.regression_table PROPERTIES LABELS docs)
target_compile_definitions(geotet_unit_tests PRIVATE GEOTET_MAKE_TESTDATA="$<TARGET_FILE:geotet-make-testdata>")
add_dependencies(geotet_unit_tests geotet-make-testdata)
target_link_libraries(geotet_unit_tests PRIVATE geotet_mesher)
# test_ball_placement_cgal.cpp builds CGAL's complex as mesh_cgal.cpp does:
# the same TBB support and settings (one definition of each class).
target_link_libraries(geotet_unit_tests PRIVATE geotet_cgal_mesh_3)
# The mesher's internal pieces that have unit tests of their own (mesher/voxel_locator.hpp).
target_include_directories(geotet_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/libcommon/src)
find_package(VTK COMPONENTS FiltersVerdict)
target_link_libraries(geotet_unit_tests PRIVATE VTK::FiltersVerdict VTK::CommonDataModel)
