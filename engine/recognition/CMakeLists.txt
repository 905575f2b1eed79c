viewseq_add_engine_module(NAME recognition DEPS core io LIBS viewseq_libsvm)
