#include "support/SceneEquality.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <type_traits>

#include "aura/Camera.h"
#include "aura/Geometry.h"
#include "aura/Light.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Transform.h"

namespace aura::test {
namespace {

std::string str(float v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;  // shortest that reads back exactly
  return std::string(buf, end);
}

const char* typeName(NodeType t) {
  switch (t) {
    case NodeType::Scene: return "Scene";
    case NodeType::Graph: return "Graph";
    case NodeType::Transform: return "Transform";
    case NodeType::Geometry: return "Geometry";
    case NodeType::Camera: return "Camera";
    case NodeType::Light: return "Light";
  }
  return "unknown type";
}

const char* formatName(Texture::Format f) {
  switch (f) {
    case Texture::Format::R8: return "R8";
    case Texture::Format::R16: return "R16";
    case Texture::Format::R32F: return "R32F";
    case Texture::Format::RGBA8: return "RGBA8";
    case Texture::Format::RGBA32F: return "RGBA32F";
  }
  return "unknown format";
}

std::string describe(const Node& n) {
  return "node " + std::to_string(n.Id()) + " (" + typeName(n.Type()) + " '" + n.Name() + "')";
}

std::string ids(const std::vector<std::shared_ptr<Node>>& nodes) {
  std::string s = "[";
  for (const auto& n : nodes) s += (s.size() > 1 ? ", " : "") + std::to_string(n->Id());
  return s + "]";
}

// Collects differences under a path: the node being compared, then the
// parts of it (shape 0, appearance, texture 1, ...).
class Differ {
 public:
  std::vector<std::string> out;

  void scene(const Scene& a, const Scene& b) {
    node(a, b);
    node(*a.GetCamera(), *b.GetCamera());
  }

 private:
  std::vector<std::string> path_;

  struct Part {
    Part(Differ& d, std::string name) : d_(d) { d_.path_.push_back(std::move(name)); }
    ~Part() { d_.path_.pop_back(); }
    Differ& d_;
  };

  void report(const std::string& field, const std::string& a, const std::string& b) {
    std::string where;
    for (const auto& p : path_) where += p + "/";
    out.push_back(where + field + ": " + a + " vs " + b);
  }
  void text(const std::string& field, const std::string& a, const std::string& b) {
    if (a != b) report(field, a, b);
  }
  // Bit patterns: -0 differs from 0, and a NaN equals itself.
  void number(const std::string& field, float a, float b) {
    if (std::bit_cast<std::uint32_t>(a) != std::bit_cast<std::uint32_t>(b)) report(field, str(a), str(b));
  }
  template <class T>
  void number(const std::string& field, T a, T b) requires std::is_integral_v<T> {
    if (a != b) report(field, std::to_string(a), std::to_string(b));
  }
  void flag(const std::string& field, bool a, bool b) {
    if (a != b) report(field, a ? "true" : "false", b ? "true" : "false");
  }
  void floats(const std::string& field, const float* a, const float* b, int n) {
    for (int i = 0; i < n; ++i) number(field + "[" + std::to_string(i) + "]", a[i], b[i]);
  }
  void box(const std::string& field, const Box& a, const Box& b) {
    floats(field + ".min", &a.min[0], &b.min[0], 3);
    floats(field + ".max", &a.max[0], &b.max[0], 3);
  }
  // Long arrays: the size, then the first differing element and how many more.
  template <class T, class Show>
  void array(const std::string& field, const std::vector<T>& a, const std::vector<T>& b, Show show) {
    number(field + ".size", a.size(), b.size());
    const std::size_t n = std::min(a.size(), b.size());
    std::size_t first = n, count = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (std::memcmp(&a[i], &b[i], sizeof(T)) != 0 && count++ == 0) first = i;
    if (count == 0) return;
    const std::string more = count > 1 ? " (and " + std::to_string(count - 1) + " more)" : "";
    report(field + "[" + std::to_string(first) + "]", show(a[first]), show(b[first]) + more);
  }

