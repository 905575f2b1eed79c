viewseq_add_gtest_dir(NAME route LIBS viewseq_route)
