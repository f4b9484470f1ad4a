#include "core/gl/SceneRenderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <glm/gtc/type_ptr.hpp>
#include <map>
#include <memory>
#include <tuple>
#include <utility>
#include <vector>

#include "aura/Appearance.h"
#include "aura/Camera.h"
#include "aura/Error.h"
#include "aura/Geometry.h"
#include "aura/Light.h"
#include "aura/Scene.h"
#include "aura/Shape.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "core/gl/RenderContext.h"
#include "core/gl/VolumeSlicer.h"
#include "core/gl/GL.h"
#include "core/gl/GLRenderTarget.h"
#include "core/gl/GLStateGuard.h"
#include "core/gl/shaders/mesh.frag.h"
#include "core/gl/shaders/mesh.vert.h"
#include "core/gl/shaders/slice.frag.h"
#include "core/gl/shaders/slice.vert.h"

namespace aura {
namespace {

constexpr unsigned kTransferEntries = 4096;
constexpr unsigned kMaxLights = 8;
constexpr long long kMaxSlices = 1 << 20;
// Slice polygons are cut from the box grown by this fraction of its largest
// side, so rasterisation never misses a pixel whose sample lies on the box
// boundary; the fragment shader's half-open test decides ownership exactly.
constexpr float kPolygonMargin = 1e-3f;

struct TextureFormat {
  GLenum internal, format, type;
};

TextureFormat glFormat(Texture::Format f) {
  switch (f) {
    case Texture::Format::R8:
      return {GL_R8, GL_RED, GL_UNSIGNED_BYTE};
    case Texture::Format::R16:
      return {GL_R16, GL_RED, GL_UNSIGNED_SHORT};
    case Texture::Format::R32F:
      return {GL_R32F, GL_RED, GL_FLOAT};
    case Texture::Format::RGBA8:
      return {GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE};
    case Texture::Format::RGBA32F:
      return {GL_RGBA32F, GL_RGBA, GL_FLOAT};
  }
  return {GL_R8, GL_RED, GL_UNSIGNED_BYTE};
}

GLuint compileShader(const GL& gl, GLenum kind, const char* source, const char* what) {
  const GLuint shader = gl.CreateShader(kind);
  gl.ShaderSource(shader, 1, &source, nullptr);
  gl.CompileShader(shader);
  GLint ok = GL_FALSE, length = 0;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return shader;
  gl.GetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::string log(std::size_t(std::max(length, 1)), '\0');
  gl.GetShaderInfoLog(shader, GLsizei(log.size()), nullptr, log.data());
  gl.DeleteShader(shader);
  throw RenderError(std::string("opengl: cannot compile the ") + what + " shader: " + log.c_str());
}

GLuint linkProgram(const GL& gl, const char* vertexSource, const char* fragmentSource, const char* what) {
  const GLuint vertex = compileShader(gl, GL_VERTEX_SHADER, vertexSource, what);
  GLuint fragment = 0;
  try {
    fragment = compileShader(gl, GL_FRAGMENT_SHADER, fragmentSource, what);
  } catch (...) {
    gl.DeleteShader(vertex);
    throw;
  }
  const GLuint program = gl.CreateProgram();
  gl.AttachShader(program, vertex);
  gl.AttachShader(program, fragment);
  gl.LinkProgram(program);
  gl.DeleteShader(vertex);
  gl.DeleteShader(fragment);
  GLint ok = GL_FALSE, length = 0;
  gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok == GL_TRUE) return program;
  gl.GetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
  std::string log(std::size_t(std::max(length, 1)), '\0');
  gl.GetProgramInfoLog(program, GLsizei(log.size()), nullptr, log.data());
  gl.DeleteProgram(program);
  throw RenderError(std::string("opengl: cannot link the ") + what + " program: " + log.c_str());
}

struct SliceVertex {
  glm::vec3 position;  // object space
  float plane;         // dot(d, p) of the slice's global plane, world units
};

// The per-frame view: what the shaders need to rebuild a pixel's ray.
struct View {
  glm::mat4 viewProjection;
  glm::vec3 eye, direction;  // direction: unit, from the eye towards the centre
  bool orthographic = false;
  double nearPlane = 0, farPlane = 0;
  glm::vec3 ray0, rayX, rayY;
};

View makeView(const Camera& camera, unsigned width, unsigned height) {
  View v;
  const glm::dmat4 viewMatrix(camera.ViewMatrix());
  const glm::dmat4 projection(camera.ProjectionMatrix(float(width) / float(height)));
  const glm::dmat4 inverse = glm::inverse(projection * viewMatrix);
  v.viewProjection = glm::mat4(projection * viewMatrix);
  const glm::dvec3 eye(camera.Eye());
  const glm::dvec3 d = glm::normalize(glm::dvec3(camera.Center()) - eye);
  v.eye = glm::vec3(eye);
  v.direction = glm::vec3(d);
  v.orthographic = camera.GetProjection() == Camera::Projection::Orthographic;
  v.nearPlane = camera.Near();
  v.farPlane = camera.Far();
  // A point of NDC (x, y, z) unprojects to inverse * (x, y, z, 1), which is
  // affine in the window coordinates: x = 2 fx / width - 1.
  const glm::dvec4 at0 = inverse * glm::dvec4(-1.0, -1.0, 0.0, 1.0);
  const glm::dvec4 perX = inverse * glm::dvec4(2.0 / width, 0.0, 0.0, 0.0);
  const glm::dvec4 perY = inverse * glm::dvec4(0.0, 2.0 / height, 0.0, 0.0);
  if (v.orthographic) {
    // w stays 1: the pixel's point on the plane dot(d, p) = 0.
    const auto onPlane0 = [&](const glm::dvec3& p) { return p - glm::dot(d, p) * d; };
    v.ray0 = glm::vec3(onPlane0(glm::dvec3(at0)));
    v.rayX = glm::vec3(onPlane0(glm::dvec3(perX)));
    v.rayY = glm::vec3(onPlane0(glm::dvec3(perY)));
  } else {
    // Direction from the eye: xyz / w - eye, scaled by w (any scale will do).
    const auto direction = [&](const glm::dvec4& h) { return glm::dvec3(h) - h.w * eye; };
    glm::dvec3 d0 = direction(at0), dx = direction(perX), dy = direction(perY);
    const double centre = glm::dot(d, d0 + 0.5 * width * dx + 0.5 * height * dy);
    v.ray0 = glm::vec3(d0 / centre);
    v.rayX = glm::vec3(dx / centre);
    v.rayY = glm::vec3(dy / centre);
  }
  return v;
}

}  // namespace

