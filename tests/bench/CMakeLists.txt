# Google Benchmark programs: they print figures and are never run by ctest.
if(NOT TARGET benchmark::benchmark)
  find_package(benchmark REQUIRED)
endif()

add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE viewseq_world benchmark::benchmark)
viewseq_set_warnings(render_bench)

add_executable(geometry_bench geometry_bench.cc)
target_link_libraries(geometry_bench PRIVATE viewseq_geometry benchmark::benchmark)
viewseq_set_warnings(geometry_bench)

if(TARGET viewseq_widgets)
  add_executable(live_preview_bench live_preview_bench.cc)
  target_link_libraries(live_preview_bench PRIVATE viewseq_widgets viewseq_world
                                                   benchmark::benchmark)
  viewseq_set_warnings(live_preview_bench)
endif()

add_executable(package_bench package_bench.cc)
target_link_libraries(package_bench PRIVATE viewseq_pipeline benchmark::benchmark)
viewseq_set_warnings(package_bench)

add_executable(synthesis_bench synthesis_bench.cc)
target_link_libraries(synthesis_bench PRIVATE viewseq_synthesis viewseq_world benchmark::benchmark)
viewseq_set_warnings(synthesis_bench)

add_executable(strecha_bench strecha_bench.cc)
target_link_libraries(strecha_bench PRIVATE viewseq_synthesis viewseq_mapping)
target_compile_definitions(strecha_bench PRIVATE
  VIEWSEQ_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
viewseq_set_warnings(strecha_bench)

add_executable(mapping_bench mapping_bench.cc)
target_link_libraries(mapping_bench PRIVATE viewseq_mapping viewseq_world benchmark::benchmark)
target_compile_definitions(mapping_bench PRIVATE
  VIEWSEQ_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
viewseq_set_warnings(mapping_bench)

add_executable(scale_bench scale_bench.cc)
target_link_libraries(scale_bench PRIVATE viewseq_synthesis viewseq_mapping)
viewseq_set_warnings(scale_bench)
