viewseq_add_engine_module(NAME route DEPS core geometry io)
