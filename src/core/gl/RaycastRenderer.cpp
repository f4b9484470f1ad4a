#include "core/gl/RaycastRenderer.h"

#include <array>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "aura/Shape.h"
#include "aura/Texture.h"
#include "core/gl/GpuCache.h"
#include "core/gl/SceneItems.h"
#include "core/gl/View.h"
#include "core/gl/shaders/raycast.frag.h"
#include "core/gl/shaders/raycast.vert.h"
#include "core/scene/Sampling.h"

namespace aura {
namespace {

// The 12 triangles of the unit cube [0, 1]^3, counter-clockwise from
// outside; the vertex positions are scaled to each box on the CPU.
std::array<glm::vec3, 36> unitCube() {
  const glm::vec3 c[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
  std::array<glm::vec3, 36> out{};
  std::size_t i = 0;
  for (const auto& f : faces)
    for (int v : {0, 1, 2, 0, 2, 3}) out[i++] = c[f[v]];
  return out;
}

}  // namespace

RaycastRenderer::Uniforms RaycastRenderer::locate(const VolumeProgram& program) {
  const auto u = [&](const char* name) { return program.Uniform(name); };
  return {.mvp = u("uMVP"), .depthRange = u("uDepthRange"), .step = u("uStep"), .termination = u("uTermination"),
          .skipping = u("uSkipping"), .jitter = u("uJitter"), .refinement = u("uRefinement"),
          .blockScale = u("uBlockScale"), .meshDepth = u("uMeshDepth")};
}

RaycastRenderer::RaycastRenderer(const GL& gl)
    : gl_(gl), programs_(gl, shaders::kRaycastVert, shaders::kRaycastFrag, "ray casting", &locate) {
  gl_.GenVertexArrays(1, &array_);
  gl_.GenBuffers(1, &buffer_);
  gl_.BindVertexArray(array_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, buffer_);
  const std::array<glm::vec3, 36> cube = unitCube();
  gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(sizeof cube), cube.data(), GL_STATIC_DRAW);
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
  gl_.GenTextures(1, &depth_);
}

RaycastRenderer::~RaycastRenderer() {
  gl_.DeleteVertexArrays(1, &array_);
  gl_.DeleteBuffers(1, &buffer_);
  gl_.DeleteTextures(1, &depth_);
}

// The meshes' depth buffer as a texture the rays read: they stop where a
// mesh hides the volume, as the depth test does for slices.
void RaycastRenderer::copyDepth(GLsizei width, GLsizei height) {
  gl_.ActiveTexture(GL_TEXTURE0 + GpuCache::kDepthUnit);
  gl_.BindTexture(GL_TEXTURE_2D, depth_);
  if (width != depthWidth_ || height != depthHeight_) {
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, width, height, 0, GL_DEPTH_COMPONENT, GL_FLOAT,
                   nullptr);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    depthWidth_ = width;
    depthHeight_ = height;
  }
  gl_.CopyTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 0, 0, width, height);
}

void RaycastRenderer::Draw(const View& view, const SceneItems& items, const Config::Renderer& settings) {
  const std::vector<VolumeItem>& volumes = items.Volumes();
  if (volumes.empty()) return;
  const bool meshes = !items.Meshes().empty();
  if (meshes) {
    GLint viewport[4];
    gl_.GetIntegerv(GL_VIEWPORT, viewport);
    copyDepth(viewport[2], viewport[3]);
  }
  const auto& [program, u] = programs_.For(settings);
  program.SetFrame(view, items.Lights());
  gl_.Uniform2f(u.depthRange, float(view.nearPlane), float(view.farPlane));
  gl_.Uniform1f(u.termination, settings.earlyTermination);
  gl_.Uniform1i(u.meshDepth, meshes);
  gl_.Uniform1i(u.jitter, settings.jitter);
  gl_.Uniform1i(u.refinement, GLint(settings.refinement));
  gl_.BindVertexArray(array_);
  // Back faces only: one fragment per pixel, also with the eye inside the
  // box; depth clamping keeps faces beyond the near and far planes, which
  // the shader applies to the samples itself.
  gl_.Disable(GL_DEPTH_TEST);
  gl_.DepthMask(GL_FALSE);
  gl_.Enable(GL_CULL_FACE);
  gl_.CullFace(GL_FRONT);
  gl_.Enable(GL_DEPTH_CLAMP);
  gl_.Enable(GL_BLEND);
  gl_.BlendEquationSeparate(GL_FUNC_ADD, GL_FUNC_ADD);
  gl_.BlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  for (const VolumeItem& item : volumes) {
    program.SetVolume(item);
    const Box& box = item.cube->GetBox();
    // The unit cube scaled onto the box: object space.
    const glm::mat4 boxToObject = glm::scale(glm::translate(glm::mat4(1.0f), box.min), box.Size());
    const glm::mat4 mvp = view.viewProjection * item.model * boxToObject;
    gl_.UniformMatrix4fv(u.mvp, 1, GL_FALSE, glm::value_ptr(mvp));
    gl_.Uniform1f(u.step, item.step);
    gl_.Uniform1i(u.skipping, item.blockId != 0);
    const glm::vec3 blockScale = glm::vec3(item.texture->Size()) / float(SkipBlockSide(item.texture->Size()));
    gl_.Uniform3fv(u.blockScale, 1, glm::value_ptr(blockScale));
    gl_.DrawArrays(GL_TRIANGLES, 0, 36);
  }
}

}  // namespace aura
