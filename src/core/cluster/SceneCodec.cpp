#include "core/cluster/SceneCodec.h"

#include <functional>
#include <unordered_set>

#include "aura/Camera.h"
#include "aura/Error.h"
#include "aura/Geometry.h"
#include "aura/Light.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Transform.h"

namespace aura {
namespace {

constexpr std::uint32_t kSceneMagic = 0x4e435341;  // "ASCN"

enum class Record : std::uint8_t { Texture = 1, Create = 2, Update = 3, Children = 4, Delete = 5 };

// --- node payloads: everything of a node but its children ---------------

void putVec(ByteWriter& w, const float* v, std::size_t n) { w.PutArray(v, n); }
void putBox(ByteWriter& w, const Box& b) {
  putVec(w, &b.min[0], 3);
  putVec(w, &b.max[0], 3);
}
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

void putAppearance(ByteWriter& w, const Appearance* a) {
  w.Put<std::uint8_t>(a != nullptr);
  if (!a) return;
  w.Put(std::uint32_t(a->Textures().size()));
  for (const auto& t : a->Textures()) w.Put(t->Id());
  const auto& tf = a->GetTransferFunction();
  w.Put<std::uint8_t>(tf != nullptr);
  if (tf) {
    w.Put<std::uint8_t>(tf->Normalized());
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
    w.Put(std::uint32_t(v.Slices()));
    putBox(w, v.GetBox());
    putBox(w, v.TextureBox());
    w.Put(v.SliceSpacing());
    w.Put(v.OpacityUnit());
  } else {
    const auto& m = static_cast<const Mesh&>(s);
    w.Put(std::uint32_t(m.Positions().size()));
    w.PutArray(&m.Positions().data()->x, 3 * m.Positions().size());
    w.PutArray(&m.Normals().data()->x, 3 * m.Normals().size());
    w.Put(std::uint32_t(m.Indices().size()));
    w.PutArray(m.Indices().data(), m.Indices().size());
  }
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

// --- visiting the master's scene ---------------------------------------

// The camera first, then the tree in pre-order: a replica always knows a
// node before anything refers to it.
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

void putTexture(ByteWriter& w, const Texture& t) {
  w.Put(t.GetFormat());
  for (unsigned s : {t.SizeX(), t.SizeY(), t.SizeZ()}) w.Put(std::uint32_t(s));
  putVec(w, &t.Spacing()[0], 3);
  putVec(w, &t.ValueRange()[0], 2);
  w.Put(std::uint64_t(t.Data().size()));
  w.PutBytes(t.Data());
}

// --- applying payloads on the replica ------------------------------------

std::shared_ptr<Node> makeNode(NodeType type, ByteReader& r) {
  switch (type) {
    case NodeType::Graph: return std::make_shared<Graph>();
    case NodeType::Transform: return std::make_shared<Transform>();
    case NodeType::Camera: return std::make_shared<Camera>();
    case NodeType::Light: return std::make_shared<Light>();
    case NodeType::Geometry: return std::make_shared<Geometry>();
    case NodeType::Scene: break;
  }
  r.Fail("node type " + std::to_string(int(type)) + " cannot be created");
}

}  // namespace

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
      auto it = textureRevisions_.find(t.Id());
      if (it != textureRevisions_.end() && it->second == t.Revision()) return;
      w.Put(Record::Texture);
      w.Put(t.Id());
      putTexture(w, t);
      textureRevisions_[t.Id()] = t.Revision();
      st.textureBytes += t.Data().size();
      ++st.records;
    });
  });

  std::unordered_set<NodeId> present;
  for (const Node* n : nodes) {
    present.insert(n->Id());
    std::vector<std::byte> payload = payloadOf(*n);
    auto it = nodes_.find(n->Id());
    if (it != nodes_.end() && it->second.payload == payload) continue;
    w.Put(it == nodes_.end() ? Record::Create : Record::Update);
    w.Put(n->Id());
    w.Put(n->Type());
    w.PutString(n->Name());
    w.Put(std::uint64_t(payload.size()));
    w.PutBytes(payload);
    nodes_[n->Id()].payload = std::move(payload);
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
  for (auto it = textureRevisions_.begin(); it != textureRevisions_.end();)
    it = textureSeen.count(it->first) ? std::next(it) : textureRevisions_.erase(it);
  return w.Take();
}

