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
