# viewseq-studio: the Qt application, thin wiring over viewseq_widgets.
add_executable(viewseq-studio main.cc studio_app.cc)
set_target_properties(viewseq-studio PROPERTIES AUTOMOC ON)
# VTK::RenderingOpenGL2 brings <vtk_glew.h>, which must precede the Qt GL headers in main.
target_link_libraries(viewseq-studio PRIVATE viewseq_widgets Qt6::Widgets VTK::RenderingOpenGL2)
target_compile_definitions(viewseq-studio PRIVATE VIEWSEQ_VERSION="${PROJECT_VERSION}")
viewseq_set_warnings(viewseq-studio)

# Translations: English source strings, Japanese translation, compiled into the binary.
file(GLOB studio_translated_sources CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/widgets/*.cc"
     "${PROJECT_SOURCE_DIR}/widgets/*.h" "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
qt_add_translations(viewseq-studio
  TS_FILES "${PROJECT_SOURCE_DIR}/translations/viewseq_ja.ts"
  SOURCES ${studio_translated_sources}
  RESOURCE_PREFIX "/viewseq/i18n"
  LUPDATE_OPTIONS -no-obsolete -locations none)

install(TARGETS viewseq-studio)
install(FILES "${PROJECT_SOURCE_DIR}/resources/viewseq-studio.desktop" DESTINATION share/applications)
install(FILES "${PROJECT_SOURCE_DIR}/resources/viewseq-studio.svg"
        DESTINATION share/icons/hicolor/scalable/apps)
