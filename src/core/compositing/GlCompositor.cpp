#include "core/compositing/GlCompositor.h"

#include "aura/Config.h"
#include "aura/Error.h"
#include "core/compositing/CpuCompositor.h"

namespace aura {

GlCompositor::GlCompositor(RenderContext& context, AlphaMode mode) : canvas_(context) {
  AURA_ASSERT(mode == AlphaMode::Premultiplied,
              "aura::GlCompositor: straight alpha (thesis eq. 4.4) is CPU-only: it divides by the new alpha per "
              "pixel, which GL blending cannot; use a CpuCompositor");
}

void GlCompositor::doOver(Image& image, const Region& region, const std::byte* incoming, Side side) const {
  const PixelCanvas::Pass pass = canvas_.Begin(region.w, region.h, image.GetFormat());
  const GL& gl = pass.gl();
  // Whole rows are contiguous in the image: no packing either way.
  const bool wholeRows = region.x == 0 && region.w == image.Width();
  std::byte* rows = image.Data() + std::size_t(region.y) * image.Width() * image.BytesPerPixel();
  std::vector<std::byte> packed;
  if (!wholeRows) packed = PackRegion(image, region);
  pass.DrawColor(wholeRows ? rows : packed.data());

  gl.Enable(GL_BLEND);
  gl.BlendEquationSeparate(GL_FUNC_ADD, GL_FUNC_ADD);
  if (side == Side::Front)
    gl.BlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  else
    gl.BlendFuncSeparate(GL_ONE_MINUS_DST_ALPHA, GL_ONE, GL_ONE_MINUS_DST_ALPHA, GL_ONE);
  pass.DrawColor(incoming);
  gl.Disable(GL_BLEND);

  if (wholeRows) {
    pass.ReadColor(rows);
  } else {
    pass.ReadColor(packed.data());
    UnpackRegion(packed, region, image);
  }
  CheckGLError(gl, "GlCompositor: compositing region " + region.ToString());
}

std::unique_ptr<Compositor> CreateCompositor(const Config& config, RenderContext* context) {
  const AlphaMode mode = config.sortLast.premultiplied ? AlphaMode::Premultiplied : AlphaMode::Straight;
  if (config.sortLast.compose != "gl") return std::make_unique<CpuCompositor>(mode);
  if (mode == AlphaMode::Straight)
    throw ConfigError(config.file.empty() ? "aura.cfg" : config.file, 0, "SortLast.compose", "gl",
                      "cpu when premultiplied=\"off\": straight alpha (thesis eq. 4.4) divides per pixel, which GL "
                      "blending cannot");
  AURA_ASSERT(context, "aura::CreateCompositor(): compose=\"gl\" needs a GL context");
  return std::make_unique<GlCompositor>(*context);
}

}  // namespace aura
