#include "core/gl/SceneRenderer.h"

#include "aura/Error.h"
#include "aura/Scene.h"
#include "core/gl/GL.h"
#include "core/gl/GLRenderTarget.h"
#include "core/gl/GLStateGuard.h"
#include "core/gl/GpuCache.h"
#include "core/gl/MeshRenderer.h"
#include "core/gl/RenderContext.h"
#include "core/gl/SceneItems.h"
#include "core/gl/SliceRenderer.h"
#include "core/gl/View.h"

namespace aura {
namespace {

// The cache uploads and the renderers bind the volume on texture unit 0 and
// its transfer table on unit 1.
constexpr unsigned kTextureUnits = 2;

}  // namespace

struct SceneRenderer::Parts {
  explicit Parts(const GL& gl) : cache(gl), volumes(std::make_unique<SliceRenderer>(gl)), meshes(gl) {}

  GpuCache cache;
  std::unique_ptr<VolumeRenderer> volumes;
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
  GLStateGuard guard(gl, kTextureUnits);
  Parts& parts = *parts_;
  parts.cache.Prune();

  gl.BindFramebuffer(GL_FRAMEBUFFER, target.Framebuffer());
  gl.Viewport(0, 0, GLsizei(target.Width()), GLsizei(target.Height()));
  for (GLenum cap : {GL_SCISSOR_TEST, GL_STENCIL_TEST, GL_CULL_FACE, GL_BLEND}) gl.Disable(cap);
  gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  gl.DepthMask(GL_TRUE);
  gl.StencilMask(0xff);
  const float* bg = settings.background;
  gl.ClearColor(bg[0], bg[1], bg[2], bg[3]);
  gl.ClearDepth(1.0);
  gl.ClearStencil(0);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);

  const View view = MakeView(*scene.GetCamera(), target.Width(), target.Height());
  parts.items.Collect(scene, view, parts.cache);
  gl.DepthFunc(GL_LESS);
  // Without meshes the depth buffer holds only the clear value, which every
  // sample before the far plane passes: skipping the test saves its memory traffic.
  if (parts.items.Meshes().empty()) {
    gl.Disable(GL_DEPTH_TEST);
  } else {
    gl.Enable(GL_DEPTH_TEST);
  }
  parts.meshes.Draw(view, parts.items, parts.cache);
  parts.volumes->Draw(view, parts.items);
  CheckGLError(gl, "opengl: rendering the frame");
}

}  // namespace aura
