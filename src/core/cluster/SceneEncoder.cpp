// The master's side of the scene codec: SceneEncoder and SceneHash.
#include "core/cluster/SceneCodec.h"

#include <unordered_set>

#include "aura/Node.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "core/cluster/SceneRecords.h"

namespace aura {

std::vector<std::byte> SceneEncoder::Encode(const Scene& scene, SceneUpdateStats* stats) {
  ByteWriter w;
  w.Put(kSceneMagic);
  w.Put(kSceneFormatVersion);
  SceneUpdateStats local;
  SceneUpdateStats& st = stats ? *stats : local;
  st = {};

  std::unordered_set<std::uint64_t> textureSeen;
  std::vector<const Node*> nodes;
  forEachNode(scene, [&](const Node& n) {
    nodes.push_back(&n);
    forEachTexture(n, [&](const Texture& t) {
      if (!textureSeen.insert(t.Id()).second) return;
      // The voxels bump the revision; the header's setters do not.
      ByteWriter header;
      putTextureHeader(header, t);
      auto it = textures_.find(t.Id());
      if (it != textures_.end() && it->second.revision == t.Revision() && it->second.header == header.Bytes()) return;
      w.Put(Record::Texture);
      w.Put(t.Id());
      putTexture(w, t);
      textures_[t.Id()] = {t.Revision(), header.Take()};
      st.textureBytes += t.Data().size();
      ++st.records;
    });
  });

  std::unordered_set<NodeId> present;
  for (const Node* n : nodes) {
    present.insert(n->Id());
    std::vector<std::byte> payload = payloadOf(*n);
    auto it = nodes_.find(n->Id());
    if (it != nodes_.end() && it->second.payload == payload && it->second.name == n->Name()) continue;
    w.Put(it == nodes_.end() ? Record::Create : Record::Update);
    w.Put(n->Id());
    w.Put(n->Type());
    w.PutString(n->Name());
    w.Put(std::uint64_t(payload.size()));
    w.PutBytes(payload);
    nodes_[n->Id()].payload = std::move(payload);
    nodes_[n->Id()].name = n->Name();
    ++st.records;
  }
  for (const Node* n : nodes) {
    std::vector<NodeId> children = childIds(*n);
    Sent& sent = nodes_[n->Id()];
    if (sent.children == children) continue;
    w.Put(Record::Children);
    w.Put(n->Id());
    w.Put(std::uint32_t(children.size()));
    w.PutArray(children.data(), children.size());
    sent.children = std::move(children);
    ++st.records;
  }
  for (auto it = nodes_.begin(); it != nodes_.end();) {
    if (present.count(it->first)) {
      ++it;
      continue;
    }
    w.Put(Record::Delete);
    w.Put(it->first);
    it = nodes_.erase(it);
    ++st.records;
  }
  for (auto it = textures_.begin(); it != textures_.end();)
    it = textureSeen.count(it->first) ? std::next(it) : textures_.erase(it);
  return w.Take();
}

std::uint64_t SceneHash(const Scene& scene) {
  // FNV-1a: simple, deterministic, good enough to compare replicas.
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::span<const std::byte> bytes) {
    for (std::byte b : bytes) h = (h ^ std::uint64_t(b)) * 1099511628211ull;
  };
  auto mixValue = [&](auto v) { mix(std::as_bytes(std::span(&v, 1))); };
  std::unordered_set<std::uint64_t> textures;
  forEachNode(scene, [&](const Node& n) {
    mixValue(n.Id());
    mixValue(n.Type());
    mix(std::as_bytes(std::span(n.Name().data(), n.Name().size())));
    mix(payloadOf(n));
    for (NodeId c : childIds(n)) mixValue(c);
    forEachTexture(n, [&](const Texture& t) {
      if (!textures.insert(t.Id()).second) return;
      ByteWriter w;
      putTexture(w, t);
      mix(w.Bytes());
    });
  });
  return h;
}

}  // namespace aura
