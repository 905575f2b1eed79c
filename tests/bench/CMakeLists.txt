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
