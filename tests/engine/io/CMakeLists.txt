viewseq_add_gtest_dir(NAME io LIBS viewseq_io opencv_features2d opencv_imgcodecs opencv_imgproc opencv_videoio)

# The command line's view of the same readers: `viewseq info` on a Strecha scene (the exit
# code of a path that is neither a dataset nor a scene is checked exactly in tests/cli).
if(TARGET viewseq)
  set(strecha "${PROJECT_SOURCE_DIR}/../shared/data/strecha")
  add_test(NAME io/cli_info_castle COMMAND viewseq info "${strecha}/castle-P19")
  set_tests_properties(io/cli_info_castle PROPERTIES
    PASS_REGULAR_EXPRESSION "frames: +19 posed images.*ground truth: +yes")
endif()
