// ParaView's colour-map/opacity presets (JSON) as transfer functions.
#include <gtest/gtest.h>

#include "aura/TransferFunction.h"
#include "support/TestSupport.h"
#include "support/VolumeFileSupport.h"

namespace aura {
namespace {

using namespace test;

void expectPoints(const TransferFunction& tf, const std::vector<TransferFunction::Point>& want) {
  ASSERT_EQ(tf.Points().size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_FLOAT_EQ(tf.Points()[i].value, want[i].value) << "point " << i;
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(tf.Points()[i].color[c], want[i].color[c], 1e-6f) << "point " << i;
  }
}

class ParaViewPreset : public ::testing::Test {
 protected:
  std::string dir_ = TempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::string write(const std::string& json) { return writeFile(dir_, "presets.json", json); }
};

// As ParaView's "Export" writes a colour map with its opacity (styled JSON).
const char* const kExported = R"([
   {
      "ColorSpace" : "RGB",
      "Name" : "CT bone",
      "NanColor" : [ 1, 1, 0 ],
      "Points" : [ -1000, 0, 0.5, 0, 200, 0, 0.5, 0, 1000, 0.80000000000000004, 0.5, 0 ],
      "RGBPoints" : [ -1000, 0, 0, 0, 500, 1, 0.5, 0, 2000, 1, 1, 1 ]
   },
   {
      "ColorSpace" : "Step",
      "Name" : "Labels",
      "RGBPoints" : [ 0, 1, 0, 0, 1, 0, 1, 0, 2, 0, 0, 1 ]
   }
]
)";

// Every x of the colours or the opacities gets a point with both.
TEST_F(ParaViewPreset, colourAndOpacityBecomeOnePiecewiseLinearFunction) {
  const TransferFunction tf = LoadTransferFunction(write(kExported));
  EXPECT_FALSE(tf.Normalized());
  expectPoints(tf, {{-1000, {0, 0, 0, 0}},
                    {200, {0.8f, 0.4f, 0, 0}},
                    {500, {1, 0.5f, 0, 0.3f}},
                    {1000, {1, 2.0f / 3, 1.0f / 3, 0.8f}},
                    {2000, {1, 1, 1, 0.8f}}});
}

TEST_F(ParaViewPreset, aPresetIsPickedByNameElseTheFirst) {
  const std::string path = write(kExported);
  EXPECT_EQ(LoadTransferFunction(path), LoadTransferFunction(path + "#CT bone"));
  EXPECT_EQ(TransferFunctionFromSpec(path + "#Labels"), LoadTransferFunction(path + "#Labels"));
  EXPECT_EQ(fileError([&] { LoadTransferFunction(path + "#Bone"); }),
            path + ": no preset named \"Bone\" (known: \"CT bone\", \"Labels\")");
}

// Step holds each colour up to the next point; without "Points" the opacity
// is ParaView's default ramp over the colours' range.
TEST_F(ParaViewPreset, stepColourSpaceAndDefaultOpacity) {
  expectPoints(LoadTransferFunction(write(kExported) + "#Labels"), {{0, {1, 0, 0, 0}},
                                                                     {1, {1, 0, 0, 0.5f}},
                                                                     {1, {0, 1, 0, 0.5f}},
                                                                     {2, {0, 1, 0, 1}},
                                                                     {2, {0, 0, 1, 1}}});
}

TEST_F(ParaViewPreset, normalizedIsAurasOwnKey) {
  EXPECT_TRUE(LoadTransferFunction(write(R"([{"RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1], "Normalized": true}])"))
                  .Normalized());
}

// vtkPiecewiseFunction's midpoint (where alpha is halfway) and sharpness
// (0 linear, 1 a step at the midpoint, between: a curve, sampled).
TEST_F(ParaViewPreset, midpointAndSharpnessShapeTheOpacity) {
  const std::string grey = R"("RGBPoints": [0, 1, 1, 1, 1, 1, 1, 1])";
  expectPoints(LoadTransferFunction(write("[{" + grey + R"(, "Points": [0, 0, 0.25, 0, 1, 1, 0.5, 0]}])")),
               {{0, {1, 1, 1, 0}}, {0.25f, {1, 1, 1, 0.5f}}, {1, {1, 1, 1, 1}}});
  expectPoints(LoadTransferFunction(write("[{" + grey + R"(, "Points": [0, 0, 0.5, 1, 1, 1, 0.5, 0]}])")),
               {{0, {1, 1, 1, 0}}, {0.5f, {1, 1, 1, 0}}, {0.5f, {1, 1, 1, 1}}, {1, {1, 1, 1, 1}}});
  const TransferFunction curve =
      LoadTransferFunction(write("[{" + grey + R"(, "Points": [0, 0, 0.5, 0.5, 1, 1, 0.5, 0]}])"));
  ASSERT_EQ(curve.Points().size(), 33u);
  EXPECT_FLOAT_EQ(curve.Evaluate(0.5f).a, 0.5f);
  EXPECT_LT(curve.Evaluate(0.25f).a, 0.25f);  // sharper than a line: flat near the ends
  EXPECT_GT(curve.Evaluate(0.75f).a, 0.75f);
}

