// Two scenes compared field by field through the public scene API's getters
// only, never through the scene codec: a field the codec dropped on both
// ends (which SceneHash, built from the codec's own serializer, cannot see)
// shows here as a difference between the master and its replica.
#pragma once

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace aura {
class Scene;
}

namespace aura::test {

// Every difference between expected and actual, each as its path, field
// and both values, e.g. "node 7 (Transform 'head')/matrix[3][1]: 0.5 vs 0";
// empty when they are equal. Compared: node ids, types, names, parents and
// children in order, Transform matrices, Geometry shapes (VolumeCube boxes
// and sampling, Mesh arrays) and appearances (textures: id, format, size,
// spacing, direction, origin, value range and every byte; transfer
// function points, normalization and opacity unit; blending; material),
// cameras and lights. Floats compare by bit pattern (what a replica copies
// is bit-exact). Not compared: revisions, which count changes per object
// and so differ between a master and its replica by design.
std::vector<std::string> SceneDifferences(const Scene& expected, const Scene& actual);

// EXPECT_TRUE(test::ScenesEqual(master, replica)): fails listing the
// differences (the first 20).
testing::AssertionResult ScenesEqual(const Scene& expected, const Scene& actual);

}  // namespace aura::test
