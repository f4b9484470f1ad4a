// The replica's scene decoder fed a run of updates (each u16 length, then
// its bytes; the last takes the rest): every update applies or throws a
// DecodeError, and after each, applied or not, the replica's scene is a
// tree (each child's parent is the group that holds it, no node twice, no
// id 0), every texture holds the bytes its size says, and what the replica
// holds crosses the wire again: a master's encoder on the replica's scene
// brings a fresh replica to the same SceneHash. (Fresh each time: an
// encoder tells a texture's versions apart by its revision, which a
// replica's copies do not keep.)
#include <cstdint>
#include <cstdlib>
#include <unordered_set>

#include "aura/Appearance.h"
#include "aura/Error.h"
#include "aura/Geometry.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "core/cluster/SceneCodec.h"

namespace {

using namespace aura;

void check(bool ok) {
  if (!ok) std::abort();
}

void checkTree(const Node& node, const Graph* parent, std::unordered_set<const Node*>& seen) {
  check(seen.insert(&node).second);
  check(node.Id() != 0);
  check(node.Parent() == parent);
  if (node.Type() == NodeType::Geometry)
    if (const auto& a = static_cast<const Geometry&>(node).GetAppearance())
      for (const auto& t : a->Textures()) {
        const auto size = Texture::DataSize(t->GetFormat(), t->SizeX(), t->SizeY(), t->SizeZ());
        check(size && *size == t->Data().size());
      }
  if (const auto* g = dynamic_cast<const Graph*>(&node))
    for (const auto& c : g->Children()) checkTree(*c, g, seen);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Scene scene;
  SceneReplica replica(scene);
  const auto* bytes = reinterpret_cast<const std::byte*>(data);
  std::size_t pos = 0;
  while (pos < size) {
    std::size_t n = size - pos;
    if (n >= 2) {
      const std::size_t declared = data[pos] | std::size_t(data[pos + 1]) << 8;
      pos += 2;
      n = std::min(declared, size - pos);
    }
    try {
      replica.Apply(std::span(bytes + pos, n));
    } catch (const DecodeError&) {
    }
    pos += n;
    std::unordered_set<const Node*> seen;
    checkTree(scene, nullptr, seen);
    check(scene.GetCamera() != nullptr);
    Scene copy;
    SceneReplica(copy).Apply(SceneEncoder().Encode(scene));  // throws (and so aborts) if it does not read
    check(SceneHash(copy) == SceneHash(scene));
  }
  return 0;
}
