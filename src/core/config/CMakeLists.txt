# config/: aura.cfg into the typed aura::Config, once, with exact errors
# (file, line, attribute, value, what was expected), and the --set overrides.
# may include: base
target_sources(aura PRIVATE Config.cpp InstalledConfig.cpp ConfigRules.cpp)
