# runtime/: a process's set-up and frame loop: Environment (context, target,
# processor chain), Viewport, the Processor base and registry, plugins and
# Application/Run. The top of the core: it may use every layer below, and
# names no processor (they register themselves, src/processors).
# may include: base scene io config perf net gl sortlast compositing cluster
target_sources(aura PRIVATE Processor.cpp Viewport.cpp Environment.cpp Application.cpp PluginLibraries.cpp
  BuiltinModules.cpp CommandLine.cpp)
