# Tests mirror the tree: tests/engine/<module>/, tests/widgets/, tests/app/; benchmarks in
# tests/bench. Each folder's *_test.cc files become one executable (see ViewseqHelpers).
include(GoogleTest)

add_library(viewseq_test_main STATIC test_main.cc)
target_link_libraries(viewseq_test_main PUBLIC GTest::gtest viewseq_core)
viewseq_set_warnings(viewseq_test_main)

foreach(module core geometry io world mapping route synthesis recognition localization package pipeline)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/engine/${module}/CMakeLists.txt")
    add_subdirectory(engine/${module})
  endif()
endforeach()
if(TARGET viewseq AND TARGET viewseq_route)
  add_subdirectory(cli)
endif()
# The fuzz harnesses replayed over their seeds and findings (the fuzz preset adds the folder
# itself, with libFuzzer).
if(NOT VIEWSEQ_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
foreach(folder app widgets)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt")
    if(folder STREQUAL "app" OR VIEWSEQ_BUILD_GUI)
      add_subdirectory(${folder})
    endif()
  endif()
endforeach()
if(VIEWSEQ_BUILD_BENCHMARKS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()

# The layers hold: each engine module declares in CMake exactly the modules it includes, and
# only below itself; and every atomic write goes through engine/io. The drift fixture proves
# the dependency check fails when they do not match.
add_test(NAME engine/module_dependencies_match_includes
         COMMAND ${CMAKE_COMMAND} -DENGINE_DIR=${PROJECT_SOURCE_DIR}/engine
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_module_deps.cmake)
add_test(NAME engine/module_dependencies_check_fails_on_drift
         COMMAND ${CMAKE_COMMAND} -DENGINE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data/module_deps_drift
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_module_deps.cmake)
set_tests_properties(engine/module_dependencies_check_fails_on_drift PROPERTIES
                     PASS_REGULAR_EXPRESSION "high: includes low \\(high/high.cc\\) without declaring it")
add_test(NAME engine/single_atomic_writer
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_single_writer.cmake)
