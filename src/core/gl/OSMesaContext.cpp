// The default context: Mesa's off-screen renderer (llvmpipe on the CPU).
#include <array>
#include <memory>

#include "aura/Error.h"
#include "core/gl/RenderContext.h"
#include "core/gl/GL.h"
#include "core/gl/GLRenderTarget.h"

// After GL.h: osmesa.h pulls in the legacy GL/gl.h, which must not be the
// first to define the GL types.
#include <GL/osmesa.h>

// Mesa 22.3 never frees what OSMesaCreateContextAttribs and OSMesaMakeCurrent
// allocate for a context (tests/sanitize/osmesa-leak.c shows it without
// Aura). Under LeakSanitizer those calls run with it looking away, so that
// the leaks are not reported and every exit needs no symbolizer.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AURA_LSAN 1
#endif
#elif defined(__SANITIZE_ADDRESS__)
#define AURA_LSAN 1
#endif
#ifdef AURA_LSAN
#include <sanitizer/lsan_interface.h>
#endif

namespace aura {
namespace {

#ifdef AURA_LSAN
using MesaAllocations = __lsan::ScopedDisabler;
#else
struct MesaAllocations {};
#endif

class OSMesaContext final : public RenderContext {
 public:
  explicit OSMesaContext(const Config& config) {
    const RenderTarget::Format format = ParseRenderTargetFormat(config.renderer.framebuffer);
    // Compatibility profile: compositing uses glDrawPixels and the stencil buffer.
    // clang-format off
    const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA,
                              OSMESA_DEPTH_BITS, 0,
                              OSMESA_STENCIL_BITS, 0,
                              OSMESA_ACCUM_BITS, 0,
                              OSMESA_PROFILE, OSMESA_COMPAT_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION, 3,
                              OSMESA_CONTEXT_MINOR_VERSION, 3,
                              0};
    // clang-format on
    {
      [[maybe_unused]] const MesaAllocations unfreed;
      context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    }
    if (!context_) throw RenderError("osmesa: cannot create an OpenGL 3.3 compatibility profile context");
    try {
      makeCurrent();
      LoadGL(gl_, &OSMesaGetProcAddress, "osmesa");
      description_ = "osmesa: " + CheckGLVersion(gl_, "osmesa");
      target_ = std::make_unique<GLRenderTarget>(gl_, config.display.width, config.display.height, format);
    } catch (...) {
      target_.reset();
      OSMesaDestroyContext(context_);
      throw;
    }
  }

  ~OSMesaContext() override {
    // The target's GL objects belong to this context; no throwing here.
    {
      [[maybe_unused]] const MesaAllocations unfreed;
      OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, kBufferSize, kBufferSize);
    }
    target_.reset();
    OSMesaDestroyContext(context_);
  }

  void MakeCurrent() override {
    if (OSMesaGetCurrentContext() != context_) makeCurrent();
  }
  const GL& gl() const override { return gl_; }
  RenderTarget& Target() override { return *target_; }
  std::string Description() const override { return description_; }

 private:
  void makeCurrent() {
    // Everything is drawn into the render target's FBO; the OSMesa buffer
    // only has to exist.
    [[maybe_unused]] const MesaAllocations unfreed;
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, kBufferSize, kBufferSize))
      throw RenderError("osmesa: OSMesaMakeCurrent failed");
  }

  static constexpr int kBufferSize = 4;
  ::OSMesaContext context_ = nullptr;
  std::array<unsigned char, kBufferSize * kBufferSize * 4> buffer_{};
  GL gl_;
  std::string description_;
  std::unique_ptr<GLRenderTarget> target_;
};

}  // namespace

std::unique_ptr<RenderContext> CreateOSMesaContext(const Config& config) {
  return std::make_unique<OSMesaContext>(config);
}

}  // namespace aura
