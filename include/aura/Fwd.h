// Forward declarations of Aura's public types.
#pragma once

#include <cstdint>

namespace aura {

using NodeId = std::uint64_t;
// The largest id AssignId takes (for nodes and textures). The id counters
// move past every assigned id; stopping at 2^63 - 1 keeps them from
// wrapping to 0 and handing out ids twice.
constexpr std::uint64_t kMaxAssignedId = (std::uint64_t(1) << 63) - 1;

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
