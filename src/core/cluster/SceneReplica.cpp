// The replica's side of the scene codec: SceneReplica::Apply.
#include "core/cluster/SceneCodec.h"

#include <cmath>
#include <algorithm>

#include "aura/Camera.h"
#include "aura/Error.h"
#include "aura/Geometry.h"
#include "aura/Light.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Transform.h"
#include "core/cluster/SceneRecords.h"

namespace aura {
namespace {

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

// Ids that AssignId refuses (0, and those that would bring the id counter
// near wrapping) are malformed input here, not a usage error.
std::uint64_t getId(ByteReader& r, const char* field) {
  const auto id = r.Get<std::uint64_t>(field);
  if (id == 0 || id > kMaxAssignedId)
    r.Fail(std::string(field) + " " + std::to_string(id) + " is reserved");
  return id;
}

}  // namespace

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
        const auto id = getId(r, "texture id");
        const auto format = r.Get<Texture::Format>("texture format");
        if (std::uint8_t(format) > std::uint8_t(Texture::Format::RGBA32F)) r.Fail("unknown texture format");
        const auto x = r.Get<std::uint32_t>("texture size"), y = r.Get<std::uint32_t>("texture size"),
                   z = r.Get<std::uint32_t>("texture size");
        if (x == 0 || (z > 0 && y == 0)) r.Fail("bad texture size");
        const glm::vec3 spacing = getVec3(r, "texture spacing");
        glm::vec2 range;
        r.GetArray(&range[0], 2, "texture value range");
        glm::mat3 direction;
        r.GetArray(&direction[0][0], 9, "texture direction");
        const glm::vec3 origin = getVec3(r, "texture origin");
        const auto n = r.Get<std::uint64_t>("texture bytes");
        const auto size = Texture::DataSize(format, x, y, z);
        if (!size)
          r.Fail("texture " + std::to_string(id) + ": texture size " + std::to_string(x) + " x " + std::to_string(y) +
                 " x " + std::to_string(z) + " at " + std::to_string(Texture::BytesPerPixel(format)) +
                 " bytes per texel overflows");
        const std::uint64_t expected = *size;
        if (n != expected) r.Fail("texture " + std::to_string(id) + " has " + std::to_string(n) + " bytes, expected " + std::to_string(expected));
        const auto bytes = r.GetBytes(n, "texture data");
        auto t = std::make_shared<Texture>(format, x, y, z);
        t->AssignId(id);
        t->SetSpacing(spacing);
        t->SetValueRange(range);
        t->SetDirection(direction);
        t->SetOrigin(origin);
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
        const auto id = getId(r, "node id");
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
                  const Box box = getBox(p, "box"), texBox = getBox(p, "texture box");
                  const float distance = p.Get<float>("sample distance"), spacing = p.Get<float>("voxel spacing");
                  auto v = std::make_shared<VolumeCube>(box);
                  v->SetTextureBox(texBox);
                  v->SetSampleDistance(distance);
                  v->SetVoxelSpacing(spacing);
                  fresh->AddShape(v);
                } else if (k == Shape::Kind::Mesh) {
                  const auto nv = p.Get<std::uint32_t>("vertex count");
                  if (std::uint64_t(nv) * 24 > p.Remaining()) p.Fail("vertex count exceeds the payload");
                  std::vector<glm::vec3> pos(nv), nor(nv);
                  p.GetArray(reinterpret_cast<float*>(pos.data()), 3 * std::size_t(nv), "positions");
                  p.GetArray(reinterpret_cast<float*>(nor.data()), 3 * std::size_t(nv), "normals");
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
                const float unit = p.Get<float>("opacity unit");
                if (!(unit >= 0.0f && unit < INFINITY)) p.Fail("opacity unit " + std::to_string(unit) + " is not >= 0");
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
                tf.SetOpacityUnit(unit);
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

}  // namespace aura
