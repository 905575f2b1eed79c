viewseq_add_engine_module(NAME low)
