#include <gtest/gtest.h>

#include <cmath>

#include "aura/Appearance.h"
#include "aura/Camera.h"
#include "aura/Geometry.h"
#include "aura/Reactor.h"
#include "aura/Scene.h"
#include "core/cluster/SceneCodec.h"
#include "support/SceneEquality.h"

namespace aura {
namespace {

using Kind = InputEvent::Kind;

InputEvent button(int key, int action, double x, double y, int mods = 0) {
  InputEvent e;
  e.kind = Kind::MouseButton;
  e.key = key;
  e.action = action;
  e.mods = mods;
  e.x = x;
  e.y = y;
  return e;
}

InputEvent move(double x, double y) {
  InputEvent e;
  e.kind = Kind::MouseMove;
  e.x = x;
  e.y = y;
  return e;
}

InputEvent scroll(double steps) {
  InputEvent e;
  e.kind = Kind::Scroll;
  e.y = steps;
  return e;
}

InputEvent key(int code, int action = 1) {
  InputEvent e;
  e.kind = Kind::Key;
  e.key = code;
  e.action = action;
  return e;
}

void expectVec(const glm::vec3& got, double x, double y, double z) {
  EXPECT_NEAR(got.x, x, 1e-5);
  EXPECT_NEAR(got.y, y, 1e-5);
  EXPECT_NEAR(got.z, z, 1e-5);
}

// The camera 4 units in front of the origin (-y), z up.
void faceY(Scene& scene) { scene.GetCamera()->LookAt({0, -4, 0}, {0, 0, 0}, {0, 0, 1}); }

TEST(TrackballReactor, leftDragRightTurnsTheEyeLeftAboutUp) {
  Scene scene;
  faceY(scene);
  TrackballReactor trackball;  // 0.01 rad per pixel
  EXPECT_FALSE(trackball.React(button(0, 1, 100, 100), scene));
  EXPECT_TRUE(trackball.Dragging());
  EXPECT_TRUE(trackball.React(move(200, 100), scene));  // azimuth -1 rad
  const Camera& c = *scene.GetCamera();
  expectVec(c.Eye(), 4 * std::sin(-1.0), -4 * std::cos(-1.0), 0);  // (-3.3659, -2.1612, 0)
  expectVec(c.Center(), 0, 0, 0);
  expectVec(c.Up(), 0, 0, 1);
}

TEST(TrackballReactor, dragDownRaisesTheEyeUpToTheClamp) {
  Scene scene;
  faceY(scene);
  TrackballReactor trackball;
  trackball.React(button(0, 1, 10, 10), scene);
  trackball.React(move(10, 60), scene);  // elevation +0.5 rad
  expectVec(scene.GetCamera()->Eye(), 0, -4 * std::cos(0.5), 4 * std::sin(0.5));
  trackball.React(move(10, 1060), scene);  // +10 rad more: clamped to 89 degrees
  const double el = 89.0 * 3.14159265358979 / 180.0;
  expectVec(scene.GetCamera()->Eye(), 0, -4 * std::cos(el), 4 * std::sin(el));
}

TEST(TrackballReactor, releaseEndsTheDragAndMovesWithoutButtonChangeNothing) {
  Scene scene;
  faceY(scene);
  TrackballReactor trackball;
  EXPECT_FALSE(trackball.React(move(50, 50), scene));
  trackball.React(button(0, 1, 0, 0), scene);
  trackball.React(button(0, 0, 0, 0), scene);
  EXPECT_FALSE(trackball.Dragging());
  EXPECT_FALSE(trackball.React(move(300, 300), scene));
  expectVec(scene.GetCamera()->Eye(), 0, -4, 0);
}

TEST(TrackballReactor, wheelScalesTheDistanceWithinItsClamp) {
  Scene scene;
  faceY(scene);
  TrackballReactor::Options o;
  o.maxDistance = 10;
  TrackballReactor trackball(o);
  EXPECT_TRUE(trackball.React(scroll(2), scene));  // 4 * 0.9^2
  expectVec(scene.GetCamera()->Eye(), 0, -3.24, 0);
  EXPECT_TRUE(trackball.React(scroll(-100), scene));
  expectVec(scene.GetCamera()->Eye(), 0, -10, 0);
  EXPECT_FALSE(trackball.React(scroll(-1), scene));  // already at the clamp
}

TEST(TrackballReactor, rightDragPansSoTheSceneFollowsTheCursor) {
  Scene scene;
  faceY(scene);
  // Frustum height at the centre: 2 * 4 * tan(fovy / 2) = 4 units over 400 pixels.
  scene.GetCamera()->SetPerspective(2 * std::atan(0.5f), 0.1f, 100.0f);
  TrackballReactor::Options o;
  o.viewportHeight = 400;
  TrackballReactor trackball(o);
  trackball.React(button(1, 1, 0, 0), scene);
  EXPECT_TRUE(trackball.React(move(100, 50), scene));  // 1 unit left, 0.5 up
  expectVec(scene.GetCamera()->Eye(), -1, -4, 0.5);
  expectVec(scene.GetCamera()->Center(), -1, 0, 0.5);
}

TEST(TrackballReactor, shiftLeftDragPansAndResizeChangesTheScale) {
  Scene scene;
  faceY(scene);
  scene.GetCamera()->SetOrthographic(4.0f, 0.1f, 100.0f);
  TrackballReactor trackball;
  InputEvent resize;
  resize.kind = Kind::Resize;
  resize.x = 1600;
  resize.y = 800;  // 4 units over 800 pixels
  EXPECT_FALSE(trackball.React(resize, scene));
  trackball.React(button(0, 1, 0, 0, /*shift*/ 1), scene);
  trackball.React(move(-200, 0), scene);
  expectVec(scene.GetCamera()->Eye(), 1, -4, 0);
}

TEST(TrackballReactor, aDragReachesTheReplicaThroughTheDelta) {
  Scene master;
  faceY(master);
  Scene copy;
  SceneEncoder encoder;
  SceneReplica replica(copy);
  replica.Apply(encoder.Encode(master));
  TrackballReactor trackball;
  trackball.React(button(0, 1, 0, 0), master);
  trackball.React(move(100, 0), master);
  replica.Apply(encoder.Encode(master));
  expectVec(copy.GetCamera()->Eye(), 4 * std::sin(-1.0), -4 * std::cos(-1.0), 0);
  EXPECT_TRUE(test::ScenesEqual(master, copy));
}

TransferFunction ramp() {
  return TransferFunction({{0, Color(0)}, {100, Color(0.5f)}, {200, Color(1)}});
}

std::vector<float> values(const TransferFunction& tf) {
  std::vector<float> v;
  for (const auto& p : tf.Points()) v.push_back(p.value);
  return v;
}

TEST(KeyReactor, arrowsMoveTheLevelAndScaleTheWidth) {
  Scene scene;
  auto tf = std::make_shared<TransferFunction>(ramp());
  KeyReactor keys(tf, {});
  const auto revision = tf->Revision();
  EXPECT_TRUE(keys.React(key(KeyReactor::kRight), scene));  // +5% of 200
  EXPECT_EQ(values(*tf), (std::vector<float>{10, 110, 210}));
  EXPECT_GT(tf->Revision(), revision);
  EXPECT_TRUE(keys.React(key(KeyReactor::kUp), scene));  // width * 1.25 about centre 100, then +10
  EXPECT_EQ(values(*tf), (std::vector<float>{-15, 110, 235}));
  keys.React(key(KeyReactor::kDown), scene);
  keys.React(key(KeyReactor::kLeft, 2), scene);  // a repeat counts
  EXPECT_EQ(values(*tf), (std::vector<float>{0, 100, 200}));
  EXPECT_FALSE(keys.React(key(KeyReactor::kRight, 0), scene));  // a release does not
  EXPECT_EQ(tf->Points()[1].color, Color(0.5f));
}

TEST(KeyReactor, presetsCycleAndResetReturnsToTheStart) {
  Scene scene;
  auto tf = std::make_shared<TransferFunction>(ramp());
  KeyReactor::Options o;
  o.presets = {TransferFunction({{-1000, Color(0)}, {1000, Color(1)}}), TransferFunction({{0, Color(1)}, {1, Color(0)}}, true)};
  KeyReactor keys(tf, o);
  keys.React(key(KeyReactor::kRight), scene);
  keys.React(key(KeyReactor::kP), scene);
  EXPECT_EQ(values(*tf), (std::vector<float>{-1000, 1000}));  // the window is reset
  keys.React(key(KeyReactor::kRight), scene);
  EXPECT_EQ(values(*tf), (std::vector<float>{-900, 1100}));  // 5% of the preset's span
  keys.React(key(KeyReactor::kP), scene);
  EXPECT_TRUE(tf->Normalized());
  keys.React(key(KeyReactor::kP), scene);  // wraps round
  EXPECT_EQ(values(*tf), (std::vector<float>{-1000, 1000}));
  EXPECT_FALSE(tf->Normalized());
  keys.React(key(KeyReactor::kR), scene);
  EXPECT_EQ(*tf, ramp());
}

TEST(KeyReactor, sCallsTheScreenshotOncePerPress) {
  Scene scene;
  int shots = 0;
  KeyReactor::Options o;
  o.screenshot = [&] { ++shots; };
  KeyReactor keys(std::make_shared<TransferFunction>(ramp()), o);
  keys.React(key(KeyReactor::kS), scene);
  keys.React(key(KeyReactor::kS, 2), scene);
  keys.React(key(KeyReactor::kS, 0), scene);
  EXPECT_EQ(shots, 1);
  EXPECT_FALSE(keys.React(key(KeyReactor::kP), scene));  // no presets
}

TEST(KeyReactor, aWindowChangeReachesTheReplicaThroughTheDelta) {
  Scene master;
  auto tf = std::make_shared<TransferFunction>(ramp());
  auto geometry = std::make_shared<Geometry>("volume");
  geometry->SetAppearance(std::make_shared<Appearance>());
  geometry->GetAppearance()->SetTransferFunction(tf);
  master.AddGraph(geometry);
  Scene copy;
  SceneEncoder encoder;
  SceneReplica replica(copy);
  replica.Apply(encoder.Encode(master));
  KeyReactor keys(tf, {});
  keys.React(key(KeyReactor::kUp), master);
  replica.Apply(encoder.Encode(master));
  EXPECT_TRUE(test::ScenesEqual(master, copy));
  auto node = std::dynamic_pointer_cast<Geometry>(copy.FindNode(geometry->Id()));
  ASSERT_NE(node, nullptr);
  EXPECT_EQ(values(*node->GetAppearance()->GetTransferFunction()), (std::vector<float>{-25, 100, 225}));
}

}  // namespace
}  // namespace aura
