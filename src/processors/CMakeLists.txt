target_sources(aura PRIVATE
  registration.cpp
  OpenGLProcessor.cpp
  PresentProcessor.cpp)
