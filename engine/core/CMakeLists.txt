viewseq_add_engine_module(NAME core LIBS Threads::Threads)
