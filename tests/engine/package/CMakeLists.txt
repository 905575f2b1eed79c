viewseq_add_gtest_dir(NAME package LIBS viewseq_package)
