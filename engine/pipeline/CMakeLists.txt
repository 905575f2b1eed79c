# The orchestration: the settings tree and the jobs the command line and the studio call.
viewseq_add_engine_module(
    NAME pipeline DEPS core geometry io mapping route synthesis recognition localization package)
