#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "aura/Error.h"
#include "aura/Shape.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "core/gl/GL.h"
#include "core/gl/GpuCache.h"
#include "core/gl/RenderContext.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

TEST(GpuCache, anObjectKeepsItsGlNameWhileItChanges) {
  auto context = test::HeadlessContext();
  GpuCache cache(context->gl());
  auto texture = std::make_shared<Texture>(Texture::Format::R16, 3, 5, 7);
  const GLuint id = cache.Texture3D(texture);
  EXPECT_NE(id, 0u);
  texture->Pixel(Color(0.5f), 1, 2, 3);
  EXPECT_EQ(cache.Texture3D(texture), id);
  auto tf = std::make_shared<TransferFunction>(TransferFunctionPreset("grayscale"));
  const GLuint table = cache.TransferTable(tf, texture->ValueRange());
  *tf = TransferFunction();
  EXPECT_EQ(cache.TransferTable(tf, texture->ValueRange()), table);
  EXPECT_NE(cache.TransferTable(tf, {0.0f, 2.0f}), table);  // another range, another table
  auto box = std::make_shared<Mesh>(Mesh::MakeBox(Box(0, 0, 0, 1, 1, 1)));
  const GpuCache::MeshBuffers buffers = cache.Buffers(box);
  EXPECT_NE(buffers.vertexArray, 0u);
  EXPECT_EQ(buffers.indexCount, GLsizei(box->Indices().size()));
  EXPECT_EQ(cache.Buffers(box).vertexArray, buffers.vertexArray);
  cache.Prune();  // every owner is alive: nothing goes
  EXPECT_EQ(cache.Texture3D(texture), id);
  EXPECT_EQ(context->gl().GetError(), GLenum(GL_NO_ERROR));
}

TEST(GpuCache, aTextureOverTheGlLimitIsARenderError) {
  auto context = test::HeadlessContext();
  GLint limit = 0;
  context->gl().GetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &limit);
  GpuCache cache(context->gl());
  auto texture = std::make_shared<Texture>(Texture::Format::R8, 1, unsigned(limit) + 1, 1);
  try {
    cache.Texture3D(texture);
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_EQ(std::string(e.what()), "opengl: a 1x" + std::to_string(limit + 1) +
                                         "x1 3D texture exceeds GL_MAX_3D_TEXTURE_SIZE " + std::to_string(limit));
  }
}

}  // namespace
}  // namespace aura