// Other colour spaces than RGB are interpolated as VTK does. ParaView's
// "Cool to Warm" lists the grey Moreland's diverging map puts between its
// blue and red ends: (0.865, 0.865, 0.865).
TEST_F(ParaViewPreset, divergingPassesThroughItsGreyMidpoint) {
  const TransferFunction tf = LoadTransferFunction(write(R"([{"ColorSpace": "Diverging", "RGBPoints": [
      0, 0.23137254902, 0.298039215686, 0.752941176471, 1, 0.705882352941, 0.0156862745098, 0.149019607843]}])"));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(tf.Evaluate(0.5f)[c], 0.865f, 0.002f) << c;
  EXPECT_NEAR(tf.Evaluate(0.0f).b, 0.752941f, 1e-5f);
}

TEST_F(ParaViewPreset, labAndHsvInterpolation) {
  // L* 50 halfway from black to white: sRGB 0.4663, not 0.5.
  const TransferFunction lab =
      LoadTransferFunction(write(R"([{"ColorSpace": "Lab", "RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1]}])"));
  EXPECT_NEAR(lab.Evaluate(0.5f).r, 0.4663f, 1e-3f);
  // Red to blue: through green, or through magenta the short way round (HSVWrap).
  const std::string hsv = R"("ColorSpace": "HSV", "RGBPoints": [0, 1, 0, 0, 1, 0, 0, 1])";
  const Color direct = LoadTransferFunction(write("[{" + hsv + "}]")).Evaluate(0.5f);
  const Color wrapped = LoadTransferFunction(write("[{" + hsv + R"(, "HSVWrap": 1}])")).Evaluate(0.5f);
  EXPECT_NEAR(glm::distance(glm::vec3(direct), glm::vec3(0, 1, 0)), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::distance(glm::vec3(wrapped), glm::vec3(1, 0, 1)), 0.0f, 1e-5f);
}

TEST_F(ParaViewPreset, brokenPresetsNameFilePresetAndField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"([{"Name": "x",}])", ":1:15: expected JSON (a ParaView preset file), got invalid syntax"},
      {"42", ": presets: expected an array of ParaView presets, got a number"},
      {"[]", ": presets: expected at least one preset, got an empty array"},
      {"[1]", ": preset 1: expected an object, got a number"},
      {R"([{"Name": "a"}])", ": preset \"a\": RGBPoints: expected 4 numbers per point (x r g b), got nothing"},
      {R"([{"RGBPoints": [0, 1, 1]}])", ": preset 1: RGBPoints: expected 4 numbers per point (x r g b), got 3 numbers"},
      {R"([{"RGBPoints": [0, 1, "a", 1]}])",
       ": preset 1: RGBPoints: expected 4 numbers per point (x r g b), got a string at 2"},
      {R"([{"RGBPoints": [0, 1, 1, 1, 1, 1, 1.5, 1]}])",
       ": preset 1: RGBPoints: expected r g b in [0, 1], got 1.5 at point 2"},
      {R"([{"RGBPoints": [0, 1, 1, 1], "Points": [0, 2, 0.5, 0]}])",
       ": preset 1: Points: expected alpha in [0, 1], got 2 at point 1"},
      {R"([{"Name": "labels", "IndexedColors": [1, 0, 0], "Annotations": ["1", "a"]}])",
       ": preset \"labels\": IndexedColors: expected a continuous colour map (RGBPoints), got an indexed "
       "(categorical) one"},
      {R"([{"RGBPoints": [0, 1, 1, 1], "UseLogScale": true}])",
       ": preset 1: UseLogScale: expected false (log-scaled presets are not supported), got true"},
      {R"([{"RGBPoints": [0, 1, 1, 1], "ColorSpace": "XYZ"}])",
       ": preset 1: ColorSpace: expected RGB, HSV, Lab, CIELAB, Lab/CIEDE2000, Diverging or Step, got \"XYZ\""},
  };
  for (const auto& [json, message] : cases) {
    const std::string path = write(json);
    EXPECT_EQ(fileError([&] { LoadTransferFunction(path); }), path + message) << json;
  }
  EXPECT_EQ(fileError([&] { LoadTransferFunction(dir_ + "/gone.json#a"); }),
            dir_ + "/gone.json: cannot open: No such file or directory");
}

}  // namespace
}  // namespace aura
