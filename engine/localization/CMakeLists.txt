viewseq_add_engine_module(
    NAME localization DEPS core geometry io world mapping route synthesis recognition)
