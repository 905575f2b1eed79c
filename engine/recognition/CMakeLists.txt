viewseq_add_engine_module(NAME recognition DEPS core geometry io LIBS viewseq_libsvm)
