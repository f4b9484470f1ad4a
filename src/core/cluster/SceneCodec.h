// The scene graph on the wire: a versioned binary form of the whole scene
// and per-frame deltas, both as one list of records.
//
// The master's SceneEncoder remembers what it has sent; each Encode() emits
// only what changed since: textures that are new, re-revisioned or whose
// header (spacing, orientation, value range) changed (so a large texture
// crosses the wire once), nodes created, node names and payloads that
// differ (transform matrix, camera, geometry shapes and appearance, light),
// children lists that differ (adds, removals, reparenting) and deleted
// nodes. The first Encode() of an encoder is therefore the full scene. A
// SceneReplica applies the records to its own Scene, keeping the master's
// node and texture ids; a record naming an unknown node or texture is a
// DecodeError.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "aura/Fwd.h"
#include "core/base/Bytes.h"

namespace aura {

constexpr std::uint16_t kSceneFormatVersion = 2;

struct SceneUpdateStats {
  std::size_t records = 0;
  std::size_t textureBytes = 0;  // voxel bytes among them
};

class SceneEncoder {
 public:
  // The records that bring a replica from the last Encode() to scene.
  std::vector<std::byte> Encode(const Scene& scene, SceneUpdateStats* stats = nullptr);

 private:
  struct Sent {
    std::string name;
    std::vector<std::byte> payload;
    std::vector<NodeId> children;
  };
  struct SentTexture {
    std::uint64_t revision;
    std::vector<std::byte> header;  // putTextureHeader: format, size, spacing, orientation, value range
  };
  std::unordered_map<NodeId, Sent> nodes_;
  std::unordered_map<std::uint64_t, SentTexture> textures_;
};

class SceneReplica {
 public:
  explicit SceneReplica(Scene& scene);
  void Apply(std::span<const std::byte> update);  // throws DecodeError
  Scene& GetScene() { return scene_; }

 private:
  Scene& scene_;
  std::unordered_map<NodeId, std::shared_ptr<Node>> nodes_;
  std::unordered_map<std::uint64_t, std::shared_ptr<Texture>> textures_;
};

// A canonical 64-bit hash of everything a replica reproduces: node ids,
// names, types, payloads, tree structure, camera and texture contents.
// Equal scenes (master and replica) hash equal.
std::uint64_t SceneHash(const Scene& scene);

}  // namespace aura
