#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "core/gl/shaders/raycast.frag.h"
#include "core/gl/shaders/raycast.vert.h"
#include "core/gl/shaders/volume.glsl.h"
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
  const std::pair<const char*, const char*> embedded[] = {{"volume.glsl", shaders::kVolumeGlsl},
                                                          {"raycast.vert", shaders::kRaycastVert},
                                                          {"raycast.frag", shaders::kRaycastFrag},
                                                          {"slice.vert", shaders::kSliceVert},
                                                          {"slice.frag", shaders::kSliceFrag},
                                                          {"mesh.vert", shaders::kMeshVert},
                                                          {"mesh.frag", shaders::kMeshFrag}};
  for (const auto& [name, text] : embedded) {
    SCOPED_TRACE(name);
    const std::string file = test::ReadFile(std::string(AURA_SOURCE_DIR) + "/src/core/gl/shaders/" + name);
    ASSERT_FALSE(file.empty());
    EXPECT_EQ(std::string(text), file);
    // GLSL wants #version first; a method's fragment shader comes after volume.glsl.
    const bool body = std::string(name) == "raycast.frag" || std::string(name) == "slice.frag";
    EXPECT_EQ(file.rfind("#version 330 core\n", 0) == 0, !body);
  }
}

}  // namespace
}  // namespace aura