SceneReplica::SceneReplica(Scene& scene) : scene_(scene) {}

void SceneReplica::Apply(std::span<const std::byte> update) {
  ByteReader r(update, "scene update");
  if (r.Get<std::uint32_t>("magic") != kSceneMagic) r.Fail("bad magic (not a scene update)");
  const auto version = r.Get<std::uint16_t>("version");
  if (version != kSceneFormatVersion)
    r.Fail("format version " + std::to_string(version) + ", expected " + std::to_string(kSceneFormatVersion));

  auto known = [&](NodeId id, const char* what) -> std::shared_ptr<Node>& {
    auto it = nodes_.find(id);
    if (it == nodes_.end()) r.Fail(std::string(what) + " names unknown node " + std::to_string(id));
    return it->second;
  };

  while (r.Remaining() > 0) {
    const auto kind = r.Get<Record>("record kind");
    switch (kind) {
      case Record::Texture: {
        const auto id = r.Get<std::uint64_t>("texture id");
        const auto format = r.Get<Texture::Format>("texture format");
        if (std::uint8_t(format) > std::uint8_t(Texture::Format::RGBA32F)) r.Fail("unknown texture format");
        const auto x = r.Get<std::uint32_t>("texture size"), y = r.Get<std::uint32_t>("texture size"),
                   z = r.Get<std::uint32_t>("texture size");
        if (x == 0 || (z > 0 && y == 0)) r.Fail("bad texture size");
        const glm::vec3 spacing = getVec3(r, "texture spacing");
        glm::vec2 range;
        r.GetArray(&range[0], 2, "texture value range");
        const auto n = r.Get<std::uint64_t>("texture bytes");
        const std::uint64_t expected = std::uint64_t(x) * std::max(y, 1u) * std::max(z, 1u) * Texture::BytesPerPixel(format);
        if (n != expected) r.Fail("texture " + std::to_string(id) + " has " + std::to_string(n) + " bytes, expected " + std::to_string(expected));
        const auto bytes = r.GetBytes(n, "texture data");
        auto t = std::make_shared<Texture>(format, x, y, z);
        t->AssignId(id);
        t->SetSpacing(spacing);
        t->SetValueRange(range);
        std::copy(bytes.begin(), bytes.end(), t->MutableData().begin());
        // A new revision replaces the texture wherever an appearance holds
        // one with its id: the old object, or a brick cropped from it by
        // sort-last (crops keep the id), which then crops the new one.
        if (textures_.count(id))
          for (auto& [nid, node] : nodes_)
            if (node->Type() == NodeType::Geometry)
              if (const auto& a = static_cast<Geometry&>(*node).GetAppearance())
                for (std::size_t i = 0; i < a->Textures().size(); ++i)
                  if (a->Textures()[i]->Id() == id) a->SetTexture(i, t);
        textures_[id] = std::move(t);
        break;
      }
      case Record::Create:
      case Record::Update: {
        const auto id = r.Get<NodeId>("node id");
        const auto type = r.Get<NodeType>("node type");
        if (std::uint8_t(type) > std::uint8_t(NodeType::Light)) r.Fail("unknown node type " + std::to_string(int(type)));
        std::string name = r.GetString("node name");
        const auto n = r.Get<std::uint64_t>("payload size");
        ByteReader p(r.GetBytes(n, "payload"), "scene update: node " + std::to_string(id));
        std::shared_ptr<Node> node;
        if (kind == Record::Create) {
          if (nodes_.count(id)) r.Fail("create of existing node " + std::to_string(id));
          if (type == NodeType::Scene) {
            node = std::static_pointer_cast<Node>(std::shared_ptr<Scene>(std::shared_ptr<Scene>(), &scene_));
          } else {
            node = makeNode(type, p);
          }
          node->AssignId(id);
          nodes_[id] = node;
        } else {
          node = known(id, "update");
          if (node->Type() != type) r.Fail("update changes the type of node " + std::to_string(id));
        }
        node->SetName(std::move(name));
        switch (type) {
          case NodeType::Scene: {
            auto cam = std::dynamic_pointer_cast<Camera>(known(p.Get<NodeId>("camera id"), "scene camera"));
            if (!cam) p.Fail("scene camera is not a camera");
            scene_.SetCamera(cam);
            break;
          }
          case NodeType::Graph: break;
          case NodeType::Transform: {
            glm::mat4 m;
            p.GetArray(&m[0][0], 16, "matrix");
            static_cast<Transform&>(*node).SetMatrix(m);
            break;
          }
          case NodeType::Camera: {
            auto& c = static_cast<Camera&>(*node);
            const auto proj = p.Get<Camera::Projection>("projection");
            const glm::vec3 eye = getVec3(p, "eye"), center = getVec3(p, "center"), up = getVec3(p, "up");
            const float fovy = p.Get<float>("fovy"), height = p.Get<float>("height"),
                        nearPlane = p.Get<float>("near"), farPlane = p.Get<float>("far");
            try {
              c.LookAt(eye, center, up);
              c.SetFovY(fovy);
              c.SetHeight(height);
              if (proj == Camera::Projection::Perspective) c.SetPerspective(fovy, nearPlane, farPlane);
              else c.SetOrthographic(height, nearPlane, farPlane);
            } catch (const UsageError& e) {
              p.Fail(std::string("bad camera: ") + e.what());
            }
            break;
          }
          case NodeType::Light: {
            auto& l = static_cast<Light&>(*node);
            l.SetPosition(getVec4(p, "light position"));
            l.SetColor(getVec4(p, "light color"));
            l.SetAmbient(p.Get<float>("light ambient"));
            break;
          }
          case NodeType::Geometry: {
            // Shapes and appearance are rebuilt whole: they are small (the
            // voxels live in textures, sent by id).
            auto fresh = std::make_shared<Geometry>();
            const auto shapes = p.Get<std::uint32_t>("shape count");
            try {
              for (std::uint32_t i = 0; i < shapes; ++i) {
                const auto k = p.Get<Shape::Kind>("shape kind");
                if (k == Shape::Kind::VolumeCube) {
                  const auto slices = p.Get<std::uint32_t>("slices");
                  const Box box = getBox(p, "box"), texBox = getBox(p, "texture box");
                  const float spacing = p.Get<float>("slice spacing"), unit = p.Get<float>("opacity unit");
                  auto v = std::make_shared<VolumeCube>(slices, box);
                  v->SetTextureBox(texBox);
                  v->SetSliceSpacing(spacing);
                  v->SetOpacityUnit(unit);
                  fresh->AddShape(v);
                } else if (k == Shape::Kind::Mesh) {
                  const auto nv = p.Get<std::uint32_t>("vertex count");
                  if (std::uint64_t(nv) * 24 > p.Remaining()) p.Fail("vertex count exceeds the payload");
                  std::vector<glm::vec3> pos(nv), nor(nv);
                  p.GetArray(&pos.data()->x, 3 * std::size_t(nv), "positions");
                  p.GetArray(&nor.data()->x, 3 * std::size_t(nv), "normals");
                  const auto ni = p.Get<std::uint32_t>("index count");
                  if (std::uint64_t(ni) * 4 > p.Remaining()) p.Fail("index count exceeds the payload");
                  std::vector<std::uint32_t> idx(ni);
                  p.GetArray(idx.data(), ni, "indices");
                  fresh->AddShape(std::make_shared<Mesh>(std::move(pos), std::move(nor), std::move(idx)));
                } else {
                  p.Fail("unknown shape kind " + std::to_string(int(k)));
                }
              }
            } catch (const UsageError& e) {
              p.Fail(std::string("bad shape: ") + e.what());
            }
            auto& g = static_cast<Geometry&>(*node);
            std::shared_ptr<Appearance> appearance;
            if (p.Get<std::uint8_t>("has appearance")) {
              appearance = std::make_shared<Appearance>();
              const auto nt = p.Get<std::uint32_t>("texture count");
              for (std::uint32_t i = 0; i < nt; ++i) {
                const auto tid = p.Get<std::uint64_t>("texture id");
                auto it = textures_.find(tid);
                if (it == textures_.end()) p.Fail("names unknown texture " + std::to_string(tid));
                appearance->AddTexture(it->second);
              }
              if (p.Get<std::uint8_t>("has transfer function")) {
                const bool normalized = p.Get<std::uint8_t>("normalized") != 0;
                const auto np = p.Get<std::uint32_t>("point count");
                if (std::uint64_t(np) * 20 > p.Remaining()) p.Fail("point count exceeds the payload");
                std::vector<TransferFunction::Point> points(np);
                for (auto& pt : points) {
                  pt.value = p.Get<float>("point value");
                  pt.color = getVec4(p, "point color");
                }
                // Reuse the object when unchanged so renderers keep their cached table.
                auto old = g.GetAppearance() ? g.GetAppearance()->GetTransferFunction() : nullptr;
                TransferFunction tf(std::move(points), normalized);
                appearance->SetTransferFunction(old && *old == tf ? old : std::make_shared<TransferFunction>(std::move(tf)));
              }
              const auto blending = p.Get<Appearance::Blending>("blending");
              if (std::uint8_t(blending) > std::uint8_t(Appearance::Blending::None)) p.Fail("unknown blending");
              appearance->SetBlending(blending);
              Material m;
              m.diffuse = getVec4(p, "diffuse");
              m.specular = getVec4(p, "specular");
              m.shininess = p.Get<float>("shininess");
              appearance->SetMaterial(m);
            }
            std::vector<std::shared_ptr<Shape>> shapesCopy = fresh->Shapes();
            g.ClearShapes();
            for (auto& s : shapesCopy) g.AddShape(std::move(s));
            g.SetAppearance(std::move(appearance));
            break;
          }
        }
        p.ExpectEnd();
        break;
      }
      case Record::Children: {
        auto& parent = known(r.Get<NodeId>("parent id"), "children record");
        auto* g = dynamic_cast<Graph*>(parent.get());
        if (!g) r.Fail("children record names node " + std::to_string(parent->Id()) + ", which is not a group");
        const auto n = r.Get<std::uint32_t>("child count");
        if (std::uint64_t(n) * 8 > r.Remaining()) r.Fail("child count exceeds the update");
        std::vector<std::shared_ptr<Node>> children;
        for (std::uint32_t i = 0; i < n; ++i) children.push_back(known(r.Get<NodeId>("child id"), "children record"));
        while (!g->Children().empty()) g->RemoveChild(*g->Children().back());
        try {
          for (auto& c : children) g->AddChild(c);
        } catch (const UsageError& e) {
          r.Fail(std::string("bad children record: ") + e.what());
        }
        break;
      }
      case Record::Delete: {
        const NodeId id = r.Get<NodeId>("node id");
        auto node = known(id, "delete");
        if (node.get() == &scene_) r.Fail("delete of the scene root");
        if (Graph* parent = node->Parent()) parent->RemoveChild(*node);
        nodes_.erase(id);
        break;
      }
      default:
        r.Fail("unknown record kind " + std::to_string(int(kind)));
    }
  }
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
