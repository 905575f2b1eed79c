viewseq_add_engine_module(NAME synthesis DEPS core geometry io mapping route)
