# Location SVMs, the Markov filter and the localization metrics: what a robot needs beside the
# object recogniser (the paper's experiment that trains and evaluates them is in pipeline).
viewseq_add_engine_module(NAME localization DEPS core io recognition)
