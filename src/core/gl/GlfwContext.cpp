// A window through GLFW: rendering still goes into the FBO; Present() shows
// an image in the window and swaps.
#include <cmath>
#include <memory>

#include "aura/Error.h"
#include "core/gl/RenderContext.h"
#include "core/gl/GL.h"
#include "core/gl/GLRenderTarget.h"
#include "core/gl/Letterbox.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace aura {
namespace {

// At the end of the file: Xlib's macros (None, Success, Bool) would break GL.h here.
int x11ConnectionFd();

std::string glfwErrorText() {
  const char* description = nullptr;
  if (glfwGetError(&description) != GLFW_NO_ERROR && description) return description;
  return "unknown GLFW error";
}

// glfwInit/glfwTerminate are process-wide; windows share one initialisation.
int gWindows = 0;

class GlfwContext final : public RenderContext {
 public:
  explicit GlfwContext(const Config& config) {
    const RenderTarget::Format format = ParseRenderTargetFormat(config.renderer.framebuffer);
    if (gWindows == 0 && !glfwInit())
      throw RenderError("glfw: cannot create a window (no DISPLAY?): " + glfwErrorText());
    ++gWindows;
    // Compatibility profile: compositing uses glDrawPixels and the stencil buffer.
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_COMPAT_PROFILE);
    // Only images are blitted into the window; depth lives in the FBO.
    glfwWindowHint(GLFW_DEPTH_BITS, 0);
    glfwWindowHint(GLFW_STENCIL_BITS, 0);
    window_ = glfwCreateWindow(int(config.display.width), int(config.display.height),
                               config.display.title.c_str(), nullptr, nullptr);
    if (!window_) {
      const std::string why = glfwErrorText();
      release();
      throw RenderError("glfw: cannot create a window (no DISPLAY?): " + why);
    }
    glfwSetWindowUserPointer(window_, this);
    glfwSetKeyCallback(window_, &GlfwContext::onKey);
    glfwSetMouseButtonCallback(window_, &GlfwContext::onMouseButton);
    glfwSetCursorPosCallback(window_, &GlfwContext::onCursor);
    glfwSetScrollCallback(window_, &GlfwContext::onScroll);
    glfwSetWindowCloseCallback(window_, &GlfwContext::onClose);
    glfwSetFramebufferSizeCallback(window_, &GlfwContext::onResize);
    glfwSetWindowRefreshCallback(window_, [](GLFWwindow* w) { self(w).refresh_ = true; });
    try {
      glfwMakeContextCurrent(window_);
      // Frame rates are measured, so no waiting for vertical sync.
      glfwSwapInterval(0);
      LoadGL(gl_, &glfwGetProcAddress, "glfw");
      description_ = "glfw: " + CheckGLVersion(gl_, "glfw");
      target_ = std::make_unique<GLRenderTarget>(gl_, config.display.width, config.display.height, format);
    } catch (...) {
      target_.reset();
      release();
      throw;
    }
  }

  ~GlfwContext() override {
    glfwMakeContextCurrent(window_);
    if (presentFramebuffer_) gl_.DeleteFramebuffers(1, &presentFramebuffer_);
    if (presentTexture_) gl_.DeleteTextures(1, &presentTexture_);
    target_.reset();
    release();
  }

  void MakeCurrent() override {
    if (glfwGetCurrentContext() != window_) glfwMakeContextCurrent(window_);
  }
  const GL& gl() const override { return gl_; }
  RenderTarget& Target() override { return *target_; }
  std::string Description() const override { return description_; }

  void Present(const Image& image) override {
    MakeCurrent();
    upload(image);
    show();
  }

  std::vector<InputEvent> PollEvents() override {
    glfwPollEvents();
    // Uncovered or remapped: the window's pixels are gone until the next
    // frame, which may be seconds away, so the last one is shown again.
    if (refresh_ && presentTexture_) {
      MakeCurrent();
      show();
    }
    refresh_ = false;
    std::vector<InputEvent> out;
    out.swap(events_);
    return out;
  }

  bool ShouldClose() const override { return glfwWindowShouldClose(window_) != 0; }
  void SetTitle(const std::string& title) override { glfwSetWindowTitle(window_, title.c_str()); }
  int EventFd() const override { return x11ConnectionFd(); }

