# The soak (soak.py): random models through the whole pipeline. A short run
# in the default suite (the regressions and four seeds, 30 s per mesh), and a
# long one by hand: ctest --test-dir build -L long -R soak.
foreach(kind short long)
  if(kind STREQUAL "short")
    set(seeds 1-4)
    set(limit 30)
    set(labels "soak")
    set(timeout 1200)
  else()
    set(seeds 1-100)
    set(limit 120)
    set(labels "soak;long")
    set(timeout 86400)
  endif()
  if(GEOTET_SANITIZE)
    math(EXPR limit "${limit} * 10")
    set(timeout 36000)
  endif()
  add_test(NAME soak.${kind}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/soak.py ${CMAKE_BINARY_DIR}/bin
      --seeds ${seeds} --time-limit ${limit} --parallel-runs 2
      --regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions.txt)
  set_tests_properties(soak.${kind} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout})
endforeach()
