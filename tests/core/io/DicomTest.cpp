// DICOM series through GDCM. The series are written at test time by
// dcmtk's dump2dcm (installed by scripts/setup.sh): the CT head as 108
// slice files, compared voxel for voxel with data/ct-head.mhd, and small
// synthetic series for orientation and the errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "aura/Volume.h"
#include "support/TestSupport.h"
#include "support/VolumeFileSupport.h"

namespace aura {
namespace {

using namespace test;

// One slice file, as dump2dcm's text ("(gggg,eeee) VR value" lines) describes it.
struct Slice {
  std::string name;
  glm::dvec3 position{0.0};
  std::vector<std::int16_t> pixels{0, 0, 0, 0, 0, 0};  // written as 16-bit little endian
  unsigned rows = 2, columns = 3;
  std::string series = "1.2.826.0.1.3680043.10.1.1", description = "synthetic";
  std::string orientation = "1\\0\\0\\0\\1\\0", pixelSpacing = "0.5\\0.25";
  std::string slope = "1", intercept = "0";
  unsigned bitsStored = 16, pixelRepresentation = 1;
  int instance = 1;
  std::string transferSyntax;  // empty: explicit VR little endian; else encapsulated pixels
};

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string dumpText(const Slice& s, const std::string& pixelFile) {
  std::string d;
  const auto line = [&](const std::string& tag, const std::string& vr, const std::string& value) {
    d += "(" + tag + ") " + vr + " " + value + "\n";
  };
  line("0002,0010", "UI", s.transferSyntax.empty() ? "=LittleEndianExplicit" : "[" + s.transferSyntax + "]");
  line("0008,0016", "UI", "=CTImageStorage");
  line("0008,0018", "UI", "[" + s.series + "." + std::to_string(s.instance) + "]");
  line("0008,0060", "CS", "CT");
  line("0008,103e", "LO", "[" + s.description + "]");
  line("0020,000d", "UI", "[1.2.826.0.1.3680043.10.1]");
  line("0020,000e", "UI", "[" + s.series + "]");
  line("0020,0013", "IS", std::to_string(s.instance));
  line("0020,0032", "DS", "[" + number(s.position.x) + "\\" + number(s.position.y) + "\\" + number(s.position.z) + "]");
  line("0020,0037", "DS", "[" + s.orientation + "]");
  line("0028,0002", "US", "1");
  line("0028,0004", "CS", "MONOCHROME2");
  line("0028,0010", "US", std::to_string(s.rows));
  line("0028,0011", "US", std::to_string(s.columns));
  line("0028,0030", "DS", "[" + s.pixelSpacing + "]");
  line("0028,0100", "US", "16");
  line("0028,0101", "US", std::to_string(s.bitsStored));
  line("0028,0102", "US", std::to_string(s.bitsStored - 1));
  line("0028,0103", "US", std::to_string(s.pixelRepresentation));
  line("0028,1052", "DS", s.intercept);
  line("0028,1053", "DS", s.slope);
  if (s.transferSyntax.empty()) {
    line("7fe0,0010", "OW", "=" + pixelFile);
  } else {
    d += "(7fe0,0010) OB (PixelSequence #=2)\n(fffe,e000) pi (no value available)\n"
         "(fffe,e000) pi 00\\01\\02\\03\\04\\05\\06\\07\n(fffe,e0dd) na (SequenceDelimitationItem)\n";
  }
  return d;
}

bool haveDump2dcm() { return std::system("command -v dump2dcm > /dev/null 2>&1") == 0; }

#define AURA_REQUIRE_DUMP2DCM()                                                                          \
  if (!haveDump2dcm()) GTEST_SKIP() << "dcmtk's dump2dcm is not installed (scripts/setup.sh installs it)"

// Writes the slices into dir with dump2dcm (their texts and pixels go to a
// work folder beside it, so that dir holds DICOM files only).
void writeSeries(const std::string& dir, const std::vector<Slice>& slices) {
  const std::string work = dir + ".work";
  std::filesystem::remove_all(work);
  std::filesystem::create_directories(work);
  std::filesystem::create_directories(dir);
  for (const Slice& s : slices) {
    writeFile(work, s.name + ".raw", encode(s.pixels, false));
    writeFile(work, s.name + ".dump", dumpText(s, s.name + ".raw"));
  }
  const std::string command =
      "cd '" + work + "' && ls | sed -n 's/[.]dump$//p' | xargs -P 4 -I{} dump2dcm -q {}.dump '" + dir + "/{}'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::filesystem::remove_all(work);
}

class Dicom : public ::testing::Test {
 protected:
  void SetUp() override { AURA_REQUIRE_DUMP2DCM(); }
  std::string dir_ = TempDir(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "/series";
};

// --- the CT head ------------------------------------------------------------

// As a CT scanner writes it: 12 of 16 bits stored, unsigned, HU = stored - 1024.
// File names and instance numbers are out of order: only the positions tell.
TEST_F(Dicom, ctHeadSeriesEqualsTheMetaImageVoxelForVoxel) {
  AURA_REQUIRE_DATA(mhd, "ct-head.mhd");
  AURA_REQUIRE_DATA(raw, "ct-head.raw");
  const auto reference = LoadTexture(mhd);
  const glm::uvec3 n = reference->Size();
  std::ifstream in(raw, std::ios::binary);
  std::vector<std::int16_t> hu(std::size_t(n.x) * n.y * n.z);
  in.read(reinterpret_cast<char*>(hu.data()), std::streamsize(hu.size() * 2));
  ASSERT_TRUE(in);

  std::vector<Slice> slices(n.z);
  for (unsigned k = 0; k < n.z; ++k) {
    Slice& s = slices[k];
    s.name = "IM" + std::to_string(1000 + k * 41 % n.z);
    s.instance = int(n.z - k);
    s.position = glm::dvec3(-122.5, -110.25, -80.0 + 1.5 * k);
    s.rows = n.y;
    s.columns = n.x;
    s.pixelSpacing = "0.9570312\\0.9570312";
    s.bitsStored = 12;
    s.pixelRepresentation = 0;
    s.intercept = "-1024";
    s.pixels.assign(hu.begin() + std::ptrdiff_t(k) * n.x * n.y, hu.begin() + std::ptrdiff_t(k + 1) * n.x * n.y);
    for (std::int16_t& v : s.pixels) v = std::int16_t(v + 1024);
  }
  writeSeries(dir_, slices);

  const auto t = LoadTexture(dir_);
  EXPECT_EQ(t->GetFormat(), Texture::Format::R16);
  EXPECT_EQ(t->Size(), n);
  EXPECT_EQ(t->Spacing().x, reference->Spacing().x);
  EXPECT_EQ(t->Spacing().y, reference->Spacing().y);
  EXPECT_NEAR(t->Spacing().z, reference->Spacing().z, 1e-6f);
  EXPECT_EQ(t->Direction(), glm::mat3(1.0f));
  EXPECT_EQ(t->Origin(), glm::vec3(-122.5f, -110.25f, -80.0f));
  // Texel = stored = HU + 1024, standing for HU -1024 .. 64511 after the rescale.
  EXPECT_EQ(t->ValueRange(), glm::vec2(-1024.0f, 64511.0f));
  const auto a = texels16(*reference), b = texels16(*t);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i] - 32768 + 1024 != b[i];
  EXPECT_EQ(differ, 0u) << "voxels whose Hounsfield value differs from the MetaImage's";

