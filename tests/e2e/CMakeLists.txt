# End-to-end tests: shell scripts that run the built tools on real files and
# check what they print and write. Each script gets the folder of the built
# tools, the source tree and the shared data folder.
file(GLOB GEOTET_E2E_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.sh)
# Sanitized meshing is about ten times slower (the RING pipeline takes over 600 s then).
if(GEOTET_SANITIZE)
  set(GEOTET_E2E_TIMEOUT 3600)
else()
  set(GEOTET_E2E_TIMEOUT 600)
endif()
foreach(script ${GEOTET_E2E_SCRIPTS})
  get_filename_component(name ${script} NAME_WE)
  if(name STREQUAL "lib")
    continue()
  endif()
  add_test(NAME e2e.${name}
    COMMAND bash ${script} ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR} ${GEOTET_SHARED_DATA})
  set_tests_properties(e2e.${name} PROPERTIES LABELS e2e SKIP_RETURN_CODE 77 TIMEOUT ${GEOTET_E2E_TIMEOUT})
endforeach()
