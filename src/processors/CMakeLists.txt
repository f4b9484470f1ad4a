target_sources(aura PRIVATE
  registration.cpp
  OpenGLProcessor.cpp
  PresentProcessor.cpp
  TransmitProcessor.cpp
  ReceiveProcessor.cpp
  ForwardProcessor.cpp
  SortLastProcessor.cpp
  SendBufferProcessor.cpp)
