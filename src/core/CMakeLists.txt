target_sources(aura PRIVATE
  # scene graph
  Error.cpp Node.cpp Graph.cpp Scene.cpp Transform.cpp Camera.cpp Geometry.cpp
  Appearance.cpp Shape.cpp Texture.cpp TransferFunction.cpp Image.cpp
  # files
  VolumeIO.cpp MetaImage.cpp Nrrd.cpp Nifti.cpp TransferFunctionIO.cpp
  # set-up
  Config.cpp Processor.cpp Viewport.cpp Environment.cpp Application.cpp PerformanceMonitor.cpp Allocator.cpp
  # rendering
  RenderContext.cpp OSMesaContext.cpp EGLContext.cpp GlfwContext.cpp
  gl/GL.cpp gl/GLRenderTarget.cpp gl/PixelCanvas.cpp VolumeSlicer.cpp
  # cluster runtime
  PluginLibraries.cpp SceneCodec.cpp FramePackets.cpp ClusterSession.cpp net/Message.cpp net/Connection.cpp net/Server.cpp
  ars/ArsService.cpp ars/ArsClient.cpp
  launch/Launcher.cpp
  # sort-last
  sortlast/Decomposition.cpp sortlast/VisibilityOrder.cpp sortlast/BrickCrop.cpp sortlast/MeshAssignment.cpp
  compositing/Common.cpp compositing/Communicator.cpp compositing/CompositingStrategy.cpp
  compositing/NormalStrategy.cpp compositing/BinarySwapStrategy.cpp
  compositing/DirectSendStrategy.cpp compositing/PipelineStrategy.cpp
  compositing/StencilStrategy.cpp compositing/GlCompositor.cpp)
