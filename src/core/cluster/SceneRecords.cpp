#include "core/cluster/SceneRecords.h"

#include "aura/Camera.h"
#include "aura/Geometry.h"
#include "aura/Light.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Transform.h"

namespace aura {
namespace {

void putVec(ByteWriter& w, const float* v, std::size_t n) { w.PutArray(v, n); }
void putBox(ByteWriter& w, const Box& b) {
  putVec(w, &b.min[0], 3);
  putVec(w, &b.max[0], 3);
}

void putAppearance(ByteWriter& w, const Appearance* a) {
  w.Put<std::uint8_t>(a != nullptr);
  if (!a) return;
  w.Put(std::uint32_t(a->Textures().size()));
  for (const auto& t : a->Textures()) w.Put(t->Id());
  const auto& tf = a->GetTransferFunction();
  w.Put<std::uint8_t>(tf != nullptr);
  if (tf) {
    w.Put<std::uint8_t>(tf->Normalized());
    w.Put(tf->OpacityUnit());
    w.Put(std::uint32_t(tf->Points().size()));
    for (const auto& p : tf->Points()) {
      w.Put(p.value);
      putVec(w, &p.color[0], 4);
    }
  }
  w.Put(a->GetBlending());
  const Material& m = a->GetMaterial();
  putVec(w, &m.diffuse[0], 4);
  putVec(w, &m.specular[0], 4);
  w.Put(m.shininess);
}

void putShape(ByteWriter& w, const Shape& s) {
  w.Put(s.GetKind());
  if (s.GetKind() == Shape::Kind::VolumeCube) {
    const auto& v = static_cast<const VolumeCube&>(s);
    putBox(w, v.GetBox());
    putBox(w, v.TextureBox());
    w.Put(v.SampleDistance());
    w.Put(v.VoxelSpacing());
  } else {
    const auto& m = static_cast<const Mesh&>(s);
    w.Put(std::uint32_t(m.Positions().size()));
    // Through the pointer, not data()->x: an empty mesh has a null data().
    w.PutArray(reinterpret_cast<const float*>(m.Positions().data()), 3 * m.Positions().size());
    w.PutArray(reinterpret_cast<const float*>(m.Normals().data()), 3 * m.Normals().size());
    w.Put(std::uint32_t(m.Indices().size()));
    w.PutArray(m.Indices().data(), m.Indices().size());
  }
}

}  // namespace

glm::vec3 getVec3(ByteReader& r, const char* f) {
  glm::vec3 v;
  r.GetArray(&v[0], 3, f);
  return v;
}
glm::vec4 getVec4(ByteReader& r, const char* f) {
  glm::vec4 v;
  r.GetArray(&v[0], 4, f);
  return v;
}
Box getBox(ByteReader& r, const char* f) {
  const glm::vec3 lo = getVec3(r, f);
  return Box(lo, getVec3(r, f));
}

std::vector<std::byte> payloadOf(const Node& node) {
  ByteWriter w;
  switch (node.Type()) {
    case NodeType::Scene: w.Put(static_cast<const Scene&>(node).GetCamera()->Id()); break;
    case NodeType::Graph: break;
    case NodeType::Transform: w.PutArray(&static_cast<const Transform&>(node).Matrix()[0][0], 16); break;
    case NodeType::Camera: {
      const auto& c = static_cast<const Camera&>(node);
      w.Put(c.GetProjection());
      putVec(w, &c.Eye()[0], 3);
      putVec(w, &c.Center()[0], 3);
      putVec(w, &c.Up()[0], 3);
      for (float f : {c.FovY(), c.Height(), c.Near(), c.Far()}) w.Put(f);
      break;
    }
    case NodeType::Light: {
      const auto& l = static_cast<const Light&>(node);
      putVec(w, &l.Position()[0], 4);
      putVec(w, &l.GetColor()[0], 4);
      w.Put(l.Ambient());
      break;
    }
    case NodeType::Geometry: {
      const auto& g = static_cast<const Geometry&>(node);
      w.Put(std::uint32_t(g.Shapes().size()));
      for (const auto& s : g.Shapes()) putShape(w, *s);
      putAppearance(w, g.GetAppearance().get());
      break;
    }
  }
  return w.Take();
}

void putTextureHeader(ByteWriter& w, const Texture& t) {
  w.Put(t.GetFormat());
  for (unsigned s : {t.SizeX(), t.SizeY(), t.SizeZ()}) w.Put(std::uint32_t(s));
  putVec(w, &t.Spacing()[0], 3);
  putVec(w, &t.ValueRange()[0], 2);
  putVec(w, &t.Direction()[0][0], 9);
  putVec(w, &t.Origin()[0], 3);
}

void putTexture(ByteWriter& w, const Texture& t) {
  putTextureHeader(w, t);
  w.Put(std::uint64_t(t.Data().size()));
  w.PutBytes(t.Data());
}

void forEachNode(const Scene& scene, const std::function<void(const Node&)>& visit) {
  visit(*scene.GetCamera());
  std::function<void(const Node&)> walk = [&](const Node& n) {
    visit(n);
    if (auto* g = dynamic_cast<const Graph*>(&n))
      for (const auto& c : g->Children()) walk(*c);
  };
  walk(scene);
}

std::vector<NodeId> childIds(const Node& n) {
  std::vector<NodeId> ids;
  if (auto* g = dynamic_cast<const Graph*>(&n))
    for (const auto& c : g->Children()) ids.push_back(c->Id());
  return ids;
}

void forEachTexture(const Node& n, const std::function<void(const Texture&)>& visit) {
  if (n.Type() != NodeType::Geometry) return;
  if (const auto& a = static_cast<const Geometry&>(n).GetAppearance())
    for (const auto& t : a->Textures()) visit(*t);
}

}  // namespace aura