  void node(const Node& a, const Node& b) {
    const auto saved = std::move(path_);
    path_ = {describe(a)};
    number("id", a.Id(), b.Id());
    if (a.Type() != b.Type()) {
      report("type", typeName(a.Type()), typeName(b.Type()));
    } else {
      text("name", "'" + a.Name() + "'", "'" + b.Name() + "'");
      number("parent", a.Parent() ? a.Parent()->Id() : 0, b.Parent() ? b.Parent()->Id() : 0);
      payload(a, b);
      if (const auto* ga = dynamic_cast<const Graph*>(&a)) children(*ga, static_cast<const Graph&>(b));
    }
    path_ = saved;
  }

  // The lists in order; the children themselves where both hold the same id.
  void children(const Graph& a, const Graph& b) {
    const auto &ca = a.Children(), &cb = b.Children();
    text("children", ids(ca), ids(cb));
    for (std::size_t i = 0; i < std::min(ca.size(), cb.size()); ++i)
      if (ca[i]->Id() == cb[i]->Id()) node(*ca[i], *cb[i]);
  }

  void payload(const Node& a, const Node& b) {
    switch (a.Type()) {
      case NodeType::Scene:
        number("camera", static_cast<const Scene&>(a).GetCamera()->Id(), static_cast<const Scene&>(b).GetCamera()->Id());
        break;
      case NodeType::Graph: break;
      case NodeType::Transform: {
        const glm::mat4 &ma = static_cast<const Transform&>(a).Matrix(), &mb = static_cast<const Transform&>(b).Matrix();
        for (int c = 0; c < 4; ++c) floats("matrix[" + std::to_string(c) + "]", &ma[c][0], &mb[c][0], 4);
        break;
      }
      case NodeType::Camera: camera(static_cast<const Camera&>(a), static_cast<const Camera&>(b)); break;
      case NodeType::Light: {
        const auto &la = static_cast<const Light&>(a), &lb = static_cast<const Light&>(b);
        floats("position", &la.Position()[0], &lb.Position()[0], 4);
        floats("color", &la.GetColor()[0], &lb.GetColor()[0], 4);
        number("ambient", la.Ambient(), lb.Ambient());
        break;
      }
      case NodeType::Geometry: geometry(static_cast<const Geometry&>(a), static_cast<const Geometry&>(b)); break;
    }
  }

  void camera(const Camera& a, const Camera& b) {
    auto projection = [](Camera::Projection p) {
      return p == Camera::Projection::Perspective ? "Perspective" : "Orthographic";
    };
    text("projection", projection(a.GetProjection()), projection(b.GetProjection()));
    floats("eye", &a.Eye()[0], &b.Eye()[0], 3);
    floats("center", &a.Center()[0], &b.Center()[0], 3);
    floats("up", &a.Up()[0], &b.Up()[0], 3);
    number("fovY", a.FovY(), b.FovY());
    number("height", a.Height(), b.Height());
    number("near", a.Near(), b.Near());
    number("far", a.Far(), b.Far());
  }

  void geometry(const Geometry& a, const Geometry& b) {
    number("shapes.size", a.Shapes().size(), b.Shapes().size());
    for (std::size_t i = 0; i < std::min(a.Shapes().size(), b.Shapes().size()); ++i) shape(i, *a.Shapes()[i], *b.Shapes()[i]);
    const Appearance *pa = a.GetAppearance().get(), *pb = b.GetAppearance().get();
    if (!pa || !pb) {
      if (pa || pb) report("appearance", pa ? "present" : "none", pb ? "present" : "none");
      return;
    }
    Part part(*this, "appearance");
    number("textures.size", pa->Textures().size(), pb->Textures().size());
    for (std::size_t i = 0; i < std::min(pa->Textures().size(), pb->Textures().size()); ++i) {
      Part t(*this, "texture " + std::to_string(i) + " (id " + std::to_string(pa->Textures()[i]->Id()) + ")");
      texture(*pa->Textures()[i], *pb->Textures()[i]);
    }
    const TransferFunction *ta = pa->GetTransferFunction().get(), *tb = pb->GetTransferFunction().get();
    if (ta && tb) {
      transferFunction(*ta, *tb);
    } else if (ta || tb) {
      report("transferFunction", ta ? "present" : "none", tb ? "present" : "none");
    }
    auto blending = [](Appearance::Blending x) { return x == Appearance::Blending::Over ? "Over" : "None"; };
    text("blending", blending(pa->GetBlending()), blending(pb->GetBlending()));
    const Material &ma = pa->GetMaterial(), &mb = pb->GetMaterial();
    floats("material.diffuse", &ma.diffuse[0], &mb.diffuse[0], 4);
    floats("material.specular", &ma.specular[0], &mb.specular[0], 4);
    number("material.shininess", ma.shininess, mb.shininess);
  }

