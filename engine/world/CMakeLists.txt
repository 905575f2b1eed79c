viewseq_add_engine_module(NAME world DEPS core geometry io)
