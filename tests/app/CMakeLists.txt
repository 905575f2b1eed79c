# Application-level tests of viewseq-studio, each one command line (the helper below). They
# open a window and draw with OpenGL: labelled `gl`, run under xvfb-run.
if(NOT TARGET viewseq-studio)
  return()
endif()

# Every UI string has a Japanese translation (no display needed).
file(GLOB translated_sources "${PROJECT_SOURCE_DIR}/widgets/*.cc" "${PROJECT_SOURCE_DIR}/widgets/*.h"
     "${PROJECT_SOURCE_DIR}/app/studio/*.cc")
add_test(NAME studio/translations_complete
         COMMAND ${CMAKE_COMMAND} -DLUPDATE=$<TARGET_FILE:Qt6::lupdate>
                 -DTS=${PROJECT_SOURCE_DIR}/translations/viewseq_ja.ts
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/viewseq_ja_check.ts -DINCLUDE=${PROJECT_SOURCE_DIR}
                 "-DSOURCES=${translated_sources}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_translations.cmake)
set_tests_properties(studio/translations_complete PROPERTIES LABELS "app")

if(NOT VIEWSEQ_GL_TESTS)
  return()
endif()

# viewseq_add_studio_test(NAME name ARGS arg... [CHECK_PNG file] [EXIT_CODE n])
function(viewseq_add_studio_test)
  cmake_parse_arguments(ARG "" "NAME;CHECK_PNG;EXIT_CODE" "ARGS" ${ARGN})
  set(env "XDG_CACHE_HOME=${CMAKE_CURRENT_BINARY_DIR}/cache-${ARG_NAME}"
          "XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/config-${ARG_NAME}"
          "XDG_DATA_HOME=${CMAKE_CURRENT_BINARY_DIR}/data-${ARG_NAME}")
  if(ARG_CHECK_PNG)
    add_test(NAME studio/${ARG_NAME}
             COMMAND ${CMAKE_COMMAND} -DSTUDIO=$<TARGET_FILE:viewseq-studio> "-DARGS=${ARG_ARGS}"
                     -DPNG=${ARG_CHECK_PNG} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_screenshot.cmake)
  elseif(DEFINED ARG_EXIT_CODE)
    # An exact exit code, not "any failure".
    add_test(NAME studio/${ARG_NAME}
             COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:viewseq-studio> "-DARGS=${ARG_ARGS}"
                     -DEXPECTED=${ARG_EXIT_CODE} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exit_code.cmake)
  else()
    add_test(NAME studio/${ARG_NAME} COMMAND viewseq-studio ${ARG_ARGS})
  endif()
  set_tests_properties(studio/${ARG_NAME} PROPERTIES LABELS "gl;app" TIMEOUT 300
                       ENVIRONMENT "${env}")
endfunction()

set(out ${CMAKE_CURRENT_BINARY_DIR})
set(strecha ${PROJECT_SOURCE_DIR}/../shared/data/strecha)
viewseq_add_studio_test(NAME screenshot_strecha
  ARGS ${strecha}/castle-P19 --size 800x600 --screenshot ${out}/strecha.png
  CHECK_PNG ${out}/strecha.png)
viewseq_add_studio_test(NAME screenshot_campus_small
  ARGS --campus-frames 8 --campus-width 128 --size 800x600 --screenshot ${out}/campus.png
  CHECK_PNG ${out}/campus.png)
viewseq_add_studio_test(NAME screenshot_japanese
  ARGS --no-build --lang ja --size 800x600 --screenshot ${out}/campus_ja.png
  CHECK_PNG ${out}/campus_ja.png)
viewseq_add_studio_test(NAME help ARGS --help)
# Bad usage exits with code 2, an unreadable path with 1.
viewseq_add_studio_test(NAME bad_option ARGS --no-such-option EXIT_CODE 2)
viewseq_add_studio_test(NAME missing_path_fails
  ARGS ${out}/does-not-exist --screenshot ${out}/never.png EXIT_CODE 1)
