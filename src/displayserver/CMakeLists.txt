target_sources(aura PRIVATE
  DisplayServer.cpp
  FrameAssembly.cpp
  StencilCompositor.cpp)
