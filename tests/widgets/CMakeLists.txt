# Widget tests: one QtTest executable per *_test.cc (QTEST_MAIN in each file), registered with
# ctest as widgets/<name>. They create real widgets and draw with OpenGL through VTK, so they
# need an X display (run under `xvfb-run -a -s "-screen 0 1920x1200x24"`, as scripts/test.sh
# does) and are labelled `gl`; VIEWSEQ_GL_TESTS=OFF skips them.
if(NOT VIEWSEQ_GL_TESTS)
  return()
endif()
file(GLOB widget_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
foreach(source IN LISTS widget_tests)
  get_filename_component(name ${source} NAME_WE)
  set(target test_widgets_${name})
  add_executable(${target} ${source})
  set_target_properties(${target} PROPERTIES AUTOMOC ON)
  # VTK::RenderingOpenGL2 for <vtk_glew.h>, which GL tests include before Qt GL headers.
  target_link_libraries(${target} PRIVATE viewseq_widgets Qt6::Test VTK::RenderingOpenGL2)
  target_compile_definitions(${target} PRIVATE
    VIEWSEQ_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    VIEWSEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VIEWSEQ_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  viewseq_set_warnings(${target})
  add_test(NAME widgets/${name} COMMAND ${target})
  set_tests_properties(widgets/${name} PROPERTIES LABELS "gl;widgets" TIMEOUT 300
    ENVIRONMENT "XDG_CACHE_HOME=${CMAKE_CURRENT_BINARY_DIR}/cache;XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/config;XDG_DATA_HOME=${CMAKE_CURRENT_BINARY_DIR}/data")
endforeach()
