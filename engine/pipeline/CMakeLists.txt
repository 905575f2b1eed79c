# The orchestration: the settings tree, the paper's experiment, the distance study and the jobs
# the command line and the studio call.
viewseq_add_engine_module(
    NAME pipeline DEPS core geometry io world mapping route synthesis recognition localization package)