  // In data units both are the same: one window gives the same texels.
  VolumeOptions o;
  o.window = glm::vec2(1023.5f, 4095.0f);
  EXPECT_TRUE(LoadTexture(dir_, o)->Data() == LoadTexture(mhd, o)->Data());

  std::vector<std::string> files;
  for (const Slice& s : slices) files.push_back(dir_ + "/" + s.name);
  EXPECT_TRUE(LoadDicomSeries(files)->Data() == t->Data());
}

// --- small synthetic series ---------------------------------------------------

std::vector<std::int16_t> filled(std::int16_t v) { return std::vector<std::int16_t>(6, v); }

// Sagittal slices: rows along +y, columns along -z, so the normal is -x;
// the slice at x = 10 comes first.
TEST_F(Dicom, sagittalSeriesIsSortedAlongItsNormalAndPlaced) {
  std::vector<Slice> slices(3);
  const double xs[] = {6.0, 10.0, 8.0};
  for (int i = 0; i < 3; ++i) {
    slices[i].name = std::string(1, char('a' + i));
    slices[i].position = glm::dvec3(xs[i], -20.0, 30.0);
    slices[i].orientation = "0\\1\\0\\0\\0\\-1";
    slices[i].pixels = filled(std::int16_t(xs[i]));
    slices[i].slope = "2";
    slices[i].intercept = "-10";
  }
  writeSeries(dir_, slices);
  const auto t = LoadTexture(dir_);
  EXPECT_EQ(t->Size(), glm::uvec3(3, 2, 3));
  EXPECT_EQ(t->Spacing(), glm::vec3(0.25f, 0.5f, 2.0f));
  EXPECT_EQ(t->Direction(), glm::mat3(glm::vec3(0, 1, 0), glm::vec3(0, 0, -1), glm::vec3(-1, 0, 0)));
  EXPECT_EQ(t->Origin(), glm::vec3(10.0f, -20.0f, 30.0f));
  EXPECT_EQ(t->ValueRange(), glm::vec2(2.0f * -32768 - 10, 2.0f * 32767 - 10));
  const auto v = texels16(*t);
  EXPECT_EQ(v[0], 32768 + 10);
  EXPECT_EQ(v[6], 32768 + 8);
  EXPECT_EQ(v[12], 32768 + 6);
}

TEST_F(Dicom, aSeriesIsPickedBySeriesInstanceUid) {
  std::vector<Slice> slices(3);
  for (int i = 0; i < 3; ++i) {
    slices[i].name = std::string(1, char('a' + i));
    slices[i].position.z = 2.0 * i;
  }
  slices[0].series = slices[1].series = "1.2.3";
  slices[0].description = slices[1].description = "CT head";
  slices[2].series = "1.2.4";
  slices[2].description = "scout";
  writeSeries(dir_, slices);
  EXPECT_EQ(fileError([&] { LoadTexture(dir_); }),
            dir_ + ": DICOM series: expected one series (pick one by its SeriesInstanceUID with "
                   "VolumeOptions::dicomSeries), got 2: 1.2.3 (\"CT head\", 2 files), 1.2.4 (\"scout\", 1 file)");
  VolumeOptions o;
  o.dicomSeries = "1.2.3";
  EXPECT_EQ(LoadTexture(dir_, o)->Size(), glm::uvec3(3, 2, 2));
  o.dicomSeries = "1.2.4";
  EXPECT_EQ(LoadTexture(dir_, o)->Size(), glm::uvec3(3, 2, 1));
  o.dicomSeries = "9.9";
  EXPECT_EQ(fileError([&] { LoadTexture(dir_, o); }),
            dir_ + ": VolumeOptions::dicomSeries: expected one of 1.2.3 (\"CT head\", 2 files), 1.2.4 (\"scout\", "
                   "1 file), got \"9.9\"");
}

// A header that claims more pixels than the file holds is refused before
// the volume's memory is allocated (7.2 GB here).
TEST_F(Dicom, pixelsBeyondTheFileAreRefusedBeforeAllocating) {
  Slice s;
  s.name = "a";
  s.rows = s.columns = 60000;
  writeSeries(dir_, {s});
  const std::string file = dir_ + "/a";
  EXPECT_EQ(fileError([&] { LoadTexture(dir_); }),
            file + ": pixel data: expected at least 7200000000 bytes (60000 x 60000 x 2), got a file of " +
                std::to_string(std::filesystem::file_size(file)) + " bytes");
}

// Each case: the slices (positions along z), what to change, and the message ("D" is the folder).
struct BrokenSeries {
  const char* name;
  std::vector<double> z;
  std::function<void(std::vector<Slice>&)> edit;
  std::string message;
};
void PrintTo(const BrokenSeries& c, std::ostream* os) { *os << c.name; }

std::vector<BrokenSeries> brokenSeries() {
  return {
      {"mixedSizes", {0, 1, 2}, [](auto& s) { s[1].rows = 1, s[1].pixels.resize(3); },
       "D/b: Columns x Rows: expected 3 x 2 (as in D/a), got 3 x 1"},
      {"missingSlice", {0, 1.5, 3, 6}, [](auto&) {},
       "D: slice positions: expected slices every 1.5 mm, got 3 mm between D/c and D/d (a missing slice?)"},
      {"samePosition", {0, 1, 1}, [](auto&) {},
       "D/c: ImagePositionPatient: expected a slice position of its own, got the one of D/b"},
      {"mixedRescale", {0, 1}, [](auto& s) { s[1].slope = "2"; },
       "D/b: RescaleSlope, RescaleIntercept: expected 1, 0 (as in D/a), got 2, 0"},
      {"tiltedSlice", {0, 1}, [](auto& s) { s[1].orientation = "1\\0\\0\\0\\0.8\\0.6"; },
       "D/b: ImageOrientationPatient: expected \"1 0 0 0 1 0\" (as in D/a), got \"1 0 0 0 0.8 0.6\""},
      {"noPixelSpacing", {0}, [](auto& s) { s[0].pixelSpacing = ""; },
       "D/a: PixelSpacing: expected 2 positive numbers, got nothing"},
      {"transferSyntaxGdcmCannotDecode", {0}, [](auto& s) { s[0].transferSyntax = "1.2.840.10008.1.2.4.100"; },
       "D/a: pixel data: expected pixel data GDCM can decode, got transfer syntax 1.2.840.10008.1.2.4.100 (MPEG2 "
       "Main Profile @ Main Level)"},
  };
}

class DicomBroken : public ::testing::TestWithParam<BrokenSeries> {};

TEST_P(DicomBroken, throwsFileErrorNamingFileFieldAndExpectation) {
  AURA_REQUIRE_DUMP2DCM();
  const BrokenSeries& c = GetParam();
  const std::string dir = TempDir(std::string("DicomBroken_") + c.name) + "/series";
  std::vector<Slice> slices(c.z.size());
  for (std::size_t i = 0; i < slices.size(); ++i) {
    slices[i].name = std::string(1, char('a' + i));
    slices[i].position.z = c.z[i];
  }
  c.edit(slices);
  writeSeries(dir, slices);
  std::string expected = test::ReplaceAll(c.message, "D/", dir + "/");
  if (expected.starts_with("D:")) expected.replace(0, 1, dir);
  EXPECT_EQ(fileError([&] { LoadTexture(dir); }), expected);
}

INSTANTIATE_TEST_SUITE_P(Series, DicomBroken, ::testing::ValuesIn(brokenSeries()),
                         [](const ::testing::TestParamInfo<BrokenSeries>& info) { return info.param.name; });

TEST(DicomFolder, aFolderWithoutDicomImagesSaysSo) {
  const std::string dir = TempDir("DicomFolder_none");
  EXPECT_EQ(fileError([&] { LoadTexture(dir); }),
            dir + ": DICOM series: expected a folder of DICOM images, got an empty folder");
  writeFile(dir, "readme.txt", "not DICOM\n");
  EXPECT_EQ(fileError([&] { LoadTexture(dir); }),
            dir + ": DICOM series: expected a folder of DICOM images, got 1 file that is no DICOM image");
  EXPECT_EQ(fileError([&] { LoadDicomSeries({dir + "/readme.txt"}); }),
            dir + "/readme.txt: DICOM: expected a DICOM image, got a file that is none");
  EXPECT_EQ(fileError([&] { LoadDicomSeries({dir + "/gone.dcm"}); }),
            dir + "/gone.dcm: cannot open: No such file or directory");
}

TEST(DicomFolder, noFilesIsAUsageError) { EXPECT_THROW(LoadDicomSeries({}), UsageError); }

}  // namespace
}  // namespace aura
