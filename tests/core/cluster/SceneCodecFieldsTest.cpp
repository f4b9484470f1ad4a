// The scene codec replicates every field of the public scene API, checked
// field by field through the getters (support/SceneEquality.h) rather than
// by SceneHash, which is built from the codec's own serializer and so
// cannot see a field the codec drops on both ends.
#include <gtest/gtest.h>

#include "core/cluster/SceneCodec.h"
#include "support/EveryFieldScene.h"
#include "support/SceneEquality.h"

namespace aura {
namespace {

TEST(SceneCodecFields, theFullSceneReplicatesEveryField) {
  test::EveryFieldScene f;
  Scene replica;
  SceneReplica(replica).Apply(SceneEncoder().Encode(f.scene));
  EXPECT_TRUE(test::ScenesEqual(f.scene, replica));
}

// The setters are listed, each with the field it changes, in
// support/EveryFieldScene.h (SceneChanges()).
TEST(SceneCodecFields, aDeltaAfterEachSetterReplicatesEveryField) {
  test::EveryFieldScene f;
  SceneEncoder encoder;
  Scene replica;
  SceneReplica r(replica);
  r.Apply(encoder.Encode(f.scene));
  ASSERT_TRUE(test::ScenesEqual(f.scene, replica));
  for (const auto& change : test::SceneChanges()) {
    SCOPED_TRACE(change.setter);
    change.apply(f);
    SceneUpdateStats stats;
    r.Apply(encoder.Encode(f.scene, &stats));
    EXPECT_GT(stats.records, 0u);
    EXPECT_TRUE(test::ScenesEqual(f.scene, replica));
  }
  Scene fresh;  // and what the master ends with, sent whole
  SceneReplica(fresh).Apply(SceneEncoder().Encode(f.scene));
  EXPECT_TRUE(test::ScenesEqual(f.scene, fresh));
}

// A replica passes on what it holds (forward, and a master's encoder run
// on a replica): a second hop loses nothing either.
TEST(SceneCodecFields, aReplicaOfAReplicaHoldsEveryField) {
  test::EveryFieldScene f;
  Scene first, second;
  SceneReplica(first).Apply(SceneEncoder().Encode(f.scene));
  SceneReplica(second).Apply(SceneEncoder().Encode(first));
  EXPECT_TRUE(test::ScenesEqual(f.scene, second));
}

}  // namespace
}  // namespace aura
