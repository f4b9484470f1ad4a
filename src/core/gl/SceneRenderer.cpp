#include "core/gl/SceneRenderer.h"

#include <string>

#include "aura/Error.h"
#include "aura/Scene.h"
#include "core/gl/GL.h"
#include "core/gl/GLRenderTarget.h"
#include "core/gl/GLStateGuard.h"
#include "core/gl/GpuCache.h"
#include "core/gl/MeshRenderer.h"
#include "core/gl/RenderContext.h"
#include "core/gl/SceneItems.h"
#include "core/gl/RaycastRenderer.h"
#include "core/gl/SliceRenderer.h"
#include "core/gl/View.h"

namespace aura {

struct SceneRenderer::Parts {
  explicit Parts(const GL& gl) : gl(gl), cache(gl), meshes(gl) {}

  // The renderer of <Renderer method>, compiled on first use.
  VolumeRenderer& volumes(const std::string& method) {
    if (method == "slicing") {
      if (!slicing) slicing = std::make_unique<SliceRenderer>(gl);
      return *slicing;
    }
    if (!raycast) raycast = std::make_unique<RaycastRenderer>(gl);
    return *raycast;
  }

  const GL& gl;
  GpuCache cache;
  std::unique_ptr<VolumeRenderer> raycast, slicing;
  MeshRenderer meshes;
  SceneItems items;
};

SceneRenderer::SceneRenderer(RenderContext& context) : context_(context) {
  const GL& gl = context_.gl();
  GLStateGuard guard(gl);  // the parts bind their programs and vertex arrays as they are made
  parts_ = std::make_unique<Parts>(gl);
  CheckGLError(gl, "opengl: setting up");
}

SceneRenderer::~SceneRenderer() {
  try {
    context_.MakeCurrent();
  } catch (const RenderError&) {
    // The context is gone, and its GL objects with it. Deleting their names
    // now could delete another context's objects: the parts are left as they are.
    (void)parts_.release();
  }
}

void SceneRenderer::Render(Scene& scene, GLRenderTarget& target, const Config::Renderer& settings) {
  context_.MakeCurrent();
  const GL& gl = context_.gl();
  GLStateGuard guard(gl, GpuCache::kUnits);
  Parts& parts = *parts_;
  parts.cache.Prune();

  gl.BindFramebuffer(GL_FRAMEBUFFER, target.Framebuffer());
  gl.Viewport(0, 0, GLsizei(target.Width()), GLsizei(target.Height()));
  for (GLenum cap : {GL_SCISSOR_TEST, GL_STENCIL_TEST, GL_CULL_FACE, GL_BLEND}) gl.Disable(cap);
  gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  gl.DepthMask(GL_TRUE);
  gl.StencilMask(0xff);
  // Transparent: the background goes under the finished frame
  // (Compositor::OverBackground), after compositing, never under a brick.
  gl.ClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  gl.ClearDepth(1.0);
  gl.ClearStencil(0);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);

  const View view = MakeView(*scene.GetCamera(), target.Width(), target.Height());
  parts.items.Collect(scene, view, parts.cache, settings);
  gl.DepthFunc(GL_LESS);
  // Without meshes the depth buffer holds only the clear value, which every
  // sample before the far plane passes: skipping the test saves its memory traffic.
  if (parts.items.Meshes().empty()) {
    gl.Disable(GL_DEPTH_TEST);
  } else {
    gl.Enable(GL_DEPTH_TEST);
  }
  parts.meshes.Draw(view, parts.items, parts.cache);
  parts.volumes(settings.method).Draw(view, parts.items, settings);
  CheckGLError(gl, "opengl: rendering the frame");
}

}  // namespace aura
