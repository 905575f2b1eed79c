# cmake -DSOURCE_DIR=<project folder> -P check_single_writer.cmake
#
# Fails when a file of engine/, widgets/ or app/ outside engine/io renames or links files
# itself: atomic writes go through engine/io/atomic_file.h (WriteFileAtomically,
# WriteAtomicallyWith, AtomicDirectory), the one implementation, so that none writes a fixed
# `.tmp` name that two writers share or forgets to remove its temporary file.
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "SOURCE_DIR is not set")
endif()
file(GLOB_RECURSE sources "${SOURCE_DIR}/engine/*.h" "${SOURCE_DIR}/engine/*.cc"
     "${SOURCE_DIR}/widgets/*.h" "${SOURCE_DIR}/widgets/*.cc" "${SOURCE_DIR}/app/*.h"
     "${SOURCE_DIR}/app/*.cc")
set(problems "")
foreach(source IN LISTS sources)
  file(RELATIVE_PATH name "${SOURCE_DIR}" "${source}")
  if(name MATCHES "^engine/io/")
    continue()
  endif()
  file(STRINGS "${source}" lines REGEX "(rename|create_hard_link|renameat2?)[ \t]*\\(")
  foreach(line IN LISTS lines)
    string(STRIP "${line}" line)
    if(NOT line MATCHES "^//")
      string(APPEND problems "  ${name}: ${line}\n")
    endif()
  endforeach()
endforeach()
if(problems)
  message(FATAL_ERROR
          "files are renamed outside engine/io (use engine/io/atomic_file.h):\n${problems}")
endif()
message(STATUS "every atomic write goes through engine/io")
