target_sources(aura PRIVATE
  BrowserViewer.cpp
  DisplayCompositing.cpp
  DisplayServer.cpp
  FrameAssembly.cpp
  JpegFrame.cpp
  StencilCompositor.cpp
  ViewerInput.cpp
  ViewerPage.cpp
  WindowViewer.cpp)
