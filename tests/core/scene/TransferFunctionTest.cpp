#include <gtest/gtest.h>

#include <charconv>
#include <fstream>
#include <functional>

#include "aura/Error.h"
#include "aura/TransferFunction.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

std::string fileError(const std::function<void()>& f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  }
  return "(no FileError)";
}

std::string writeFile(const std::string& dir, const std::string& name, const std::string& content) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << content;
  return path;
}

// Shortest text that reads back as the same float.
std::string exact(float v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

TEST(TransferFunctionPresets, namesAreSortedAndEachLoads) {
  const std::vector<std::string> names = TransferFunctionPresetNames();
  EXPECT_EQ(names, (std::vector<std::string>{"ct-bone", "ct-skin", "grayscale", "mri-brain"}));
  for (const std::string& name : names) {
    const TransferFunction tf = TransferFunctionPreset(name);
    EXPECT_GE(tf.Points().size(), 2u) << name;
    EXPECT_EQ(TransferFunctionFromSpec(name), tf) << name;
  }
}

TEST(TransferFunctionPresets, ctBoneIsClearAirAndOpaqueishBone) {
  const TransferFunction tf = TransferFunctionPreset("ct-bone");
  EXPECT_FALSE(tf.Normalized());
  EXPECT_EQ(tf.Evaluate(-1000.0f).a, 0.0f);
  EXPECT_EQ(tf.Evaluate(0.0f).a, 0.0f);  // soft tissue
  const Color bone = tf.Evaluate(1000.0f);
  EXPECT_GT(bone.a, 0.3f);
  EXPECT_LE(bone.a, 0.6f);
  EXPECT_GT(std::min({bone.r, bone.g, bone.b}), 0.85f);  // white-ish
}

TEST(TransferFunctionPresets, ctSkinShowsFaintSkinAndBone) {
  const TransferFunction tf = TransferFunctionPreset("ct-skin");
  EXPECT_EQ(tf.Evaluate(-1000.0f).a, 0.0f);
  const Color skin = tf.Evaluate(-300.0f);
  EXPECT_GE(skin.a, 0.02f);
  EXPECT_LE(skin.a, 0.05f);
  EXPECT_GT(skin.r, skin.b);  // orange
  EXPECT_EQ(tf.Evaluate(1000.0f), TransferFunctionPreset("ct-bone").Evaluate(1000.0f));
}

TEST(TransferFunctionPresets, mriBrainRampsOver40To200) {
  const TransferFunction tf = TransferFunctionPreset("mri-brain");
  EXPECT_FALSE(tf.Normalized());
  EXPECT_EQ(tf.Evaluate(20.0f).a, 0.0f);
  EXPECT_EQ(tf.Evaluate(40.0f).a, 0.0f);
  EXPECT_GT(tf.Evaluate(120.0f).a, 0.0f);
  EXPECT_LT(tf.Evaluate(120.0f).a, tf.Evaluate(200.0f).a);
  EXPECT_EQ(tf.Evaluate(255.0f), tf.Evaluate(200.0f));
}

TEST(TransferFunctionPresets, grayscaleIsANormalizedBlackToWhiteRamp) {
  const TransferFunction tf = TransferFunctionPreset("grayscale");
  EXPECT_TRUE(tf.Normalized());
  EXPECT_EQ(tf.Evaluate(0.0f), Color(0.0f));
  EXPECT_EQ(tf.Evaluate(0.5f), Color(0.5f, 0.5f, 0.5f, 0.25f));
  EXPECT_EQ(tf.Evaluate(1.0f), Color(1.0f, 1.0f, 1.0f, 0.5f));
}

TEST(TransferFunctionPresets, unknownNameListsTheKnownOnes) {
  const std::string expected =
      "unknown transfer function preset \"x\" (known: ct-bone, ct-skin, grayscale, mri-brain)";
  EXPECT_EQ(fileError([] { TransferFunctionPreset("x"); }), expected);
  EXPECT_EQ(fileError([] { TransferFunctionFromSpec("x"); }), expected);
}

class TransferFunctionFiles : public ::testing::Test {
 protected:
  std::string dir_ = test::TempDir(std::string("TransferFunction_") +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
};

TEST_F(TransferFunctionFiles, presetsRoundTripThroughTheFileFormat) {
  for (const std::string& name : TransferFunctionPresetNames()) {
    const TransferFunction tf = TransferFunctionPreset(name);
    std::string text = "# " + name + "\n" + (tf.Normalized() ? "normalized\n" : "");
    for (const TransferFunction::Point& p : tf.Points())
      text += exact(p.value) + " " + exact(p.color.r) + " " + exact(p.color.g) + " " + exact(p.color.b) + " " +
              exact(p.color.a) + "\n";
    const std::string path = writeFile(dir_, name + ".tf", text);
    EXPECT_EQ(LoadTransferFunction(path), tf) << name;
    EXPECT_EQ(TransferFunctionFromSpec(path), tf) << name;
  }
}

TEST_F(TransferFunctionFiles, commentsBlankLinesAndUnsortedPointsAreAccepted) {
  const std::string path = writeFile(dir_, "a.tf",
                                     "# bone only\n\n"
                                     "  1500\t1 1 1 0.5   # dense\r\n"
                                     "300 0.9 0.8 0.7 0.1\n"
                                     "normalized\n");
  const TransferFunction tf = LoadTransferFunction(path);
  EXPECT_TRUE(tf.Normalized());
  EXPECT_EQ(tf.Points(), (std::vector<TransferFunction::Point>{{300.0f, {0.9f, 0.8f, 0.7f, 0.1f}},
                                                                {1500.0f, {1.0f, 1.0f, 1.0f, 0.5f}}}));
}

TEST_F(TransferFunctionFiles, brokenFilesNameFileLineAndExpectation) {
  struct Case {
    const char* content;
    std::string message;  // after "<path>"
  };
  const std::vector<Case> cases = {
      {"0 0 0 0 0\n300 1 1 1\n", ":2: expected \"value r g b a\" (5 numbers), got \"300 1 1 1\""},
      {"# c\n300 1 1 1 0.5 7\n", ":2: expected \"value r g b a\" (5 numbers), got \"300 1 1 1 0.5 7\""},
      {"300 one 1 1 0.5\n", ":1: expected \"value r g b a\" (5 numbers), got \"300 one 1 1 0.5\""},
      {"\n\n300 1 1.5 1 0.5\n", ":3: expected r g b a in [0, 1], got \"300 1 1.5 1 0.5\""},
      {"nan 1 1 1 0.5\n", ":1: expected \"value r g b a\" (5 numbers), got \"nan 1 1 1 0.5\""},
      {"normalised\n", ":1: expected \"value r g b a\" (5 numbers), got \"normalised\""},
      {"# nothing here\nnormalized\n", ": expected at least one \"value r g b a\" line, got none"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string path = writeFile(dir_, "bad" + std::to_string(i) + ".tf", cases[i].content);
    EXPECT_EQ(fileError([&] { LoadTransferFunction(path); }), path + cases[i].message);
  }
}

TEST_F(TransferFunctionFiles, saveAndLoadKeepEveryNumberAndTheOpacityUnit) {
  TransferFunction tf = TransferFunctionPreset("ct-bone");
  tf.AddPoint(123.456789f, Color(0.1f, 0.2f, 0.3f, 1.0f / 3.0f));
  tf.SetOpacityUnit(0.0123f);
  const std::string path = dir_ + "/saved.tf";
  SaveTransferFunction(tf, path);
  const TransferFunction back = LoadTransferFunction(path);
  EXPECT_EQ(back, tf);
  EXPECT_EQ(back.OpacityUnit(), 0.0123f);
  // Without a unit line the function keeps the default: the volume's voxel spacing.
  EXPECT_EQ(LoadTransferFunction(writeFile(dir_, "plain.tf", "0 1 1 1 0.5\n")).OpacityUnit(), 0.0f);
}

TEST_F(TransferFunctionFiles, badOpacityUnitsNameTheLine) {
  for (const char* line : {"opacity-unit", "opacity-unit 0", "opacity-unit -1", "opacity-unit 1 2",
                           "opacity-unit nan", "opacity-unit one"}) {
    const std::string path = writeFile(dir_, "unit.tf", std::string("0 1 1 1 0.5\n") + line + "\n");
    EXPECT_EQ(fileError([&] { LoadTransferFunction(path); }),
              path + ":2: expected \"opacity-unit D\" with a world distance D > 0, got \"" + line + "\"");
  }
}

TEST_F(TransferFunctionFiles, missingFileCannotBeOpened) {
  const std::string path = dir_ + "/gone.tf";
  EXPECT_EQ(fileError([&] { LoadTransferFunction(path); }), path + ": cannot open: No such file or directory");
  EXPECT_EQ(fileError([&] { TransferFunctionFromSpec(path); }), path + ": cannot open: No such file or directory");
}

}  // namespace
}  // namespace aura
