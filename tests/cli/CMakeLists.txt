# The command line `viewseq` run as a user runs it: exact exit codes (0 done, 1 bad input or
# failure, 2 bad usage), the option named as typed, and nothing written or destroyed on a
# refusal. Fixtures (a tiny dataset, a map, a route) are written with the engine.
viewseq_add_gtest_dir(NAME cli LIBS viewseq_io viewseq_mapping viewseq_route viewseq_package
                      viewseq_pipeline viewseq_world)
if(TARGET test_cli)
  add_dependencies(test_cli viewseq)
  target_compile_definitions(test_cli PRIVATE VIEWSEQ_CLI_PATH="$<TARGET_FILE:viewseq>")
endif()