class SceneRenderer::Impl {
 public:
  explicit Impl(RenderContext& context) : context_(context), gl_(context.gl()) {
    defaultTransfer_ = std::make_shared<TransferFunction>(TransferFunctionPreset("grayscale"));
    defaultTransfer_->SetNormalized(true);
    volumeProgram_ = linkProgram(gl_, shaders::kSliceVert, shaders::kSliceFrag, "volume");
    try {
      meshProgram_ = linkProgram(gl_, shaders::kMeshVert, shaders::kMeshFrag, "mesh");
    } catch (...) {
      gl_.DeleteProgram(volumeProgram_);
      throw;
    }
    findUniforms();
    gl_.GenVertexArrays(1, &sliceArray_);
    gl_.GenBuffers(1, &sliceBuffer_);
    GLint previousArray = 0, previousBuffer = 0;
    gl_.GetIntegerv(GL_VERTEX_ARRAY_BINDING, &previousArray);
    gl_.GetIntegerv(GL_ARRAY_BUFFER_BINDING, &previousBuffer);
    gl_.BindVertexArray(sliceArray_);
    gl_.BindBuffer(GL_ARRAY_BUFFER, sliceBuffer_);
    gl_.EnableVertexAttribArray(0);
    gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(SliceVertex),
                            reinterpret_cast<const void*>(offsetof(SliceVertex, position)));
    gl_.EnableVertexAttribArray(1);
    gl_.VertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, sizeof(SliceVertex),
                            reinterpret_cast<const void*>(offsetof(SliceVertex, plane)));
    gl_.BindVertexArray(GLuint(previousArray));
    gl_.BindBuffer(GL_ARRAY_BUFFER, GLuint(previousBuffer));
    gl_.GetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3DSize_);
    CheckGLError(gl_, "opengl: setting up");
  }

  ~Impl() {
    try {
      context_.MakeCurrent();
    } catch (const RenderError&) {
      return;  // the context is gone, and its objects with it
    }
    gl_.DeleteProgram(volumeProgram_);
    gl_.DeleteProgram(meshProgram_);
    gl_.DeleteVertexArrays(1, &sliceArray_);
    gl_.DeleteBuffers(1, &sliceBuffer_);
    for (auto& [key, t] : volumes_) gl_.DeleteTextures(1, &t.id);
    for (auto& [key, t] : transfers_) gl_.DeleteTextures(1, &t.id);
    for (auto& [key, m] : meshes_) deleteMesh(m);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  RenderContext& context() const { return context_; }

  void render(Scene& scene, GLRenderTarget& target, const Config::Renderer& settings) {
    context_.MakeCurrent();
    GLStateGuard guard(gl_, 2);  // units 0 and 1: the volume and its transfer function
    prune();

    gl_.BindFramebuffer(GL_FRAMEBUFFER, target.Framebuffer());
    gl_.Viewport(0, 0, GLsizei(target.Width()), GLsizei(target.Height()));
    for (GLenum cap : {GL_SCISSOR_TEST, GL_STENCIL_TEST, GL_CULL_FACE, GL_BLEND}) gl_.Disable(cap);
    gl_.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    gl_.DepthMask(GL_TRUE);
    gl_.StencilMask(0xff);
    const float* bg = settings.background;
    gl_.ClearColor(bg[0], bg[1], bg[2], bg[3]);
    gl_.ClearDepth(1.0);
    gl_.ClearStencil(0);
    gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);

    const View view = makeView(*scene.GetCamera(), target.Width(), target.Height());
    collect(scene);
    gl_.DepthFunc(GL_LESS);
    // Without meshes the depth buffer holds only the clear value, which every
    // slice before the far plane passes: skipping the test saves its memory traffic.
    if (meshItems_.empty()) {
      gl_.Disable(GL_DEPTH_TEST);
    } else {
      gl_.Enable(GL_DEPTH_TEST);
    }
    drawMeshes(view);
    drawVolumes(view);
    CheckGLError(gl_, "opengl: rendering the frame");
  }

 private:
  struct VolumeItem {
    const VolumeCube* cube;
    glm::mat4 model;
    const Texture* texture;
    const TransferFunction* transfer;
    GLuint textureId = 0, transferId = 0;
    float distance = 0;  // of the box centre from the eye
    GLint first = 0;
    GLsizei count = 0;
  };
  struct MeshItem {
    std::shared_ptr<Shape> mesh;
    glm::mat4 model;
    Material material;
  };
  struct LightItem {
    glm::vec4 position;  // world
    glm::vec3 color;
    float ambient;
  };
  struct VolumeTexture {
    std::weak_ptr<Texture> owner;
    std::uint64_t revision = 0;
    glm::uvec3 size{0};
    Texture::Format format = Texture::Format::R8;
    GLuint id = 0;
  };
  struct TransferKey {
    const TransferFunction* tf;
    float lo, hi;
    bool operator<(const TransferKey& o) const { return std::tie(tf, lo, hi) < std::tie(o.tf, o.lo, o.hi); }
  };
  struct TransferTexture {
    std::weak_ptr<TransferFunction> owner;
    std::uint64_t revision = 0;
    TransferFunction copy;  // revisions can repeat after an assignment; contents cannot lie
    GLuint id = 0;
  };
  struct MeshBuffers {
    std::weak_ptr<Shape> owner;
    GLuint array = 0, vertices = 0, indices = 0;
    GLsizei count = 0;
  };

  void findUniforms() {
    const auto v = [&](const char* name) { return gl_.GetUniformLocation(volumeProgram_, name); };
    vu_.mvp = v("uMVP");
    vu_.orthographic = v("uOrthographic");
    vu_.ray0 = v("uRay0");
    vu_.rayX = v("uRayX");
    vu_.rayY = v("uRayY");
    vu_.eye = v("uEye");
    vu_.viewDirection = v("uViewDirection");
    vu_.eyeDepth = v("uEyeDepth");
    vu_.worldToObject = v("uWorldToObject");
    vu_.boxMin = v("uBoxMin");
    vu_.boxMax = v("uBoxMax");
    vu_.texMin = v("uTexMin");
    vu_.texScale = v("uTexScale");
    vu_.transferMap = v("uTransferMap");
    vu_.exponent = v("uExponent");
    const auto m = [&](const char* name) { return gl_.GetUniformLocation(meshProgram_, name); };
    mu_.mvp = m("uMVP");
    mu_.model = m("uModel");
    mu_.normalMatrix = m("uNormalMatrix");
    mu_.orthographic = m("uOrthographic");
    mu_.eye = m("uEye");
    mu_.viewDirection = m("uViewDirection");
    mu_.diffuse = m("uDiffuse");
    mu_.specular = m("uSpecular");
    mu_.shininess = m("uShininess");
    mu_.lightCount = m("uLightCount");
    mu_.lightPosition = m("uLightPosition");
    mu_.lightColor = m("uLightColor");
    mu_.lightAmbient = m("uLightAmbient");
    GLint previous = 0;
    gl_.GetIntegerv(GL_CURRENT_PROGRAM, &previous);
    gl_.UseProgram(volumeProgram_);
    gl_.Uniform1i(v("uVolume"), 0);
    gl_.Uniform1i(v("uTransfer"), 1);
    gl_.UseProgram(GLuint(previous));
  }

  // One pass over the scene: lights, meshes and volumes with world matrices.
  void collect(Scene& scene) {
    lights_.clear();
    meshItems_.clear();
    volumeItems_.clear();
    Traverse(scene, [&](Node& node, const glm::mat4& world) {
      if (node.Type() == NodeType::Light) {
        const auto& light = static_cast<const Light&>(node);
        if (lights_.size() < kMaxLights)
          lights_.push_back({world * light.Position(), glm::vec3(light.GetColor()), light.Ambient()});
        return;
      }
      if (node.Type() != NodeType::Geometry) return;
      const auto& geometry = static_cast<const Geometry&>(node);
      const Appearance* appearance = geometry.GetAppearance().get();
      for (const auto& shape : geometry.Shapes()) {
        if (!shape) continue;
        if (shape->GetKind() == Shape::Kind::Mesh) {
          meshItems_.push_back({shape, world, appearance ? appearance->GetMaterial() : Material{}});
          continue;
        }
        if (!appearance || appearance->Textures().empty()) continue;
        const auto& texture = appearance->Textures().front();
        if (!texture || texture->Dimension() != 3) continue;
        const auto& cube = static_cast<const VolumeCube&>(*shape);
        VolumeItem item{&cube, world, texture.get(), nullptr};
        item.textureId = volumeTexture(texture);
        const auto& tf =
            appearance->GetTransferFunction() ? appearance->GetTransferFunction() : defaultTransfer_;
        item.transfer = tf.get();
        item.transferId = transferTexture(tf, texture->ValueRange());
        volumeItems_.push_back(item);
      }
    });
  }

  void drawMeshes(const View& view) {
    if (meshItems_.empty()) return;
    gl_.DepthMask(GL_TRUE);
    gl_.Disable(GL_DEPTH_CLAMP);
    gl_.UseProgram(meshProgram_);
    gl_.Uniform1i(mu_.orthographic, view.orthographic);
    gl_.Uniform3fv(mu_.eye, 1, glm::value_ptr(view.eye));
    gl_.Uniform3fv(mu_.viewDirection, 1, glm::value_ptr(view.direction));
    // Without lights a white headlight shines along the view direction.
    std::array<glm::vec4, kMaxLights> positions;
    std::array<glm::vec3, kMaxLights> colors;
    std::array<float, kMaxLights> ambients;
    GLint count = 0;
    if (lights_.empty()) {
      positions[0] = glm::vec4(-view.direction, 0.0f);
      colors[0] = glm::vec3(1.0f);
      ambients[0] = 0.2f;
      count = 1;
    }
    for (const LightItem& l : lights_) {
      positions[std::size_t(count)] = l.position;
      colors[std::size_t(count)] = l.color;
      ambients[std::size_t(count)] = l.ambient;
      ++count;
    }
    gl_.Uniform1i(mu_.lightCount, count);
    gl_.Uniform4fv(mu_.lightPosition, count, glm::value_ptr(positions[0]));
    gl_.Uniform3fv(mu_.lightColor, count, glm::value_ptr(colors[0]));
    gl_.Uniform1fv(mu_.lightAmbient, count, ambients.data());
    for (const MeshItem& item : meshItems_) {
      const MeshBuffers& buffers = meshBuffers(item.mesh);
      if (buffers.count == 0) continue;
      const glm::mat4 mvp = view.viewProjection * item.model;
      const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(item.model)));
      gl_.UniformMatrix4fv(mu_.mvp, 1, GL_FALSE, glm::value_ptr(mvp));
      gl_.UniformMatrix4fv(mu_.model, 1, GL_FALSE, glm::value_ptr(item.model));
      gl_.UniformMatrix3fv(mu_.normalMatrix, 1, GL_FALSE, glm::value_ptr(normalMatrix));
      gl_.Uniform3fv(mu_.diffuse, 1, glm::value_ptr(item.material.diffuse));
      gl_.Uniform3fv(mu_.specular, 1, glm::value_ptr(item.material.specular));
      gl_.Uniform1f(mu_.shininess, item.material.shininess);
      gl_.BindVertexArray(buffers.array);
      gl_.DrawElements(GL_TRIANGLES, buffers.count, GL_UNSIGNED_INT, nullptr);
    }
  }

  void drawVolumes(const View& view) {
    if (volumeItems_.empty()) return;
    for (VolumeItem& item : volumeItems_)
      item.distance =
          glm::length(glm::vec3(item.model * glm::vec4(item.cube->GetBox().Center(), 1.0f)) - view.eye);
    std::stable_sort(volumeItems_.begin(), volumeItems_.end(),
                     [](const VolumeItem& a, const VolumeItem& b) { return a.distance > b.distance; });

    // All slices of all volumes go into one buffer, uploaded once.
    sliceVertices_.clear();
    const double eyeDepth = glm::dot(glm::dvec3(view.direction), glm::dvec3(view.eye));
    for (VolumeItem& item : volumeItems_) {
      const VolumeCube& cube = *item.cube;
      const Box& box = cube.GetBox();
      const float margin = kPolygonMargin * std::max({box.Size().x, box.Size().y, box.Size().z});
      const VolumeSlicer slicer(Box(box.min - margin, box.max + margin), item.model, view.direction,
                                cube.SliceSpacing());
      if (slicer.Count() > kMaxSlices)
        throw RenderError("opengl: a volume needs " + std::to_string(slicer.Count()) + " slices at spacing " +
                          std::to_string(cube.SliceSpacing()) + ", more than " + std::to_string(kMaxSlices));
      item.first = GLint(sliceVertices_.size());
      for (int k = slicer.Back(); k >= slicer.Front(); --k) {
        const float plane = VolumeSlicer::PlaneOffset(k, cube.SliceSpacing());
        // Whole planes lie before the near or beyond the far plane: dropped
        // here by the same test in every brick, never clipped differently.
        const double depth = double(plane) - eyeDepth;
        if (depth <= view.nearPlane || depth >= view.farPlane) continue;
        const SlicePolygon polygon = slicer.Slice(k);
        for (unsigned i = 1; i + 1 < polygon.count; ++i) {
          sliceVertices_.push_back({polygon.vertices[0], plane});
          sliceVertices_.push_back({polygon.vertices[i], plane});
          sliceVertices_.push_back({polygon.vertices[i + 1], plane});
        }
      }
      item.count = GLsizei(sliceVertices_.size()) - item.first;
    }
    if (sliceVertices_.empty()) return;
    gl_.BindBuffer(GL_ARRAY_BUFFER, sliceBuffer_);
    gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(sliceVertices_.size() * sizeof(SliceVertex)),
                   sliceVertices_.data(), GL_STREAM_DRAW);

    gl_.UseProgram(volumeProgram_);
    gl_.BindVertexArray(sliceArray_);
    gl_.Enable(GL_BLEND);
    gl_.BlendEquationSeparate(GL_FUNC_ADD, GL_FUNC_ADD);
    gl_.BlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl_.DepthMask(GL_FALSE);
    // Planes outside near..far were dropped above; clamping keeps the rest whole.
    gl_.Enable(GL_DEPTH_CLAMP);
    // shaders/slice.frag rebuilds the sample point from the pixel centre and
    // the slice's global plane instead of taking the interpolated polygon
    // position: then every brick of a volume computes the same point, bit for
    // bit, for every pixel and plane, and the half-open box test gives each
    // sample to exactly one brick. (Rasterised positions depend on the
    // polygon, which differs per brick.)
    gl_.Uniform1i(vu_.orthographic, view.orthographic);
    gl_.Uniform3fv(vu_.ray0, 1, glm::value_ptr(view.ray0));
    gl_.Uniform3fv(vu_.rayX, 1, glm::value_ptr(view.rayX));
    gl_.Uniform3fv(vu_.rayY, 1, glm::value_ptr(view.rayY));
    gl_.Uniform3fv(vu_.eye, 1, glm::value_ptr(view.eye));
    gl_.Uniform3fv(vu_.viewDirection, 1, glm::value_ptr(view.direction));
    gl_.Uniform1f(vu_.eyeDepth, float(eyeDepth));
    // Texel value v sits at entry v (n - 1) of the n-entry table.
    const float n = float(kTransferEntries);
    gl_.Uniform2f(vu_.transferMap, (n - 1.0f) / n, 0.5f / n);
    for (const VolumeItem& item : volumeItems_) {
      if (item.count == 0) continue;
      const VolumeCube& cube = *item.cube;
      const Box& box = cube.GetBox();
      const Box& texBox = cube.TextureBox();
      const glm::mat4 mvp = view.viewProjection * item.model;
      const glm::mat4 worldToObject = glm::mat4(glm::inverse(glm::dmat4(item.model)));
      const glm::vec3 texScale = (texBox.max - texBox.min) / (box.max - box.min);
      gl_.UniformMatrix4fv(vu_.mvp, 1, GL_FALSE, glm::value_ptr(mvp));
      gl_.UniformMatrix4fv(vu_.worldToObject, 1, GL_FALSE, glm::value_ptr(worldToObject));
      gl_.Uniform3fv(vu_.boxMin, 1, glm::value_ptr(box.min));
      gl_.Uniform3fv(vu_.boxMax, 1, glm::value_ptr(box.max));
      gl_.Uniform3fv(vu_.texMin, 1, glm::value_ptr(texBox.min));
      gl_.Uniform3fv(vu_.texScale, 1, glm::value_ptr(texScale));
      gl_.Uniform1f(vu_.exponent, cube.SliceSpacing() / cube.OpacityUnit());
      gl_.ActiveTexture(GL_TEXTURE0);
      gl_.BindTexture(GL_TEXTURE_3D, item.textureId);
      gl_.ActiveTexture(GL_TEXTURE1);
      gl_.BindTexture(GL_TEXTURE_1D, item.transferId);
      gl_.DrawArrays(GL_TRIANGLES, item.first, item.count);
    }
  }

  GLuint volumeTexture(const std::shared_ptr<Texture>& texture) {
    VolumeTexture& cached = volumes_[texture.get()];
    const bool sameObject = !cached.owner.expired() && cached.owner.lock() == texture;
    if (sameObject && cached.revision == texture->Revision() && cached.id != 0) return cached.id;

    const glm::uvec3 size = texture->Size();
    if (std::max({size.x, size.y, size.z}) > unsigned(max3DSize_))
      throw RenderError("opengl: a " + std::to_string(size.x) + "x" + std::to_string(size.y) + "x" +
                        std::to_string(size.z) + " 3D texture exceeds GL_MAX_3D_TEXTURE_SIZE " +
                        std::to_string(max3DSize_));
    const TextureFormat f = glFormat(texture->GetFormat());
    const bool reuse =
        sameObject && cached.id != 0 && cached.size == size && cached.format == texture->GetFormat();
    if (!cached.id) gl_.GenTextures(1, &cached.id);
    gl_.ActiveTexture(GL_TEXTURE0);
    gl_.BindTexture(GL_TEXTURE_3D, cached.id);
    gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (reuse) {
      gl_.TexSubImage3D(GL_TEXTURE_3D, 0, 0, 0, 0, GLsizei(size.x), GLsizei(size.y), GLsizei(size.z),
                        f.format, f.type, texture->Data().data());
    } else {
      gl_.TexImage3D(GL_TEXTURE_3D, 0, GLint(f.internal), GLsizei(size.x), GLsizei(size.y), GLsizei(size.z),
                     0, f.format, f.type, texture->Data().data());
      gl_.TexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      gl_.TexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      gl_.TexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAX_LEVEL, 0);
      for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
        gl_.TexParameteri(GL_TEXTURE_3D, wrap, GL_CLAMP_TO_EDGE);
    }
    CheckGLError(gl_, "opengl: uploading a " + std::to_string(size.x) + "x" + std::to_string(size.y) + "x" +
                          std::to_string(size.z) + " 3D texture");
    cached.owner = texture;
    cached.revision = texture->Revision();
    cached.size = size;
    cached.format = texture->GetFormat();
    return cached.id;
  }

  GLuint transferTexture(const std::shared_ptr<TransferFunction>& tf, const glm::vec2& range) {
    TransferTexture& cached = transfers_[TransferKey{tf.get(), range.x, range.y}];
    const bool sameObject = !cached.owner.expired() && cached.owner.lock() == tf;
    if (sameObject && cached.id != 0 && cached.revision == tf->Revision() && cached.copy == *tf)
      return cached.id;

    const std::vector<Color> table = tf->Table(range.x, range.y, kTransferEntries);
    const bool fresh = cached.id == 0;
    if (fresh) gl_.GenTextures(1, &cached.id);
    gl_.ActiveTexture(GL_TEXTURE1);
    gl_.BindTexture(GL_TEXTURE_1D, cached.id);
    if (fresh) {
      gl_.TexImage1D(GL_TEXTURE_1D, 0, GL_RGBA32F, GLsizei(kTransferEntries), 0, GL_RGBA, GL_FLOAT,
                     table.data());
      gl_.TexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      gl_.TexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      gl_.TexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAX_LEVEL, 0);
      gl_.TexParameteri(GL_TEXTURE_1D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    } else {
      gl_.TexSubImage1D(GL_TEXTURE_1D, 0, 0, GLsizei(kTransferEntries), GL_RGBA, GL_FLOAT, table.data());
    }
    CheckGLError(gl_, "opengl: uploading a transfer function");
    cached.owner = tf;
    cached.revision = tf->Revision();
    cached.copy = *tf;
    return cached.id;
  }

  const MeshBuffers& meshBuffers(const std::shared_ptr<Shape>& shape) {
    MeshBuffers& cached = meshes_[shape.get()];
    if (cached.array != 0 && cached.owner.lock() == shape) return cached;
    deleteMesh(cached);
    const auto& mesh = static_cast<const Mesh&>(*shape);
    std::vector<float> interleaved;
    interleaved.reserve(mesh.Positions().size() * 6);
    for (std::size_t i = 0; i < mesh.Positions().size(); ++i) {
      const glm::vec3 &p = mesh.Positions()[i], &n = mesh.Normals()[i];
      interleaved.insert(interleaved.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
    }
    gl_.GenVertexArrays(1, &cached.array);
    gl_.GenBuffers(1, &cached.vertices);
    gl_.GenBuffers(1, &cached.indices);
    gl_.BindVertexArray(cached.array);
    gl_.BindBuffer(GL_ARRAY_BUFFER, cached.vertices);
    gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(interleaved.size() * sizeof(float)), interleaved.data(),
                   GL_STATIC_DRAW);
    gl_.EnableVertexAttribArray(0);
    gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    gl_.EnableVertexAttribArray(1);
    gl_.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                            reinterpret_cast<const void*>(3 * sizeof(float)));
    gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, cached.indices);
    gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.Indices().size() * sizeof(std::uint32_t)),
                   mesh.Indices().data(), GL_STATIC_DRAW);
    CheckGLError(gl_, "opengl: uploading a mesh");
    cached.owner = shape;
    cached.count = GLsizei(mesh.Indices().size());
    return cached;
  }

  void deleteMesh(MeshBuffers& m) {
    if (m.array) gl_.DeleteVertexArrays(1, &m.array);
    if (m.vertices) gl_.DeleteBuffers(1, &m.vertices);
    if (m.indices) gl_.DeleteBuffers(1, &m.indices);
    m = MeshBuffers{};
  }

  // Drops the GL copies of textures, transfer functions and meshes that no
  // longer exist, so a freed address cannot alias a new object's cache entry.
  void prune() {
    for (auto it = volumes_.begin(); it != volumes_.end();) {
      if (!it->second.owner.expired()) {
        ++it;
        continue;
      }
      gl_.DeleteTextures(1, &it->second.id);
      it = volumes_.erase(it);
    }
    for (auto it = transfers_.begin(); it != transfers_.end();) {
      if (!it->second.owner.expired()) {
        ++it;
        continue;
      }
      gl_.DeleteTextures(1, &it->second.id);
      it = transfers_.erase(it);
    }
    for (auto it = meshes_.begin(); it != meshes_.end();) {
      if (!it->second.owner.expired()) {
        ++it;
        continue;
      }
      deleteMesh(it->second);
      it = meshes_.erase(it);
    }
  }

  RenderContext& context_;
  const GL& gl_;
  std::shared_ptr<TransferFunction> defaultTransfer_;
  GLuint volumeProgram_ = 0, meshProgram_ = 0;
  GLuint sliceArray_ = 0, sliceBuffer_ = 0;
  GLint max3DSize_ = 0;
  struct {
    GLint mvp, orthographic, ray0, rayX, rayY, eye, viewDirection, eyeDepth, worldToObject, boxMin, boxMax,
        texMin, texScale, transferMap, exponent;
  } vu_{};
  struct {
    GLint mvp, model, normalMatrix, orthographic, eye, viewDirection, diffuse, specular, shininess,
        lightCount, lightPosition, lightColor, lightAmbient;
  } mu_{};
  std::map<const Texture*, VolumeTexture> volumes_;
  std::map<TransferKey, TransferTexture> transfers_;
  std::map<const Shape*, MeshBuffers> meshes_;
  // Reused every frame, so steady-state frames allocate nothing here.
  std::vector<LightItem> lights_;
  std::vector<MeshItem> meshItems_;
  std::vector<VolumeItem> volumeItems_;
  std::vector<SliceVertex> sliceVertices_;
};

SceneRenderer::SceneRenderer(RenderContext& context) : impl_(std::make_unique<Impl>(context)) {}
SceneRenderer::~SceneRenderer() = default;

RenderContext& SceneRenderer::Context() const { return impl_->context(); }

void SceneRenderer::Render(Scene& scene, GLRenderTarget& target, const Config::Renderer& settings) {
  impl_->render(scene, target, settings);
}

}  // namespace aura
