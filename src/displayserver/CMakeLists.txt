target_sources(aura PRIVATE
  BrowserViewer.cpp
  DisplayCompositing.cpp
  DisplayServer.cpp
  FrameAssembly.cpp
  HeldButtons.cpp
  JpegFrame.cpp
  LatencyLog.cpp
  StencilCompositor.cpp
  Ticker.cpp
  ViewerInput.cpp
  ViewerPage.cpp
  WindowViewer.cpp)
