#include <gtest/gtest.h>

#include <bit>
#include <chrono>
#include <cstring>
#include <fstream>
#include <functional>
#include <numeric>

#include <zlib.h>

#include "aura/Error.h"
#include "aura/Texture.h"
#include "aura/Volume.h"
#include "support/TestSupport.h"
#include "support/VolumeFileSupport.h"

namespace aura {
namespace {

using namespace test;

VolumeOptions rawOptions(glm::uvec3 size, const std::string& type, bool bigEndian = false) {
  VolumeOptions o;
  o.raw = true;
  o.rawSize = size;
  o.rawType = type;
  o.rawBigEndian = bigEndian;
  return o;
}

// --- the scans of scripts/setup.sh ------------------------------------------

constexpr std::uint64_t kCtHeadTexelSum = 227780908137;  // sum of (HU + 32768) over ct-head.raw

TEST(VolumeIO, ctHeadMetaImageKeepsSizeSpacingAndInt16Range) {
  AURA_REQUIRE_DATA(path, "ct-head.mhd");
  const auto t0 = std::chrono::steady_clock::now();
  const auto tex = LoadTexture(path);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("LoadTextureMs", std::to_string(ms));
  std::printf("LoadTexture(%s): %.1f ms\n", path.c_str(), ms);

  EXPECT_EQ(tex->GetFormat(), Texture::Format::R16);
  EXPECT_EQ(tex->Size(), glm::uvec3(256, 256, 108));
  EXPECT_NEAR(tex->Spacing().x, 0.9570312f, 1e-6f);
  EXPECT_NEAR(tex->Spacing().y, 0.9570312f, 1e-6f);
  EXPECT_EQ(tex->Spacing().z, 1.5f);
  EXPECT_EQ(tex->ValueRange(), glm::vec2(-32768.0f, 32767.0f));
  const auto v = texels16(*tex);
  EXPECT_EQ(*std::min_element(v.begin(), v.end()), 32768 - 1024);  // air, -1024 HU
  EXPECT_EQ(*std::max_element(v.begin(), v.end()), 32768 + 2986);  // densest bone
  EXPECT_EQ(texelSum(*tex), kCtHeadTexelSum);
}

TEST(VolumeIO, ctHeadWindowMapsHounsfieldOntoFullTexelRange) {
  AURA_REQUIRE_DATA(path, "ct-head.mhd");
  VolumeOptions o;
  o.window = glm::vec2(1023.5f, 4095.0f);
  const auto tex = LoadTexture(path, o);
  EXPECT_EQ(tex->ValueRange(), glm::vec2(-1024.0f, 3071.0f));
  const auto v = texels16(*tex);
  EXPECT_EQ(*std::min_element(v.begin(), v.end()), 0);
  // 2986 HU: (2986 + 1024) / 4095 * 65535 = 64174.7
  EXPECT_EQ(*std::max_element(v.begin(), v.end()), 64175);
}

TEST(VolumeIO, ctHeadNrrdRawAndGzipGiveTheMetaImageBytes) {
  AURA_REQUIRE_DATA(mhd, "ct-head.mhd");
  AURA_REQUIRE_DATA(nhdr, "ct-head.nhdr");
  AURA_REQUIRE_DATA(gz, "ct-head-gz.nhdr");
  const auto a = LoadTexture(mhd);
  for (const std::string& path : {nhdr, gz}) {
    SCOPED_TRACE(path);
    const auto b = LoadTexture(path);
    EXPECT_EQ(b->GetFormat(), Texture::Format::R16);
    EXPECT_EQ(b->Size(), a->Size());
    EXPECT_EQ(b->Spacing(), a->Spacing());
    EXPECT_EQ(b->ValueRange(), a->ValueRange());
    EXPECT_TRUE(b->Data() == a->Data());
  }
}

TEST(VolumeIO, mriHeadNiftiGzIsUint8At1mm) {
  AURA_REQUIRE_DATA(path, "mri-head.nii.gz");
  const auto tex = LoadTexture(path);
  EXPECT_EQ(tex->GetFormat(), Texture::Format::R8);
  EXPECT_EQ(tex->Size(), glm::uvec3(181, 217, 181));
  EXPECT_EQ(tex->Spacing(), glm::vec3(1.0f));
  EXPECT_EQ(tex->ValueRange(), glm::vec2(0.0f, 255.0f));
  const auto v = texels8(*tex);
  EXPECT_EQ(*std::max_element(v.begin(), v.end()), 254);
  EXPECT_EQ(texelSum(*tex), 317151210u);
  EXPECT_EQ(v[90 + 181 * (108 + 217 * 90)], 33);  // the centre voxel
}

TEST(VolumeIO, mriHeadHiresNiftiGzIsHalfMillimetre) {
  AURA_REQUIRE_DATA(path, "mri-head-hires.nii.gz");
  const auto t0 = std::chrono::steady_clock::now();
  const auto tex = LoadTexture(path);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("LoadTextureMs", std::to_string(ms));
  std::printf("LoadTexture(%s): %.1f ms\n", path.c_str(), ms);
  EXPECT_EQ(tex->GetFormat(), Texture::Format::R8);
  EXPECT_EQ(tex->Size(), glm::uvec3(301, 370, 316));
  EXPECT_EQ(tex->Spacing(), glm::vec3(0.5f));
}

TEST(VolumeIO, brainsmallDenReadsAsRawAfterItsHeader) {
  AURA_REQUIRE_DATA(path, "brainsmall.den");
  VolumeOptions o = rawOptions({128, 128, 84}, "uint8");
  o.rawHeaderBytes = 62;
  o.rawSpacing = glm::vec3(1.0f, 1.0f, 2.0f);
  const auto tex = LoadTexture(path, o);
  EXPECT_EQ(tex->GetFormat(), Texture::Format::R8);
  EXPECT_EQ(tex->Size(), glm::uvec3(128, 128, 84));
  EXPECT_EQ(tex->Spacing(), glm::vec3(1.0f, 1.0f, 2.0f));
  const auto v = texels8(*tex);
  EXPECT_EQ(*std::max_element(v.begin(), v.end()), 202);
  EXPECT_EQ(texelSum(*tex), 19284185u);
  EXPECT_EQ(v[64 + 128 * (64 + 128 * 42)], 65);
}

// --- synthetic files: types, byte orders, containers --------------------------

class VolumeIOFiles : public ::testing::Test {
 protected:
  std::string dir_ = test::TempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
};

TEST_F(VolumeIOFiles, bigEndianInt16RawDecodesToTypeRange) {
  const std::vector<std::int16_t> values{-32768, -1024, -1, 0, 1, 3071, 32767, 258};
  const std::string path = writeFile(dir_, "v.raw", encode(values, true));
  const auto tex = LoadTexture(path, rawOptions({2, 2, 2}, "int16", true));
  EXPECT_EQ(tex->GetFormat(), Texture::Format::R16);
  EXPECT_EQ(tex->ValueRange(), glm::vec2(-32768.0f, 32767.0f));
  EXPECT_EQ(texels16(*tex), (std::vector<std::uint16_t>{0, 31744, 32767, 32768, 32769, 35839, 65535, 33026}));
}

TEST_F(VolumeIOFiles, uint16RawKeepsValuesAsTexels) {
  const std::vector<std::uint16_t> values{0, 1, 255, 256, 4095, 65535};
  for (bool big : {false, true}) {
    const std::string path = writeFile(dir_, "v.raw", encode(values, big));
    const auto tex = LoadTexture(path, rawOptions({3, 2, 1}, "uint16", big));
    EXPECT_EQ(tex->ValueRange(), glm::vec2(0.0f, 65535.0f));
    EXPECT_EQ(texels16(*tex), values) << (big ? "big" : "little") << " endian";
  }
}

TEST_F(VolumeIOFiles, float32RawMapsDataMinMaxToZeroOne) {
  const std::vector<float> values{-2.0f, 0.0f, 2.0f, 6.0f};
  for (bool big : {false, true}) {
    const std::string path = writeFile(dir_, "v.raw", encode(values, big));
    const auto tex = LoadTexture(path, rawOptions({4, 1, 1}, "float32", big));
    EXPECT_EQ(tex->GetFormat(), Texture::Format::R32F);
    EXPECT_EQ(tex->ValueRange(), glm::vec2(-2.0f, 6.0f));
    EXPECT_EQ(texelsFloat(*tex), (std::vector<float>{0.0f, 0.25f, 0.5f, 1.0f}));
  }
}

TEST_F(VolumeIOFiles, float32WindowClampsOutsideValues) {
  const std::vector<float> values{-10.0f, 0.0f, 1.0f, 10.0f};
  const std::string path = writeFile(dir_, "v.raw", encode(values, false));
  VolumeOptions o = rawOptions({2, 2, 1}, "float32");
  o.window = glm::vec2(0.5f, 2.0f);
  const auto tex = LoadTexture(path, o);
  EXPECT_EQ(tex->ValueRange(), glm::vec2(-0.5f, 1.5f));
  EXPECT_EQ(texelsFloat(*tex), (std::vector<float>{0.0f, 0.25f, 0.75f, 1.0f}));
}

TEST_F(VolumeIOFiles, int8RawShiftsIntoUnsignedTexels) {
  const std::vector<std::int8_t> values{-128, -1, 0, 127};
  const std::string path = writeFile(dir_, "v.raw", encode(values, false));
  const auto tex = LoadTexture(path, rawOptions({1, 2, 2}, "int8"));
  EXPECT_EQ(tex->GetFormat(), Texture::Format::R8);
  EXPECT_EQ(tex->ValueRange(), glm::vec2(-128.0f, 127.0f));
  EXPECT_EQ(texels8(*tex), (std::vector<int>{0, 127, 128, 255}));
}

TEST_F(VolumeIOFiles, windowLevelMapsHounsfieldExactly) {
  const std::vector<std::int16_t> values{-2000, -1024, 1023, 1024, 3071, 4000};
  const std::string path = writeFile(dir_, "ct.raw", encode(values, false));
  VolumeOptions o = rawOptions({6, 1, 1}, "int16");
  o.window = glm::vec2(1023.5f, 4095.0f);
  const auto tex = LoadTexture(path, o);
  EXPECT_EQ(tex->ValueRange(), glm::vec2(-1024.0f, 3071.0f));
  // (v + 1024) / 4095 * 65535, rounded: 1023 -> 32759.498, 1024 -> 32775.502
  EXPECT_EQ(texels16(*tex), (std::vector<std::uint16_t>{0, 0, 32759, 32776, 65535, 65535}));
}

TEST_F(VolumeIOFiles, windowOnUint8DataStaysR8) {
  const std::vector<std::uint8_t> values{0, 40, 120, 200};
  const std::string path = writeFile(dir_, "mri.raw", encode(values, false));
  VolumeOptions o = rawOptions({4, 1, 1}, "uint8");
  o.window = glm::vec2(120.0f, 160.0f);
  const auto tex = LoadTexture(path, o);
  EXPECT_EQ(tex->GetFormat(), Texture::Format::R8);
  EXPECT_EQ(tex->ValueRange(), glm::vec2(40.0f, 200.0f));
  EXPECT_EQ(texels8(*tex), (std::vector<int>{0, 0, 128, 255}));
}

TEST_F(VolumeIOFiles, metaImageInlineBigEndianShorts) {
  const std::vector<std::int16_t> values{-1024, 0, 100, 3071};
  const std::string path = writeFile(dir_, "v.mha",
                                     "ObjectType = Image\nNDims = 3\nDimSize = 2 2 1\n"
                                     "ElementType = MET_SHORT\nElementSpacing = 0.5 0.25 2\n"
                                     "BinaryDataByteOrderMSB = True\nElementDataFile = LOCAL\n" +
                                         encode(values, true));
  const auto tex = LoadTexture(path);
  EXPECT_EQ(tex->Size(), glm::uvec3(2, 2, 1));
  EXPECT_EQ(tex->Spacing(), glm::vec3(0.5f, 0.25f, 2.0f));
  EXPECT_EQ(texels16(*tex), (std::vector<std::uint16_t>{31744, 32768, 32868, 35839}));
}

TEST_F(VolumeIOFiles, metaImageCompressedInlineAndDetached) {
  const std::vector<std::uint16_t> values{0, 1, 2, 3, 4, 5, 6, 65535};
  const std::string header = "NDims = 3\nDimSize = 2 2 2\nElementType = MET_USHORT\nCompressedData = True\n";
  const std::string data = zlibBytes(encode(values, false));
  const std::string local = writeFile(dir_, "local.mha", header + "ElementDataFile = LOCAL\n" + data);
  writeFile(dir_, "v.zraw", data);
  const std::string detached = writeFile(dir_, "detached.mhd", header + "ElementDataFile = v.zraw\n");
  for (const std::string& path : {local, detached}) {
    const auto tex = LoadTexture(path);
    EXPECT_EQ(tex->ValueRange(), glm::vec2(0.0f, 65535.0f));
    EXPECT_EQ(texels16(*tex), values) << path;
  }
}

TEST_F(VolumeIOFiles, metaImageUcharAndCharTypes) {
  writeFile(dir_, "u.raw", encode(std::vector<std::uint8_t>{0, 7, 200, 255}, false));
  writeFile(dir_, "s.raw", encode(std::vector<std::int8_t>{-128, -7, 0, 127}, false));
  const auto u = LoadTexture(
      writeFile(dir_, "u.mhd", "NDims = 3\nDimSize = 4 1 1\nElementType = MET_UCHAR\nElementDataFile = u.raw\n"));
  const auto s = LoadTexture(
      writeFile(dir_, "s.mhd", "NDims = 3\nDimSize = 4 1 1\nElementType = MET_CHAR\nElementDataFile = s.raw\n"));
  EXPECT_EQ(texels8(*u), (std::vector<int>{0, 7, 200, 255}));
  EXPECT_EQ(texels8(*s), (std::vector<int>{0, 121, 128, 255}));
  EXPECT_EQ(s->ValueRange(), glm::vec2(-128.0f, 127.0f));
}

TEST_F(VolumeIOFiles, nrrdAttachedRawWithSpaceDirections) {
  const std::vector<std::int16_t> values{-5, 5, 300, -300};
  const std::string path = writeFile(dir_, "v.nrrd",
                                     "NRRD0004\n# a comment\ntype: short\ndimension: 3\nsizes: 1 2 2\n"
                                     "space: left-posterior-superior\n"
                                     "space directions: (0,0.5,0) (0.75,0,0) (0,0,-3)\n"
                                     "endian: big\nencoding: raw\nmodality:=CT\n\n" +
                                         encode(values, true));
  const auto tex = LoadTexture(path);
  EXPECT_EQ(tex->Size(), glm::uvec3(1, 2, 2));
  EXPECT_EQ(tex->Spacing(), glm::vec3(0.5f, 0.75f, 3.0f));
  EXPECT_EQ(texels16(*tex), (std::vector<std::uint16_t>{32763, 32773, 33068, 32468}));
}

TEST_F(VolumeIOFiles, nrrdAttachedGzipFloat) {
  const std::vector<float> values{1.0f, 2.0f, 3.0f, 5.0f};
  const std::string path = writeFile(dir_, "v.nrrd",
                                     "NRRD0005\ntype: float\ndimension: 3\nsizes: 2 1 2\n"
                                     "spacings: 2 nan 4\nendian: little\nencoding: gzip\n\n" +
                                         gzipBytes(encode(values, false)));
  const auto tex = LoadTexture(path);
  EXPECT_EQ(tex->GetFormat(), Texture::Format::R32F);
  EXPECT_EQ(tex->Spacing(), glm::vec3(2.0f, 1.0f, 4.0f));
  EXPECT_EQ(tex->ValueRange(), glm::vec2(1.0f, 5.0f));
  EXPECT_EQ(texelsFloat(*tex), (std::vector<float>{0.0f, 0.25f, 0.5f, 1.0f}));
}

TEST_F(VolumeIOFiles, nrrdDetachedUshortWithByteSkip) {
  const std::vector<std::uint16_t> values{10, 20, 30, 40};
  writeFile(dir_, "v.dat", "JUNK" + encode(values, false));
  const std::string path = writeFile(dir_, "v.nhdr",
                                     "NRRD0004\ntype: unsigned short\ndimension: 3\nsizes: 2 2 1\n"
                                     "endian: little\nencoding: raw\nbyte skip: 4\ndata file: v.dat\n");
  EXPECT_EQ(texels16(*LoadTexture(path)), values);
}

TEST_F(VolumeIOFiles, niftiUncompressedInt16WithRescale) {
  NiftiHeader h;
  h.pixdim = glm::vec3(0.5f, -0.5f, 2.0f);  // a flipped axis still has spacing 0.5
  h.slope = 1.0f;
  h.inter = 0.5f;  // stored 1023 is the value 1023.5, the window's centre
  const std::vector<std::int16_t> values(24, 1023);
  const std::string path = writeFile(dir_, "v.nii", niftiBytes(h, encode(values, false)));
  VolumeOptions o;
  o.window = glm::vec2(1023.5f, 4095.0f);
  const auto tex = LoadTexture(path, o);
  EXPECT_EQ(tex->Size(), glm::uvec3(2, 3, 4));
  EXPECT_EQ(tex->Spacing(), glm::vec3(0.5f, 0.5f, 2.0f));
  EXPECT_EQ(tex->ValueRange(), glm::vec2(-1024.0f, 3071.0f));
  EXPECT_EQ(texels16(*tex), std::vector<std::uint16_t>(24, 32768));
}

TEST_F(VolumeIOFiles, niftiSlopeScalesTheValueRange) {
  NiftiHeader h;
  h.dim = {3, 2, 1, 1};
  h.datatype = 2;
  h.bitpix = 8;
  h.slope = 2.0f;
  h.inter = -10.0f;
  const std::string path = writeFile(dir_, "v.nii", niftiBytes(h, std::string("\x00\xff", 2)));
  const auto tex = LoadTexture(path);
  EXPECT_EQ(tex->ValueRange(), glm::vec2(-10.0f, 500.0f));
  EXPECT_EQ(texels8(*tex), (std::vector<int>{0, 255}));
}

TEST_F(VolumeIOFiles, niftiBigEndianGzipUint16) {
  NiftiHeader h;
  h.dim = {4, 2, 2, 1, 1};  // a single time point is still a 3D volume
  h.datatype = 512;
  h.bigEndian = true;
  h.voxOffset = 400.0f;
  const std::vector<std::uint16_t> values{1, 256, 4095, 65535};
  const std::string file = niftiBytes(h, std::string(48, '\0') + encode(values, true));
  const std::string path = writeFile(dir_, "v.nii.gz", gzipBytes(file));
  const auto tex = LoadTexture(path);
  EXPECT_EQ(tex->Size(), glm::uvec3(2, 2, 1));
  EXPECT_EQ(texels16(*tex), values);
}

// --- broken files: each names the file, the field and what was expected ----

struct BrokenCase {
  const char* name;
  std::vector<std::pair<std::string, std::string>> files;  // written into the test folder
  std::string open;                                        // the file given to LoadTexture
  std::string message;                                     // "D/" stands for the folder
  VolumeOptions options = {};
};

// Names the case in ctest's listing instead of dumping its bytes.
void PrintTo(const BrokenCase& c, std::ostream* os) { *os << c.name; }

const std::string kMhd = "NDims = 3\nDimSize = 10 10 10\nElementType = MET_SHORT\n";
const std::string kNrrd = "NRRD0004\ntype: int16\ndimension: 3\nsizes: 2 2 2\nendian: little\n";
std::string nifti(const std::function<void(NiftiHeader&)>& edit, std::size_t dataBytes = 48) {
  NiftiHeader h;
  edit(h);
  return niftiBytes(h, std::string(dataBytes, '\0'));
}

std::vector<BrokenCase> brokenCases() {
  const std::string k2000(2000, '\0'), k16(16, '\0');
  return {
      {"truncatedRawData", {{"x.mhd", kMhd + "ElementDataFile = x.raw\n"}, {"x.raw", std::string(1000, '\0')}},
       "x.mhd", "D/x.raw: data: expected 2000 bytes (10 x 10 x 10 x 2), got 1000"},
      {"oversizedRawData", {{"x.raw", std::string(2001, '\0')}}, "x.raw",
       "D/x.raw: data: expected 2000 bytes (10 x 10 x 10 x 2), got 2001", rawOptions({10, 10, 10}, "int16")},
      {"rawHeaderBytesCountedInMessage", {{"x.den", k2000}}, "x.den",
       "D/x.den: data: expected 2000 bytes (10 x 10 x 10 x 2) after 62 header bytes, got 1938",
       [] {
         VolumeOptions o = rawOptions({10, 10, 10}, "int16");
         o.rawHeaderBytes = 62;
         return o;
       }()},
      {"rawWithoutSize", {{"x.raw", k2000}}, "x.raw", "D/x.raw: rawSize: expected 3 positive sizes, got 0 x 0 x 0"},
      {"rawUnknownType", {{"x.raw", k2000}}, "x.raw",
       "D/x.raw: rawType: expected int8, uint8, int16, uint16 or float32, got \"int32\"",
       rawOptions({10, 10, 10}, "int32")},
      {"missingDimSize", {{"x.mhd", "NDims = 3\nElementType = MET_SHORT\nElementDataFile = x.raw\n"}}, "x.mhd",
       "D/x.mhd: DimSize: expected 3 positive integers, got nothing"},
      {"badDimSize", {{"x.mhd", "NDims = 3\nDimSize = 256 256\nElementType = MET_SHORT\nElementDataFile = x.raw\n"}},
       "x.mhd", "D/x.mhd: DimSize: expected 3 positive integers, got \"256 256\""},
      {"twoDimensionalMetaImage", {{"x.mhd", "NDims = 2\nDimSize = 4 4\nElementDataFile = x.raw\n"}}, "x.mhd",
       "D/x.mhd: NDims: expected 3, got \"2\""},
      {"unknownMetaImageType",
       {{"x.mhd", "NDims = 3\nDimSize = 1 1 1\nElementType = MET_DOUBLE\nElementDataFile = x.raw\n"}}, "x.mhd",
       "D/x.mhd: ElementType: expected MET_CHAR, MET_UCHAR, MET_SHORT, MET_USHORT or MET_FLOAT, got "
       "\"MET_DOUBLE\""},
      {"metaImageWithoutDataFile", {{"x.mhd", kMhd}}, "x.mhd",
       "D/x.mhd: ElementDataFile: expected LOCAL or a file name, got nothing"},
      {"missingDataFile", {{"x.mhd", kMhd + "ElementDataFile = gone.raw\n"}}, "x.mhd",
       "D/x.mhd: ElementDataFile: cannot open \"D/gone.raw\": No such file or directory"},
      {"missingHeaderFile", {}, "none.mhd", "D/none.mhd: cannot open: No such file or directory"},
      {"unknownExtension", {{"x.vol", k16}}, "x.vol",
       "D/x.vol: unknown volume format (expected .mhd, .mha, .nrrd, .nhdr, .nii, .nii.gz, .raw or a folder of DICOM "
       "files)"},
      {"badMetaImageByteOrder",
       {{"x.mha", kMhd + "ElementByteOrderMSB = maybe\nElementDataFile = LOCAL\n" + k2000}}, "x.mha",
       "D/x.mha: ElementByteOrderMSB: expected True or False, got \"maybe\""},
      {"badMetaImageZlib",
       {{"x.mha", kMhd + "CompressedData = True\nElementDataFile = LOCAL\nnot zlib at all"}}, "x.mha",
       "D/x.mha: zlib: expected a complete zlib stream, got corrupt data (incorrect header check)"},
      {"nrrdBadMagic", {{"x.nrrd", "NRRB0004\ntype: int16\n"}}, "x.nrrd",
       "D/x.nrrd: magic: expected \"NRRD0001\" to \"NRRD0005\", got \"NRRB0004\""},
      {"nrrdEmptyFile", {{"x.nrrd", ""}}, "x.nrrd",
       "D/x.nrrd: magic: expected \"NRRD0001\" to \"NRRD0005\", got an empty file"},
      {"nrrdLineWithoutColon",
       {{"x.nrrd", "NRRD0004\n# comment\nkey:=value\ntype int16 " + std::string(100, 'x') + "\n"}}, "x.nrrd", "D/x.nrrd: line 4: expected \"field: value\", got \"type int16 " + std::string(69, 'x') + "\""},
      {"metaImageLineWithoutEquals", {{"x.mhd", "NDims = 3\n\nDimSize: 10 10 10\nElementDataFile = x.raw\n"}}, "x.mhd",
       "D/x.mhd: line 3: expected \"Key = Value\", got \"DimSize: 10 10 10\""},
      {"nrrdMissingEndian", {{"x.nrrd", "NRRD0004\ntype: int16\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n" + k16}},
       "x.nrrd", "D/x.nrrd: endian: expected little or big, got nothing"},
      {"nrrdUnknownType", {{"x.nrrd", "NRRD0004\ntype: double\ndimension: 3\n"}}, "x.nrrd",
       "D/x.nrrd: type: expected an 8- or 16-bit integer type or float, got \"double\""},
      {"nrrdFourDimensions", {{"x.nrrd", "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 3 2 2 2\n"}}, "x.nrrd",
       "D/x.nrrd: dimension: expected 3, got \"4\""},
      {"nrrdUnknownEncoding", {{"x.nrrd", kNrrd + "encoding: bzip2\n\n"}}, "x.nrrd",
       "D/x.nrrd: encoding: expected raw or gzip, got \"bzip2\""},
      {"nrrdBadGzip", {{"x.nrrd", kNrrd + "encoding: gzip\n\nthis is not gzip"}}, "x.nrrd",
       "D/x.nrrd: gzip: expected a complete gzip stream, got corrupt data (incorrect header check)"},
      {"nrrdTruncatedGzip", {{"x.nrrd", kNrrd + "encoding: gzip\n\n" + gzipBytes(k16).substr(0, 12)}}, "x.nrrd",
       "D/x.nrrd: gzip: expected a complete gzip stream, got a truncated stream"},
      {"nrrdGzipTooLong", {{"x.nrrd", kNrrd + "encoding: gzip\n\n" + gzipBytes(std::string(17, '\0'))}}, "x.nrrd",
       "D/x.nrrd: data: expected 16 bytes (2 x 2 x 2 x 2) once decompressed, got more than 16"},
      {"gzipHeaderClaimingTooMuchIsCaughtBeforeAllocating",
       {{"x.nrrd", "NRRD0004\ntype: int16\ndimension: 3\nsizes: 1000 1000 1000\nendian: little\nencoding: gzip\n\n" +
                       gzipBytes("abc")}},
       "x.nrrd", "D/x.nrrd: data: expected 2000000000 bytes (1000 x 1000 x 1000 x 2) once decompressed, got 3"},
      {"nrrdGzipTooShort", {{"x.nhdr", kNrrd + "encoding: gzip\ndata file: x.raw.gz\n"}, {"x.raw.gz", gzipBytes("abc")}},
       "x.nhdr", "D/x.raw.gz: data: expected 16 bytes (2 x 2 x 2 x 2) once decompressed, got 3"},
      {"nhdrWithoutDataFile", {{"x.nhdr", kNrrd + "encoding: raw\n"}}, "x.nhdr",
       "D/x.nhdr: data file: expected a file name, got nothing"},
      {"nrrdMissingDataFile", {{"x.nhdr", kNrrd + "encoding: raw\ndata file: gone.raw\n"}}, "x.nhdr",
       "D/x.nhdr: data file: cannot open \"D/gone.raw\": No such file or directory"},
      {"niftiBadSizeofHdr", {{"x.nii", nifti([](NiftiHeader& h) { h.sizeofHdr = 100; })}}, "x.nii",
       "D/x.nii: sizeof_hdr: expected 348 (NIfTI-1), got 100"},
      {"niftiBadMagic", {{"x.nii", nifti([](NiftiHeader& h) { h.magic = std::string("abc\x01", 4); })}}, "x.nii",
       "D/x.nii: magic: expected \"n+1\", got \"abc\\x01\""},
      {"niftiHeaderImagePair", {{"x.nii", nifti([](NiftiHeader& h) { h.magic = std::string("ni1\0", 4); })}},
       "x.nii", "D/x.nii: magic: expected \"n+1\" (a single .nii file, not a .hdr/.img pair), got \"ni1\""},
      {"niftiShortHeader", {{"x.nii", std::string(100, '\0')}}, "x.nii",
       "D/x.nii: header: expected 348 bytes, got 100"},
      {"niftiUnknownDatatype", {{"x.nii", nifti([](NiftiHeader& h) { h.datatype = 64; })}}, "x.nii",
       "D/x.nii: datatype: expected 2 (uint8), 4 (int16), 16 (float32), 256 (int8) or 512 (uint16), got 64"},
      {"niftiWrongBitpix", {{"x.nii", nifti([](NiftiHeader& h) { h.bitpix = 8; })}}, "x.nii",
       "D/x.nii: bitpix: expected 16 for datatype 4, got 8"},
      {"niftiTimeSeries", {{"x.nii", nifti([](NiftiHeader& h) { h.dim = {4, 2, 3, 4, 5}; })}}, "x.nii",
       "D/x.nii: dim: expected a 3D volume, got 4 dimensions (2 x 3 x 4 x 5)"},
      {"niftiTruncatedData", {{"x.nii", nifti([](NiftiHeader&) {}, 40)}}, "x.nii",
       "D/x.nii: data: expected 48 bytes (2 x 3 x 4 x 2) after 352 header bytes, got 40"},
      {"niftiFractionalVoxOffset", {{"x.nii", nifti([](NiftiHeader& h) { h.voxOffset = 352.5f; })}}, "x.nii",
       "D/x.nii: vox_offset: expected a whole number >= 348, got 352.5"},
      {"rawZeroSpacing", {{"x.raw", k2000}}, "x.raw", "D/x.raw: rawSpacing: expected 3 positive numbers, got 1 0 2.5",
       [] {
         VolumeOptions o = rawOptions({10, 10, 10}, "int16");
         o.rawSpacing = glm::vec3(1.0f, 0.0f, 2.5f);
         return o;
       }()},
      {"metaImageBadSpacing", {{"x.mhd", kMhd + "ElementSpacing = 1 -1 1\nElementDataFile = x.raw\n"}}, "x.mhd",
       "D/x.mhd: ElementSpacing: expected 3 positive numbers, got \"1 -1 1\""},
      {"nrrdBadSpaceDirections", {{"x.nrrd", kNrrd + "space directions: (1,0,0) (0,1,0)\nencoding: raw\n\n" + k16}},
       "x.nrrd", "D/x.nrrd: space directions: expected 3 non-zero vectors such as (1,0,0), got \"(1,0,0) (0,1,0)\""},
      {"niftiGzipTruncatedData", {{"x.nii.gz", gzipBytes(nifti([](NiftiHeader&) {}, 40))}}, "x.nii.gz",
       "D/x.nii.gz: data: expected 48 bytes (2 x 3 x 4 x 2) after 352 header bytes once decompressed, got 40"},
      {"niftiGzipShortHeader", {{"x.nii.gz", gzipBytes(std::string(200, '\0'))}}, "x.nii.gz",
       "D/x.nii.gz: header: expected 348 bytes, got 200"},
      {"niftiGzipCorrupt", {{"x.nii.gz", "\x1f\x8b garbage that is no deflate stream"}}, "x.nii.gz",
       "D/x.nii.gz: gzip: expected a complete gzip stream, got corrupt data (unknown compression method)"},
  };
}

class VolumeIOBroken : public ::testing::TestWithParam<BrokenCase> {};

TEST_P(VolumeIOBroken, throwsFileErrorNamingFileFieldAndExpectation) {
  const BrokenCase& c = GetParam();
  const std::string dir = test::TempDir(std::string("VolumeIOBroken_") + c.name);
  for (const auto& [name, content] : c.files) writeFile(dir, name, content);
  std::string expected = test::ReplaceAll(c.message, "D/", dir + "/");
  EXPECT_EQ(fileError([&] { LoadTexture(dir + "/" + c.open, c.options); }), expected);
}

INSTANTIATE_TEST_SUITE_P(AllReaders, VolumeIOBroken, ::testing::ValuesIn(brokenCases()),
                         [](const ::testing::TestParamInfo<BrokenCase>& info) { return info.param.name; });

TEST(VolumeIO, nonPositiveWindowIsAUsageError) {
  VolumeOptions o;
  o.window = glm::vec2(40.0f, 0.0f);
  EXPECT_THROW(LoadTexture("any.mhd", o), UsageError);
}

}  // namespace
}  // namespace aura
