# libFuzzer harnesses, one per reader (tests/fuzz/<name>_fuzzer.cc -> fuzz_<name>). Built by
# the `fuzz` preset (clang, AddressSanitizer + UndefinedBehaviorSanitizer); run with
# scripts/fuzz.sh [TARGET] [SECONDS]. Seeds are in tests/fuzz/seeds/<name>/.
file(GLOB harnesses CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_fuzzer.cc")
foreach(source IN LISTS harnesses)
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "_fuzzer$" "" name ${stem})
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE viewseq_io viewseq_mapping viewseq_route
                                             viewseq_world viewseq_recognition
                                             viewseq_localization viewseq_package)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
