#include "core/gl/GL.h"

#include <cstdio>

#include "aura/Error.h"

namespace aura {
namespace {

std::string errorName(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "unknown";
  }
}

std::string glString(const GL& gl, GLenum name) {
  const GLubyte* s = gl.GetString(name);
  return s ? reinterpret_cast<const char*>(s) : "(unknown)";
}

}  // namespace

void LoadGL(GL& gl, GLGetProcAddress getProcAddress, const std::string& who) {
#define AURA_GL_LOAD(type, name)                                \
  gl.name = reinterpret_cast<type>(getProcAddress("gl" #name)); \
  if (!gl.name) throw RenderError(who + ": OpenGL function gl" #name " is not available");
  AURA_GL_FUNCTIONS(AURA_GL_LOAD)
#undef AURA_GL_LOAD
}

std::string CheckGLVersion(const GL& gl, const std::string& who) {
  GLint major = 0, minor = 0;
  gl.GetIntegerv(GL_MAJOR_VERSION, &major);
  gl.GetIntegerv(GL_MINOR_VERSION, &minor);
  const std::string version = glString(gl, GL_VERSION);
  if (major < 3 || (major == 3 && minor < 3))
    throw RenderError(who + ": OpenGL 3.3 or newer is needed, the context has \"" + version + "\"");
  return glString(gl, GL_RENDERER) + ", OpenGL " + version;
}

void CheckGLError(const GL& gl, const std::string& what) {
  const GLenum e = gl.GetError();
  if (e == GL_NO_ERROR) return;
  // GL keeps one flag per error kind; drain them so the next check starts clean.
  for (int i = 0; i < 8 && gl.GetError() != GL_NO_ERROR; ++i) {
  }
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", unsigned(e));
  throw RenderError(what + ": OpenGL error " + code + " (" + errorName(e) + ")");
}

}  // namespace aura