 private:
  // The uploaded image, blitted letterboxed into the window (black bars
  // where the aspects differ, not a stretched frame), and the swap.
  void show() {
    int width = 0, height = 0;
    glfwGetFramebufferSize(window_, &width, &height);
    const Letterbox box = Letterbox::Fit(presentWidth_, presentHeight_, width, height);
    const GLint x0 = GLint(std::lround(box.x)), x1 = GLint(std::lround(box.x + box.width));
    // GL's rows count from the bottom; the box is centred, so its bottom bar
    // is as high as its top one.
    const GLint y0 = GLint(std::lround(box.y)), y1 = GLint(std::lround(box.y + box.height));
    const GLboolean scissor = gl_.IsEnabled(GL_SCISSOR_TEST);
    gl_.Disable(GL_SCISSOR_TEST);
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, presentFramebuffer_);
    gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    if (x0 > 0 || y0 > 0 || x1 < width || y1 < height) {
      GLfloat clear[4];
      gl_.GetFloatv(GL_COLOR_CLEAR_VALUE, clear);
      gl_.ClearColor(0, 0, 0, 1);
      gl_.Clear(GL_COLOR_BUFFER_BIT);
      gl_.ClearColor(clear[0], clear[1], clear[2], clear[3]);
    }
    // Premultiplied colour over black is the colour itself: a plain copy.
    gl_.BlitFramebuffer(0, 0, GLint(presentWidth_), GLint(presentHeight_), x0, y0, x1, y1, GL_COLOR_BUFFER_BIT,
                        GL_LINEAR);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, target_->Framebuffer());
    if (scissor) gl_.Enable(GL_SCISSOR_TEST);
    CheckGLError(gl_, "glfw: presenting the image");
    glfwSwapBuffers(window_);
  }

  void release() {
    if (window_) glfwDestroyWindow(window_);
    window_ = nullptr;
    if (--gWindows == 0) glfwTerminate();
  }

  // The image goes into a texture of its own: it may be a composited frame
  // that never was in the render target.
  void upload(const Image& image) {
    const bool bytes = image.GetFormat() == Image::Format::RGBA8;
    GLint previousTexture = 0, alignment = 4;
    gl_.GetIntegerv(GL_TEXTURE_BINDING_2D, &previousTexture);
    gl_.GetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
    gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (!presentTexture_) {
      gl_.GenTextures(1, &presentTexture_);
      gl_.GenFramebuffers(1, &presentFramebuffer_);
    }
    gl_.BindTexture(GL_TEXTURE_2D, presentTexture_);
    const GLenum type = bytes ? GL_UNSIGNED_BYTE : GL_FLOAT;
    if (image.Width() != presentWidth_ || image.Height() != presentHeight_ || bytes != presentBytes_) {
      gl_.TexImage2D(GL_TEXTURE_2D, 0, bytes ? GL_RGBA8 : GL_RGBA32F, GLsizei(image.Width()),
                     GLsizei(image.Height()), 0, GL_RGBA, type, image.Data());
      gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
      gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, presentFramebuffer_);
      gl_.FramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, presentTexture_, 0);
      presentWidth_ = image.Width();
      presentHeight_ = image.Height();
      presentBytes_ = bytes;
    } else {
      gl_.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, GLsizei(image.Width()), GLsizei(image.Height()), GL_RGBA,
                        type, image.Data());
    }
    gl_.BindTexture(GL_TEXTURE_2D, GLuint(previousTexture));
    gl_.PixelStorei(GL_UNPACK_ALIGNMENT, alignment);
  }

  static GlfwContext& self(GLFWwindow* window) {
    return *static_cast<GlfwContext*>(glfwGetWindowUserPointer(window));
  }
  static void onKey(GLFWwindow* window, int key, int /*scancode*/, int action, int mods) {
    InputEvent e;
    e.kind = InputEvent::Kind::Key;
    e.key = key;
    e.action = action;
    e.mods = mods;
    e.time = InputClock();
    self(window).events_.push_back(e);
  }
  static void onMouseButton(GLFWwindow* window, int button, int action, int mods) {
    InputEvent e;
    e.kind = InputEvent::Kind::MouseButton;
    e.key = button;
    e.action = action;
    e.mods = mods;
    // Where the pointer was at the press, as its last motion said: on X11
    // glfwGetCursorPos asks the server for where it is now, which may be at
    // the end of a drag whose motions are still queued behind the press.
    GlfwContext& context = self(window);
    if (context.cursorKnown_) {
      e.x = context.cursorX_;
      e.y = context.cursorY_;
    } else {
      glfwGetCursorPos(window, &e.x, &e.y);
    }
    e.time = InputClock();
    context.events_.push_back(e);
  }
  static void onCursor(GLFWwindow* window, double x, double y) {
    InputEvent e;
    e.kind = InputEvent::Kind::MouseMove;
    e.x = x;
    e.y = y;
    e.time = InputClock();
    GlfwContext& context = self(window);
    context.cursorKnown_ = true;
    context.cursorX_ = x;
    context.cursorY_ = y;
    context.events_.push_back(e);
  }
  static void onScroll(GLFWwindow* window, double x, double y) {
    InputEvent e;
    e.kind = InputEvent::Kind::Scroll;
    e.x = x;
    e.y = y;
    e.time = InputClock();
    self(window).events_.push_back(e);
  }
  static void onClose(GLFWwindow* window) {
    InputEvent e;
    e.kind = InputEvent::Kind::Close;
    e.time = InputClock();
    self(window).events_.push_back(e);
  }
  static void onResize(GLFWwindow* window, int width, int height) {
    InputEvent e;
    e.kind = InputEvent::Kind::Resize;
    e.x = width;
    e.y = height;
    e.time = InputClock();
    self(window).events_.push_back(e);
  }

  GLFWwindow* window_ = nullptr;
  GL gl_;
  std::string description_;
  std::unique_ptr<GLRenderTarget> target_;
  std::vector<InputEvent> events_;
  bool cursorKnown_ = false;  // after the first motion: where it put the pointer
  double cursorX_ = 0, cursorY_ = 0;
  bool refresh_ = false;  // the window wants its pixels again
  GLuint presentTexture_ = 0;
  GLuint presentFramebuffer_ = 0;
  unsigned presentWidth_ = 0, presentHeight_ = 0;
  bool presentBytes_ = true;
};

}  // namespace

std::unique_ptr<RenderContext> CreateGlfwContext(const Config& config) {
  return std::make_unique<GlfwContext>(config);
}

}  // namespace aura

// GLFW 3.3 on Debian is X11 only. Its glfw3native.h wants Xrandr's headers
// too, so the one function is declared here; ConnectionNumber reads the
// Display's fd without linking libX11 here.
#include <X11/Xlib.h>
extern "C" Display* glfwGetX11Display(void);

namespace aura {
namespace {

int x11ConnectionFd() {
  Display* display = glfwGetX11Display();
  return display ? ConnectionNumber(display) : -1;
}

}  // namespace
}  // namespace aura
