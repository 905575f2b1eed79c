viewseq_add_gtest_dir(NAME mapping LIBS viewseq_mapping)
