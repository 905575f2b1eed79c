# viewseq_widgets: every widgets/*.cc (others' files join through the glob), Qt and VTK.
file(GLOB widgets_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
qt_add_resources(widgets_resources "${PROJECT_SOURCE_DIR}/resources/studio.qrc")
add_library(viewseq_widgets STATIC ${widgets_sources} ${widgets_resources})
set_target_properties(viewseq_widgets PROPERTIES AUTOMOC ON)
target_include_directories(viewseq_widgets PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(viewseq_widgets PUBLIC Qt6::Widgets Qt6::OpenGLWidgets Qt6::Concurrent
                                              Qt6::Svg Eigen3::Eigen nlohmann_json::nlohmann_json)
target_link_libraries(viewseq_widgets PRIVATE ${VTK_LIBRARIES} opencv_core opencv_imgproc
                                               opencv_imgcodecs viewseq_libsvm)
foreach(module core geometry io world mapping route synthesis recognition localization package pipeline)
  if(TARGET viewseq_${module})
    target_link_libraries(viewseq_widgets PUBLIC viewseq_${module})
  endif()
endforeach()
target_compile_definitions(viewseq_widgets PRIVATE VIEWSEQ_VERSION="${PROJECT_VERSION}")
vtk_module_autoinit(TARGETS viewseq_widgets MODULES ${VTK_LIBRARIES})
viewseq_set_warnings(viewseq_widgets)
