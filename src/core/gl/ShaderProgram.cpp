#include "core/gl/ShaderProgram.h"

#include <algorithm>
#include <cstddef>
#include <string>

#include "aura/Error.h"

namespace aura {
namespace {

// The info log of a shader (glGetShaderiv, glGetShaderInfoLog) or a program
// (glGetProgramiv, glGetProgramInfoLog).
std::string infoLog(GLuint object, PFNGLGETSHADERIVPROC getiv, PFNGLGETSHADERINFOLOGPROC getLog) {
  GLint length = 0;
  getiv(object, GL_INFO_LOG_LENGTH, &length);
  std::string log(std::size_t(std::max(length, 1)), '\0');
  getLog(object, GLsizei(log.size()), nullptr, log.data());
  return log.c_str();
}

GLuint compileShader(const GL& gl, GLenum kind, const char* source, const char* what) {
  const GLuint shader = gl.CreateShader(kind);
  gl.ShaderSource(shader, 1, &source, nullptr);
  gl.CompileShader(shader);
  GLint ok = GL_FALSE;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return shader;
  const std::string log = infoLog(shader, gl.GetShaderiv, gl.GetShaderInfoLog);
  gl.DeleteShader(shader);
  throw RenderError(std::string("opengl: cannot compile the ") + what + " shader: " + log);
}

}  // namespace

ShaderProgram::ShaderProgram(const GL& gl, const char* vertexSource, const char* fragmentSource, const char* what)
    : gl_(gl) {
  const GLuint vertex = compileShader(gl_, GL_VERTEX_SHADER, vertexSource, what);
  GLuint fragment = 0;
  try {
    fragment = compileShader(gl_, GL_FRAGMENT_SHADER, fragmentSource, what);
  } catch (...) {
    gl_.DeleteShader(vertex);
    throw;
  }
  program_ = gl_.CreateProgram();
  gl_.AttachShader(program_, vertex);
  gl_.AttachShader(program_, fragment);
  gl_.LinkProgram(program_);
  gl_.DeleteShader(vertex);
  gl_.DeleteShader(fragment);
  GLint ok = GL_FALSE;
  gl_.GetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (ok == GL_TRUE) return;
  const std::string log = infoLog(program_, gl_.GetProgramiv, gl_.GetProgramInfoLog);
  gl_.DeleteProgram(program_);
  throw RenderError(std::string("opengl: cannot link the ") + what + " program: " + log);
}

ShaderProgram::~ShaderProgram() { gl_.DeleteProgram(program_); }

GLint ShaderProgram::Uniform(const char* name) const { return gl_.GetUniformLocation(program_, name); }

}  // namespace aura
