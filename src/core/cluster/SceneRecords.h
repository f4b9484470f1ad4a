// The parts of the scene codec (SceneCodec.h) that the encoder, the replica
// and the hash share: the record kinds, the node payloads (everything of a
// node but its children), the texture body and the walk over a scene.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "aura/Fwd.h"
#include "aura/Math.h"
#include "core/base/Bytes.h"

namespace aura {

constexpr std::uint32_t kSceneMagic = 0x4e435341;  // "ASCN"

enum class Record : std::uint8_t { Texture = 1, Create = 2, Update = 3, Children = 4, Delete = 5 };

glm::vec3 getVec3(ByteReader& r, const char* f);
glm::vec4 getVec4(ByteReader& r, const char* f);
Box getBox(ByteReader& r, const char* f);

// A node's payload as Create/Update records carry it.
std::vector<std::byte> payloadOf(const Node& node);
// A texture's body as Texture records carry it (after the id): the header
// (format, size, spacing, value range, direction, origin), then the voxels.
void putTextureHeader(ByteWriter& w, const Texture& t);
void putTexture(ByteWriter& w, const Texture& t);

// The camera first, then the tree in pre-order: a replica always knows a
// node before anything refers to it.
void forEachNode(const Scene& scene, const std::function<void(const Node&)>& visit);
std::vector<NodeId> childIds(const Node& n);
void forEachTexture(const Node& n, const std::function<void(const Texture&)>& visit);

}  // namespace aura
