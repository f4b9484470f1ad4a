// A headless context through EGL: a GPU device when there is one, else
// Mesa's surfaceless platform (llvmpipe). Plain eglGetDisplay needs X.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>

#include "aura/Error.h"
#include "core/gl/RenderContext.h"
#include "core/gl/GL.h"
#include "core/gl/GLRenderTarget.h"

namespace aura {
namespace {

std::string eglErrorText() {
  const EGLint e = eglGetError();
  switch (e) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    default: {
      char code[16];
      std::snprintf(code, sizeof code, "0x%04x", unsigned(e));
      return code;
    }
  }
}

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

// EGL displays are per-process singletons and eglTerminate ends every
// context on them, so contexts share one initialisation per display.
std::mutex gDisplayMutex;
std::map<EGLDisplay, int> gDisplayUsers;

bool initializeDisplay(EGLDisplay display) {
  std::lock_guard lock(gDisplayMutex);
  if (gDisplayUsers[display]++ > 0) return true;
  if (eglInitialize(display, nullptr, nullptr)) return true;
  gDisplayUsers.erase(display);
  return false;
}

void releaseDisplay(EGLDisplay display) {
  std::lock_guard lock(gDisplayMutex);
  if (--gDisplayUsers[display] > 0) return;
  gDisplayUsers.erase(display);
  eglTerminate(display);
}

struct Candidate {
  std::string name;  // for Description() and error messages
  EGLenum platform;
  void* native;
};

class EglContext final : public RenderContext {
 public:
  explicit EglContext(const Config& config) {
    const RenderTarget::Format format = ParseRenderTargetFormat(config.renderer.framebuffer);
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto getPlatformDisplay =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!hasExtension(clientExtensions, "EGL_EXT_platform_base") || !getPlatformDisplay)
      throw RenderError("egl: EGL_EXT_platform_base is not supported, so no headless display can be opened");

    std::string failures;
    for (const Candidate& c : candidates(clientExtensions)) {
      std::string why;
      if (open(c, getPlatformDisplay, why)) {
        try {
          LoadGL(gl_, &eglGetProcAddress, "egl");
          description_ = "egl (" + c.name + "): " + CheckGLVersion(gl_, "egl");
          target_ =
              std::make_unique<GLRenderTarget>(gl_, config.display.width, config.display.height, format);
        } catch (...) {
          close();
          throw;
        }
        return;
      }
      failures += (failures.empty() ? "" : "; ") + c.name + ": " + why;
    }
    throw RenderError("egl: no display gives an OpenGL 3.3 compatibility context (" +
                      (failures.empty() ? std::string("no EGL platform for headless rendering") : failures) +
                      ")");
  }

  ~EglContext() override {
    eglMakeCurrent(display_, surface_, surface_, context_);
    target_.reset();
    close();
  }

  void MakeCurrent() override {
    if (eglGetCurrentContext() == context_) return;
    if (!eglMakeCurrent(display_, surface_, surface_, context_))
      throw RenderError("egl: eglMakeCurrent failed: " + eglErrorText());
  }
  const GL& gl() const override { return gl_; }
  RenderTarget& Target() override { return *target_; }
  std::string Description() const override { return description_; }

 private:
  // GPU devices first (the NVIDIA driver offers only the device platform),
  // then Mesa's surfaceless platform, then any device (Mesa's software one).
  static std::vector<Candidate> candidates(const char* clientExtensions) {
    std::vector<Candidate> hardware, software;
    auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    auto queryDeviceString =
        reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
    if (hasExtension(clientExtensions, "EGL_EXT_platform_device") && queryDevices && queryDeviceString) {
      EGLDeviceEXT devices[16];
      EGLint count = 0;
      if (queryDevices(16, devices, &count)) {
        for (EGLint i = 0; i < count; ++i) {
          const bool isSoftware =
              hasExtension(queryDeviceString(devices[i], EGL_EXTENSIONS), "EGL_MESA_device_software");
          (isSoftware ? software : hardware)
              .push_back({"device " + std::to_string(i), EGL_PLATFORM_DEVICE_EXT, devices[i]});
        }
      }
    }
    std::vector<Candidate> out = hardware;
    if (hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless"))
      out.push_back({"surfaceless", EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY});
    out.insert(out.end(), software.begin(), software.end());
    return out;
  }

  bool open(const Candidate& c, PFNEGLGETPLATFORMDISPLAYEXTPROC getPlatformDisplay, std::string& why) {
    EGLDisplay display = getPlatformDisplay(c.platform, c.native, nullptr);
    if (display == EGL_NO_DISPLAY) {
      why = "eglGetPlatformDisplayEXT failed: " + eglErrorText();
      return false;
    }
    if (!initializeDisplay(display)) {
      why = "eglInitialize failed: " + eglErrorText();
      return false;
    }
    display_ = display;
    const auto fail = [&](const std::string& what) {
      why = what + ": " + eglErrorText();
      close();
      return false;
    };
    if (!eglBindAPI(EGL_OPENGL_API)) return fail("eglBindAPI(EGL_OPENGL_API) failed");
    const bool surfaceless =
        hasExtension(eglQueryString(display_, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context");
    // clang-format off
    const EGLint configAttributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                       EGL_SURFACE_TYPE, surfaceless ? 0 : EGL_PBUFFER_BIT,
                                       EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
                                       EGL_NONE};
    // clang-format on
    EGLConfig eglConfig = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(display_, configAttributes, &eglConfig, 1, &count) || count < 1)
      return fail("no EGL config renders OpenGL");
    // Compatibility profile: compositing uses glDrawPixels and the stencil buffer.
    // clang-format off
    const EGLint contextAttributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3,
                                        EGL_CONTEXT_MINOR_VERSION, 3,
                                        EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                                        EGL_NONE};
    // clang-format on
    context_ = eglCreateContext(display_, eglConfig, EGL_NO_CONTEXT, contextAttributes);
    if (context_ == EGL_NO_CONTEXT) return fail("cannot create an OpenGL 3.3 compatibility context");
    if (!surfaceless) {
      // We draw into an FBO, so a 1x1 pbuffer only makes the context current.
      const EGLint pbufferAttributes[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
      surface_ = eglCreatePbufferSurface(display_, eglConfig, pbufferAttributes);
      if (surface_ == EGL_NO_SURFACE) return fail("cannot create a 1x1 pbuffer");
    }
    if (!eglMakeCurrent(display_, surface_, surface_, context_)) return fail("eglMakeCurrent failed");
    return true;
  }

  void close() {
    if (display_ == EGL_NO_DISPLAY) return;
    if (eglGetCurrentContext() == context_)
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    releaseDisplay(display_);
    display_ = EGL_NO_DISPLAY;
    surface_ = EGL_NO_SURFACE;
    context_ = EGL_NO_CONTEXT;
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLSurface surface_ = EGL_NO_SURFACE;
  ::EGLContext context_ = EGL_NO_CONTEXT;
  GL gl_;
  std::string description_;
  std::unique_ptr<GLRenderTarget> target_;
};

}  // namespace

std::unique_ptr<RenderContext> CreateEGLContext(const Config& config) {
  return std::make_unique<EglContext>(config);
}

}  // namespace aura
