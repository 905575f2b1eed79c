# Small helpers shared by every part of the tree.

# Warnings for every project target; -Werror when VIEWSEQ_WERROR (the dev preset) is on.
function(viewseq_set_warnings target)
  # -Wrestrict is off: GCC 12 reports false positives inside std::string at -O2 (GCC PR 105329);
  # clang (the fuzz preset) has no such option.
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(VIEWSEQ_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# viewseq_add_engine_module(NAME name DEPS module... LIBS target...)
# One static library `viewseq_<name>` from every .cc in engine/<name>/. DEPS are other engine
# modules (lower layers only), LIBS are external targets; both are linked PUBLIC.
function(viewseq_add_engine_module)
  cmake_parse_arguments(ARG "" "NAME" "DEPS;LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
  set(target viewseq_${ARG_NAME})
  if(NOT sources)
    # A module with headers only (or not written yet) is an interface library.
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE "${PROJECT_SOURCE_DIR}")
    foreach(dep IN LISTS ARG_DEPS)
      target_link_libraries(${target} INTERFACE viewseq_${dep})
    endforeach()
    target_link_libraries(${target} INTERFACE ${ARG_LIBS})
    return()
  endif()
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} PUBLIC "${PROJECT_SOURCE_DIR}")
  foreach(dep IN LISTS ARG_DEPS)
    target_link_libraries(${target} PUBLIC viewseq_${dep})
  endforeach()
  target_link_libraries(${target} PUBLIC ${ARG_LIBS})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  viewseq_set_warnings(${target})
endfunction()

# viewseq_add_gtest_dir(NAME name LIBS target... [LABELS label...])
# One GoogleTest executable `test_<name>` from every *_test.cc in the current folder, run
# through ctest with the project's seeded main. Tests are discovered one ctest entry each.
function(viewseq_add_gtest_dir)
  cmake_parse_arguments(ARG "" "NAME" "LIBS;LABELS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
  if(NOT sources)
    return()
  endif()
  set(target test_${ARG_NAME})
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE viewseq_test_main ${ARG_LIBS})
  target_compile_definitions(${target} PRIVATE
    VIEWSEQ_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    VIEWSEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  viewseq_set_warnings(${target})
  gtest_discover_tests(${target} TEST_PREFIX "${ARG_NAME}/" DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "${ARG_LABELS}")
endfunction()
