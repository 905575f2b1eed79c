viewseq_add_gtest_dir(NAME core LIBS viewseq_core)
