viewseq_add_gtest_dir(NAME world LIBS viewseq_world)
