// Hand-made scene updates that a hostile or broken master could send: each
// must be a DecodeError that names the field, never a UsageError, a wrapped
// size or a wrapped id counter.
#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>

#include "aura/Error.h"
#include "aura/Geometry.h"
#include "aura/Scene.h"
#include "aura/Texture.h"
#include "core/cluster/SceneCodec.h"
#include "core/cluster/SceneRecords.h"

namespace aura {
namespace {

constexpr std::uint64_t kMaxId = std::numeric_limits<std::uint64_t>::max();  // wrapped the counter to 0

ByteWriter updateHeader() {
  ByteWriter w;
  w.Put(kSceneMagic);
  w.Put(kSceneFormatVersion);
  return w;
}

// A Texture record of an R8 texture; `bytes` of data follow the count.
void putTextureRecord(ByteWriter& w, std::uint64_t id, std::uint32_t x, std::uint32_t y, std::uint32_t z,
                      std::uint64_t bytes) {
  w.Put(Record::Texture);
  w.Put(id);
  w.Put(Texture::Format::R8);
  for (std::uint32_t s : {x, y, z}) w.Put(s);
  for (float f : {1.0f, 1.0f, 1.0f, 0.0f, 1.0f}) w.Put(f);  // spacing, value range
  for (float f : {1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f}) w.Put(f);  // direction, origin
  w.Put(bytes);
  for (std::uint64_t i = 0; i < bytes; ++i) w.Put(std::uint8_t(i));
}

void putCreateGraph(ByteWriter& w, std::uint64_t id) {
  w.Put(Record::Create);
  w.Put(id);
  w.Put(NodeType::Graph);
  w.PutString("g");
  w.Put(std::uint64_t(0));  // a group's payload is empty
}

std::string decodeError(const std::vector<std::byte>& update) {
  Scene scene;
  SceneReplica replica(scene);
  try {
    replica.Apply(update);
  } catch (const DecodeError& e) {
    return e.what();
  }
  return "no DecodeError";
}

TEST(SceneReplicaHostile, textureSizeThatWrapsIsRejected) {
  // 769546 x 494770 x 48448661 is 4 modulo 2^64.
  auto w = updateHeader();
  putTextureRecord(w, 7, 769546, 494770, 48448661, 4);
  EXPECT_EQ(decodeError(w.Take()),
            "scene update: texture 7: texture size 769546 x 494770 x 48448661 at 1 bytes per texel overflows");
}

TEST(SceneReplicaHostile, reservedIdsAreDecodeErrors) {
  for (std::uint64_t id : {std::uint64_t(0), kMaxAssignedId + 1, kMaxId}) {
    auto nodes = updateHeader();
    putCreateGraph(nodes, id);
    EXPECT_EQ(decodeError(nodes.Take()), "scene update: node id " + std::to_string(id) + " is reserved");
    auto textures = updateHeader();
    putTextureRecord(textures, id, 2, 0, 0, 2);
    EXPECT_EQ(decodeError(textures.Take()), "scene update: texture id " + std::to_string(id) + " is reserved");
  }
}

TEST(SceneReplicaHostile, largestUsableIdDoesNotWrapTheCounter) {
  // In a child process: the id counter is process-wide, and past 2^63 - 1
  // this process's own nodes would no longer replicate.
  EXPECT_EXIT(
      {
        auto w = updateHeader();
        putCreateGraph(w, kMaxAssignedId);
        Scene scene;
        SceneReplica(scene).Apply(w.Take());
        // Nodes made after it get fresh ids, far from wrapping.
        const Graph next;
        std::exit(next.Id() == kMaxAssignedId + 1 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(SceneReplicaHostile, assignIdRefusesTheIdThatWouldWrapTheCounter) {
  Graph g;
  try {
    g.AssignId(kMaxId);
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()), "aura::Node::AssignId(): id " + std::to_string(kMaxId) + " is above 2^63-1");
  }
  Texture t(Texture::Format::R8, 1);
  try {
    t.AssignId(kMaxId);
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()), "aura::Texture::AssignId(): id " + std::to_string(kMaxId) + " is above 2^63-1");
  }
}

// An empty mesh has null data(): the codec used to take &data()->x and
// memcpy from null (undefined behaviour, caught by -fsanitize=undefined).
TEST(SceneReplicaHostile, emptyMeshRoundTrips) {
  Scene master;
  auto g = std::make_shared<Geometry>("empty");
  g->AddShape(std::make_shared<Mesh>(std::vector<glm::vec3>{}, std::vector<glm::vec3>{}, std::vector<std::uint32_t>{}));
  master.AddGraph(g);
  SceneEncoder encoder;
  Scene copy;
  SceneReplica(copy).Apply(encoder.Encode(master));
  ASSERT_EQ(copy.Children().size(), 1u);
  const auto& shapes = static_cast<const Geometry&>(*copy.Children()[0]).Shapes();
  ASSERT_EQ(shapes.size(), 1u);
  const auto& mesh = static_cast<const Mesh&>(*shapes[0]);
  EXPECT_TRUE(mesh.Positions().empty());
  EXPECT_TRUE(mesh.Indices().empty());
}

}  // namespace
}  // namespace aura
