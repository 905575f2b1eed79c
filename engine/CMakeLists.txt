# Engine modules, bottom layer first. No module links Qt or VTK; see docs/architecture.md.
foreach(module core geometry io world mapping route synthesis recognition localization package pipeline)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()
