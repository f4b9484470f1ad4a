#include "displayserver/StencilCompositor.h"

#include <cstring>

#include "aura/Error.h"
#include "core/gl/GL.h"

namespace aura {

Image DepthCompositor::Resolve(unsigned width, unsigned height, Image::Format format,
                               std::span<const Tile> byRank) const {
  AURA_ASSERT(!byRank.empty(), "aura::DepthCompositor::Resolve(): no tiles");
  const Region whole{0, 0, width, height};
  for (std::size_t r = 0; r < byRank.size(); ++r) {
    const Tile& t = byRank[r];
    AURA_ASSERT(t.region == whole && t.pixels.Width() == width && t.pixels.Height() == height &&
                    t.pixels.GetFormat() == format && t.depth.size() == whole.Pixels(),
                "aura::DepthCompositor::Resolve(): rank " + std::to_string(r) + "'s tile (region " +
                    t.region.ToString() + ", " + std::to_string(t.depth.size()) +
                    " depths) is not the whole " + whole.ToString() + " frame with a depth per pixel");
  }
  return doResolve(byRank);
}

Image CpuDepthCompositor::doResolve(std::span<const Tile> byRank) const {
  Image out = byRank[0].pixels;
  std::vector<float> nearest = byRank[0].depth;
  const std::size_t bpp = out.BytesPerPixel();
  for (std::size_t r = 1; r < byRank.size(); ++r) {
    const Tile& t = byRank[r];
    for (std::size_t i = 0; i < nearest.size(); ++i) {
      // Strictly nearer: a tie keeps the lower rank, as GL_LESS does.
      if (!(t.depth[i] < nearest[i])) continue;
      nearest[i] = t.depth[i];
      std::memcpy(out.Data() + i * bpp, t.pixels.Data() + i * bpp, bpp);
    }
  }
  return out;
}

StencilCompositor::StencilCompositor(RenderContext& context) : canvas_(context) {}

Image StencilCompositor::doResolve(std::span<const Tile> byRank) const {
  const Tile& first = byRank[0];
  Image out(first.pixels.GetFormat(), first.pixels.Width(), first.pixels.Height());
  const PixelCanvas::Pass pass = canvas_.Begin(out.Width(), out.Height(), out.GetFormat());
  const GL& gl = pass.gl();

  // Thesis: "first the A color and z buffers are copied on the local frame
  // buffer". The depth test must be on for depth to be written at all.
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_ALWAYS);
  gl.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  pass.DrawDepth(first.depth.data());
  gl.Disable(GL_DEPTH_TEST);
  gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  pass.DrawColor(first.pixels.Data());

  for (std::size_t r = 1; r < byRank.size(); ++r) {
    const Tile& t = byRank[r];
    // Depth pass (steps 1-3): stencil 1 where the incoming pixel is nearer.
    // GL_ZERO where the depth test fails writes every pixel's stencil, which
    // stands in for the thesis' glClear of the stencil before each buffer.
    gl.Enable(GL_STENCIL_TEST);
    gl.StencilFunc(GL_ALWAYS, 1, 1);
    gl.StencilOp(GL_KEEP, GL_ZERO, GL_REPLACE);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    gl.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    pass.DrawDepth(t.depth.data());
    // Colour pass (steps 4-5): only where the stencil is 1.
    gl.StencilFunc(GL_EQUAL, 1, 1);
    gl.StencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    gl.Disable(GL_DEPTH_TEST);
    gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    pass.DrawColor(t.pixels.Data());
    gl.Disable(GL_STENCIL_TEST);
  }
  pass.ReadColor(out.Data());
  CheckGLError(gl, "StencilCompositor: compositing " + std::to_string(byRank.size()) + " ranks");
  return out;
}

}  // namespace aura
