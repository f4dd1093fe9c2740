# One folder per tool, each a thin main over libcommon. geotet_add_tool()
# records the tool so that tests/ can check its man page, and installs it
# with its man page and its bash completion (one script, completion.bash,
# under every tool's name, where bash-completion looks for it on demand).
function(geotet_add_tool name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE geotet_common)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES ${PROJECT_SOURCE_DIR}/man/${name}.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  install(FILES ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/completion.bash
          DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME ${name})
  set_property(GLOBAL APPEND PROPERTY GEOTET_TOOLS ${name})
endfunction()

file(GLOB GEOTET_TOOL_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${GEOTET_TOOL_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
