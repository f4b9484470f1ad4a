# gl/: OpenGL: the function table, the render contexts (OSMesa, EGL, GLFW),
# framebuffer render targets, PixelCanvas and the volume slicer.
# may include: base scene config perf
target_sources(aura PRIVATE
  GL.cpp GLRenderTarget.cpp PixelCanvas.cpp RenderContext.cpp
  OSMesaContext.cpp EGLContext.cpp GlfwContext.cpp VolumeSlicer.cpp)
