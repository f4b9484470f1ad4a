// Forward declarations of Aura's public types.
#pragma once

#include <cstdint>

namespace aura {

using NodeId = std::uint64_t;

class Node;
class Graph;
class Scene;
class Transform;
class Geometry;
class Shape;
class VolumeCube;
class Mesh;
class Appearance;
class Texture;
class TransferFunction;
class Camera;
class Light;
class Image;
class Application;
class Environment;
class Viewport;
class Processor;
class ProcessorRegistry;
struct Config;
struct Frame;

}  // namespace aura
