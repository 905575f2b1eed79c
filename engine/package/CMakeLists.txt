viewseq_add_engine_module(NAME package DEPS core io route recognition localization
  LIBS PkgConfig::LIBZIP OpenSSL::Crypto)
