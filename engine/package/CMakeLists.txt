viewseq_add_engine_module(NAME package DEPS core geometry io mapping route recognition localization
  LIBS PkgConfig::LIBZIP OpenSSL::Crypto)
