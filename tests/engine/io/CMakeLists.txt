viewseq_add_gtest_dir(NAME io LIBS viewseq_io opencv_features2d opencv_imgcodecs)

# The command line's view of the same readers: `viewseq info` on a Strecha scene, and the exit
# code 2 for a path that is neither a dataset nor a scene.
if(TARGET viewseq)
  set(strecha "${PROJECT_SOURCE_DIR}/../shared/data/strecha")
  add_test(NAME io/cli_info_castle COMMAND viewseq info "${strecha}/castle-P19")
  set_tests_properties(io/cli_info_castle PROPERTIES
    PASS_REGULAR_EXPRESSION "frames: +19 posed images.*ground truth: +yes")
  add_test(NAME io/cli_info_not_a_dataset COMMAND viewseq info "${strecha}")
  set_tests_properties(io/cli_info_not_a_dataset PROPERTIES WILL_FAIL TRUE)
endif()
