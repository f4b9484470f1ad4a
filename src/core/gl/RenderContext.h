// The OpenGL context of a process: OSMesa, EGL (surfaceless or a GPU device)
// or a GLFW window. Internal: apps and processors outside src/ see only
// RenderTarget.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "aura/Config.h"
#include "aura/Event.h"
#include "aura/Image.h"

namespace aura {

struct GL;
class RenderTarget;

class RenderContext {
 public:
  // By <Renderer context>: "osmesa", "egl" or "glfw". The render target has
  // the Display size and the Renderer framebuffer format. Throws RenderError
  // saying what failed (no display, no EGL device, GL version too old, ...).
  static std::unique_ptr<RenderContext> Create(const Config& config);
  virtual ~RenderContext() = default;

  virtual void MakeCurrent() = 0;
  virtual const GL& gl() const = 0;             // functions of this context
  virtual RenderTarget& Target() = 0;           // the FBO processors render into
  virtual std::string Description() const = 0;  // e.g. "osmesa: llvmpipe (LLVM 15), OpenGL 4.5"

  // Window contexts show the image and swap, poll and retitle the window;
  // headless ones do nothing.
  virtual void Present(const Image& image) { (void)image; }
  virtual std::vector<InputEvent> PollEvents() { return {}; }
  virtual bool ShouldClose() const { return false; }
  virtual void SetTitle(const std::string& title) { (void)title; }
  // Where a window's input arrives (the X connection's socket), for a
  // caller that waits on it rather than polling; -1 for headless contexts.
  virtual int EventFd() const { return -1; }
};

// The back ends behind RenderContext::Create, one per file (OSMesaContext.cpp,
// EGLContext.cpp, GlfwContext.cpp). Each returns its context current.
std::unique_ptr<RenderContext> CreateOSMesaContext(const Config& config);
std::unique_ptr<RenderContext> CreateEGLContext(const Config& config);
std::unique_ptr<RenderContext> CreateGlfwContext(const Config& config);

}  // namespace aura
