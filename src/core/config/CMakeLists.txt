# config/: aura.cfg into the typed aura::Config, once, with exact errors
# (file, line, attribute, value, what was expected), and the --set overrides.
# The strategy and sparse names come from the compositing layer's table,
# whose header includes only the standard library and aura/Config.h.
# CheckTlsSettings loads the TLS files through net's TlsContext.h, whose
# header names only the standard library.
# may include: base core/compositing/StrategyTable.h core/net/TlsContext.h
target_sources(aura PRIVATE Config.cpp ConfigXml.cpp AttributeRules.cpp ValueText.cpp
  InstalledConfig.cpp ConfigRules.cpp)
