// A GLSL program linked from one vertex and one fragment shader.
#pragma once

#include "core/gl/GL.h"

namespace aura {

// Needs its context current for every call, the destructor included.
class ShaderProgram {
 public:
  // RenderError "opengl: cannot compile the <what> shader: <log>" or
  // "opengl: cannot link the <what> program: <log>", with the driver's log.
  ShaderProgram(const GL& gl, const char* vertexSource, const char* fragmentSource, const char* what);
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  GLuint Id() const { return program_; }
  GLint Uniform(const char* name) const;  // its location; -1 if the program has no such active uniform

 private:
  const GL& gl_;
  GLuint program_ = 0;
};

}  // namespace aura
