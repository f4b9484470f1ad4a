# scene/: the retained-mode scene graph: Node, Graph, Transform, Geometry,
# Shape (VolumeCube, Mesh), Appearance, Texture, TransferFunction, Camera,
# Light, Scene, the reactors. Pure data and maths: no GL, no files, no network.
# may include: base
target_sources(aura PRIVATE
  Node.cpp Graph.cpp Scene.cpp Transform.cpp Camera.cpp Geometry.cpp
  Appearance.cpp Shape.cpp Texture.cpp TransferFunction.cpp Sampling.cpp
  TrackballReactor.cpp KeyReactor.cpp)
