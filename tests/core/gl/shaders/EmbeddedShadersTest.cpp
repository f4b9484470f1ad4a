#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "core/gl/shaders/mesh.frag.h"
#include "core/gl/shaders/mesh.vert.h"
#include "core/gl/shaders/slice.frag.h"
#include "core/gl/shaders/slice.vert.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

// The build embeds each shader file byte for byte (shaders/Embed.cmake), and
// again whenever the file changes: the strings equal the files as they are now.
TEST(EmbeddedShaders, holdTheShaderFilesByteForByte) {
  const std::pair<const char*, const char*> embedded[] = {{"slice.vert", shaders::kSliceVert},
                                                          {"slice.frag", shaders::kSliceFrag},
                                                          {"mesh.vert", shaders::kMeshVert},
                                                          {"mesh.frag", shaders::kMeshFrag}};
  for (const auto& [name, text] : embedded) {
    SCOPED_TRACE(name);
    const std::string file = test::ReadFile(std::string(AURA_SOURCE_DIR) + "/src/core/gl/shaders/" + name);
    ASSERT_FALSE(file.empty());
    EXPECT_EQ(std::string(text), file);
    EXPECT_EQ(file.rfind("#version 330 core\n", 0), 0u);  // GLSL wants #version first
  }
}

}  // namespace
}  // namespace aura
