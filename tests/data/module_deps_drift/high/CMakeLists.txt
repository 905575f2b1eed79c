viewseq_add_engine_module(NAME high LIBS Threads::Threads)