  void shape(std::size_t i, const Shape& a, const Shape& b) {
    const bool cube = a.GetKind() == Shape::Kind::VolumeCube;
    Part part(*this, "shape " + std::to_string(i) + (cube ? " (VolumeCube)" : " (Mesh)"));
    if (a.GetKind() != b.GetKind()) {
      report("kind", cube ? "VolumeCube" : "Mesh", cube ? "Mesh" : "VolumeCube");
      return;
    }
    if (cube) {
      const auto &va = static_cast<const VolumeCube&>(a), &vb = static_cast<const VolumeCube&>(b);
      box("box", va.GetBox(), vb.GetBox());
      box("textureBox", va.TextureBox(), vb.TextureBox());
      number("sampleDistance", va.SampleDistance(), vb.SampleDistance());
      number("voxelSpacing", va.VoxelSpacing(), vb.VoxelSpacing());
      return;
    }
    const auto &ma = static_cast<const Mesh&>(a), &mb = static_cast<const Mesh&>(b);
    auto vec = [](const glm::vec3& v) { return "(" + str(v.x) + ", " + str(v.y) + ", " + str(v.z) + ")"; };
    array("positions", ma.Positions(), mb.Positions(), vec);
    array("normals", ma.Normals(), mb.Normals(), vec);
    array("indices", ma.Indices(), mb.Indices(), [](std::uint32_t v) { return std::to_string(v); });
  }

  void texture(const Texture& a, const Texture& b) {
    number("id", a.Id(), b.Id());
    text("format", formatName(a.GetFormat()), formatName(b.GetFormat()));
    number("sizeX", a.SizeX(), b.SizeX());
    number("sizeY", a.SizeY(), b.SizeY());
    number("sizeZ", a.SizeZ(), b.SizeZ());
    floats("spacing", &a.Spacing()[0], &b.Spacing()[0], 3);
    for (int c = 0; c < 3; ++c) floats("direction[" + std::to_string(c) + "]", &a.Direction()[c][0], &b.Direction()[c][0], 3);
    floats("origin", &a.Origin()[0], &b.Origin()[0], 3);
    floats("valueRange", &a.ValueRange()[0], &b.ValueRange()[0], 2);
    array("data", a.Data(), b.Data(), [](std::byte v) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "0x%02x", unsigned(v));
      return std::string(buf);
    });
  }

  void transferFunction(const TransferFunction& a, const TransferFunction& b) {
    Part part(*this, "transferFunction");
    flag("normalized", a.Normalized(), b.Normalized());
    number("opacityUnit", a.OpacityUnit(), b.OpacityUnit());
    number("points.size", a.Points().size(), b.Points().size());
    for (std::size_t i = 0; i < std::min(a.Points().size(), b.Points().size()); ++i) {
      const std::string p = "points[" + std::to_string(i) + "]";
      number(p + ".value", a.Points()[i].value, b.Points()[i].value);
      floats(p + ".color", &a.Points()[i].color[0], &b.Points()[i].color[0], 4);
    }
  }
};

}  // namespace

std::vector<std::string> SceneDifferences(const Scene& expected, const Scene& actual) {
  Differ d;
  d.scene(expected, actual);
  return std::move(d.out);
}

testing::AssertionResult ScenesEqual(const Scene& expected, const Scene& actual) {
  const auto diffs = SceneDifferences(expected, actual);
  if (diffs.empty()) return testing::AssertionSuccess();
  auto failure = testing::AssertionFailure();
  failure << diffs.size() << " difference(s), expected vs actual:";
  for (std::size_t i = 0; i < std::min<std::size_t>(diffs.size(), 20); ++i) failure << "\n  " << diffs[i];
  return failure;
}

}  // namespace aura::test
