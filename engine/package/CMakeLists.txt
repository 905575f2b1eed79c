# The route package format, its verification and the robot-side navigator: links without the
# world, the renderer, the mapping and the synthesis.
viewseq_add_engine_module(NAME package DEPS core geometry io route recognition localization
  LIBS PkgConfig::LIBZIP OpenSSL::Crypto)
