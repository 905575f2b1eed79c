# libFuzzer harnesses, one per reader (tests/fuzz/<name>_fuzzer.cc). Seeds are in
# tests/fuzz/seeds/<name>/, inputs of earlier findings in tests/fuzz/findings/<name>/.
# - The `fuzz` preset (VIEWSEQ_BUILD_FUZZERS: clang, AddressSanitizer + UndefinedBehavior-
#   Sanitizer) links each with libFuzzer as fuzz_<name>; run with scripts/fuzz.sh [TARGET]
#   [SECONDS].
# - Any build with tests links each with replay_main.cc as fuzz_replay_<name> and adds the
#   ctest fuzz/<name>_replay, which gives every seed and every kept finding to the harness
#   once: the smoke of every target that CI runs (under the asan preset with sanitizers).
# - Each harness links only the module of its reader (and what that module needs), so that a
#   build of the readers low in the stack (the CI's asan stage, scripts/test.sh) does not build
#   the whole engine; a harness not listed below links every reader module.
file(GLOB harnesses CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_fuzzer.cc")
set(readers viewseq_io viewseq_mapping viewseq_route viewseq_world viewseq_recognition
            viewseq_localization viewseq_package viewseq_pipeline)
foreach(name colmap_binary colmap_text dataset_json gps_csv odometry_csv ply strecha_camera tum)
  set(reader_of_${name} viewseq_io)
endforeach()
foreach(name route_csv route_json routes_json)
  set(reader_of_${name} viewseq_route)
endforeach()
set(reader_of_scene_json viewseq_world)
set(reader_of_map_json viewseq_mapping)
set(reader_of_object_model viewseq_recognition)
set(reader_of_window_labels viewseq_recognition)
set(reader_of_location_models viewseq_localization)
set(reader_of_libsvm_model viewseq_package)
set(reader_of_package viewseq_package)
set(reader_of_project viewseq_pipeline)
foreach(source IN LISTS harnesses)
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "_fuzzer$" "" name ${stem})
  if(DEFINED reader_of_${name})
    set(libs ${reader_of_${name}})
  else()
    set(libs ${readers})
  endif()
  if(VIEWSEQ_BUILD_FUZZERS)
    add_executable(fuzz_${name} ${source})
    target_link_libraries(fuzz_${name} PRIVATE ${libs})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_replay_${name} ${source} replay_main.cc)
    target_link_libraries(fuzz_replay_${name} PRIVATE ${libs})
    viewseq_set_warnings(fuzz_replay_${name})
    add_test(NAME fuzz/${name}_replay
             COMMAND fuzz_replay_${name} "${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name}"
                     "${CMAKE_CURRENT_SOURCE_DIR}/findings/${name}")
    set_tests_properties(fuzz/${name}_replay PROPERTIES LABELS fuzz)
  endif()
endforeach()
