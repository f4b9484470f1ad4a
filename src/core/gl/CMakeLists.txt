# gl/: OpenGL: the function table, the render contexts (OSMesa, EGL, GLFW),
# framebuffer render targets, PixelCanvas, the scene renderer (meshes, and
# volumes by ray casting or slicing) and its shaders.
# may include: base scene config perf
target_sources(aura PRIVATE
  GL.cpp GLRenderTarget.cpp GLStateGuard.cpp PixelCanvas.cpp RenderContext.cpp
  OSMesaContext.cpp EGLContext.cpp GlfwContext.cpp Letterbox.cpp
  ShaderProgram.cpp View.cpp GpuCache.cpp SceneItems.cpp
  SceneRenderer.cpp MeshRenderer.cpp SliceRenderer.cpp VolumeSlicer.cpp
  VolumeProgram.cpp RaycastRenderer.cpp PreIntegration.cpp BlockGrid.cpp)

# Each shaders/NAME.EXT becomes the header core/gl/shaders/NAME.EXT.h under
# AURA_GENERATED_DIR (shaders/Embed.cmake), made again when the shader changes.
set(shaders volume.glsl raycast.vert raycast.frag slice.vert slice.frag mesh.vert mesh.frag)
foreach(shader IN LISTS shaders)
  set(header ${AURA_GENERATED_DIR}/core/gl/shaders/${shader}.h)
  add_custom_command(OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/shaders/${shader} -DOUTPUT=${header}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/shaders/Embed.cmake
    DEPENDS shaders/${shader} shaders/Embed.cmake
    COMMENT "Embedding the shader ${shader}" VERBATIM)
  list(APPEND shader_headers ${header})
endforeach()
add_custom_target(aura_shaders DEPENDS ${shader_headers})
add_dependencies(aura aura_shaders)
