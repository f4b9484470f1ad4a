#include <gtest/gtest.h>

#include <string>

#include "aura/Error.h"
#include "core/gl/GL.h"
#include "core/gl/RenderContext.h"
#include "core/gl/ShaderProgram.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

constexpr const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
out vec3 vColor;
void main() {
  vColor = aPosition;
  gl_Position = vec4(aPosition, 1.0);
}
)";

constexpr const char* kFragment = R"(#version 330 core
in vec3 vColor;
uniform float uGain;
layout(location = 0) out vec4 fragColor;
void main() { fragColor = vec4(vColor * uGain, 1.0); }
)";

TEST(ShaderProgram, linksAndFindsItsUniforms) {
  auto context = test::HeadlessContext();
  const ShaderProgram program(context->gl(), kVertex, kFragment, "test");
  EXPECT_NE(program.Id(), 0u);
  EXPECT_GE(program.Uniform("uGain"), 0);
  EXPECT_EQ(program.Uniform("uMissing"), -1);
  EXPECT_EQ(context->gl().GetError(), GLenum(GL_NO_ERROR));
}

TEST(ShaderProgram, aShaderThatDoesNotCompileIsARenderErrorWithTheLog) {
  auto context = test::HeadlessContext();
  const std::string prefix = "opengl: cannot compile the test shader: ";
  for (const bool vertex : {true, false}) {
    SCOPED_TRACE(vertex ? "vertex" : "fragment");
    const char* broken = "#version 330 core\nvoid main() { undeclared = 1.0; }\n";
    const std::string message = test::ErrorOf<RenderError>(
        [&] { ShaderProgram(context->gl(), vertex ? broken : kVertex, vertex ? kFragment : broken, "test"); });
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << message;
    EXPECT_GT(message.size(), prefix.size()) << "no driver log";
  }
}

TEST(ShaderProgram, shadersThatDoNotLinkAreARenderErrorWithTheLog) {
  auto context = test::HeadlessContext();
  // A shader without main() compiles; a program made of it does not link.
  const char* fragment = "#version 330 core\nout vec4 c;\nvoid shade() { c = vec4(1.0); }\n";
  const std::string message =
      test::ErrorOf<RenderError>([&] { ShaderProgram(context->gl(), kVertex, fragment, "test"); });
  const std::string prefix = "opengl: cannot link the test program: ";
  EXPECT_EQ(message.rfind(prefix, 0), 0u) << message;
  EXPECT_GT(message.size(), prefix.size()) << "no driver log";
}

}  // namespace
}  // namespace aura
