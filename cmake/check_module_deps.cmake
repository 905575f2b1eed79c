# cmake -DENGINE_DIR=<engine folder> -P check_module_deps.cmake
#
# Fails when the engine modules' CMake dependencies do not match their #includes: each module
# (a folder with a CMakeLists.txt calling viewseq_add_engine_module) must declare in DEPS
# exactly the other modules whose headers its .h/.cc files include, and every declared module
# must come earlier in the layer order (the foreach list of ENGINE_DIR/CMakeLists.txt), so no
# include runs upward.
if(NOT ENGINE_DIR)
  message(FATAL_ERROR "ENGINE_DIR is not set")
endif()

file(READ "${ENGINE_DIR}/CMakeLists.txt" top)
string(REGEX MATCH "foreach\\(module ([a-z_ ]+)\\)" _ "${top}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "${ENGINE_DIR}/CMakeLists.txt: no 'foreach(module ...)' layer list")
endif()
string(REPLACE " " ";" layers "${CMAKE_MATCH_1}")

set(problems "")
set(index 0)
foreach(module IN LISTS layers)
  set(cmake_file "${ENGINE_DIR}/${module}/CMakeLists.txt")
  if(NOT EXISTS "${cmake_file}")
    math(EXPR index "${index} + 1")
    continue()
  endif()
  # The DEPS of viewseq_add_engine_module, up to LIBS or the closing parenthesis.
  file(READ "${cmake_file}" text)
  string(REGEX REPLACE "#[^\n]*" "" text "${text}")
  string(REGEX REPLACE "[ \t\r\n]+" " " text "${text}")
  set(declared "")
  if(text MATCHES "DEPS ([a-z_ ]+)")
    string(STRIP "${CMAKE_MATCH_1}" deps)
    string(REGEX REPLACE " LIBS.*" "" deps "${deps}")
    string(REPLACE " " ";" declared "${deps}")
    list(REMOVE_ITEM declared LIBS)
  endif()

  # The modules its files include.
  file(GLOB sources "${ENGINE_DIR}/${module}/*.h" "${ENGINE_DIR}/${module}/*.cc")
  set(used "")
  foreach(source IN LISTS sources)
    file(STRINGS "${source}" lines REGEX "^[ \t]*#[ \t]*include[ \t]+\"engine/[a-z_]+/")
    foreach(line IN LISTS lines)
      string(REGEX MATCH "engine/([a-z_]+)/" _ "${line}")
      if(NOT CMAKE_MATCH_1 STREQUAL module)
        list(APPEND used "${CMAKE_MATCH_1}")
        set(where_${CMAKE_MATCH_1} "${source}")
      endif()
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES used)

  foreach(dep IN LISTS declared)
    list(FIND used "${dep}" found)
    if(found EQUAL -1)
      string(APPEND problems "  ${module}: declares ${dep} but includes none of its headers\n")
    endif()
    list(FIND layers "${dep}" dep_index)
    if(dep_index EQUAL -1 OR NOT dep_index LESS index)
      string(APPEND problems "  ${module}: depends on ${dep}, which is not below it in the layers\n")
    endif()
  endforeach()
  foreach(dep IN LISTS used)
    list(FIND declared "${dep}" found)
    if(found EQUAL -1)
      file(RELATIVE_PATH where "${ENGINE_DIR}" "${where_${dep}}")
      string(APPEND problems
             "  ${module}: includes ${dep} (${where}) without declaring it in DEPS\n")
    endif()
  endforeach()
  math(EXPR index "${index} + 1")
endforeach()

if(problems)
  message(FATAL_ERROR "engine module dependencies do not match the includes:\n${problems}")
endif()
message(STATUS "engine module dependencies match the includes (${layers})")
