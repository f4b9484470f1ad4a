// Orientation from the headers: NIfTI sform/qform and NRRD space
// directions/origin become Texture::Direction() and Origin(), in LPS.
#include <gtest/gtest.h>

#include <cmath>

#include "aura/Volume.h"
#include "support/TestSupport.h"
#include "support/VolumeFileSupport.h"

namespace aura {
namespace {

using namespace test;

void expectOrientation(const Texture& t, const glm::vec3& x, const glm::vec3& y, const glm::vec3& z,
                       const glm::vec3& origin) {
  const glm::vec3 want[] = {x, y, z};
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(t.Direction()[c][r], want[c][r], 1e-6f) << "column " << c << " row " << r;
  for (int r = 0; r < 3; ++r) EXPECT_NEAR(t.Origin()[r], origin[r], 1e-5f) << "origin " << r;
}

class VolumeOrientation : public ::testing::Test {
 protected:
  std::string dir_ = TempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());

  std::shared_ptr<Texture> nifti(const NiftiHeader& h) {
    return LoadTexture(writeFile(dir_, "v.nii", niftiBytes(h, std::string(48, '\0'))));
  }
  std::shared_ptr<Texture> nrrd(const std::string& fields) {
    return LoadTexture(writeFile(dir_, "v.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n" + fields +
                                                     "encoding: raw\n\n" + std::string(8, '\0')));
  }
};

// A flipped x axis in NIfTI's RAS: x runs to the right, which is -x in LPS;
// the y axis (anterior) is -y in LPS. The sform wins over the qform.
TEST_F(VolumeOrientation, niftiFlippedSformWinsOverQform) {
  NiftiHeader h;
  h.pixdim = glm::vec3(2.0f, 3.0f, 4.0f);
  h.sformCode = 1;
  h.srow = glm::mat3x4(glm::vec4(-2, 0, 0, 10), glm::vec4(0, 3, 0, -20), glm::vec4(0, 0, 4, 30));
  h.qformCode = 1;
  h.quatern = glm::vec3(0, 0, 1);  // ignored: 180 degrees about z
  const auto t = nifti(h);
  EXPECT_EQ(t->Spacing(), glm::vec3(2.0f, 3.0f, 4.0f));
  expectOrientation(*t, {1, 0, 0}, {0, -1, 0}, {0, 0, 1}, {-10, 20, 30});
}

// 30 degrees about z with qfac -1 (a left-handed voxel grid).
TEST_F(VolumeOrientation, niftiObliqueQformWhenSformCodeIsZero) {
  NiftiHeader h;
  h.pixdim = glm::vec3(1.0f, 1.0f, 2.0f);
  h.qfac = -1.0f;
  h.qformCode = 1;
  h.quatern = glm::vec3(0.0f, 0.0f, float(std::sin(M_PI / 12)));
  h.qoffset = glm::vec3(5, 6, 7);
  h.srow = glm::mat3x4(glm::vec4(9), glm::vec4(9), glm::vec4(9));  // ignored: sform_code 0
  const auto t = nifti(h);
  const float c = std::sqrt(3.0f) / 2.0f, s = 0.5f;
  EXPECT_EQ(t->Spacing(), glm::vec3(1.0f, 1.0f, 2.0f));
  expectOrientation(*t, {-c, -s, 0}, {s, -c, 0}, {0, 0, -1}, {-5, -6, 7});
}

TEST_F(VolumeOrientation, niftiWithoutQformOrSformIsInVoxelOrder) {
  NiftiHeader h;
  h.pixdim = glm::vec3(-0.5f, 0.5f, 2.0f);
  h.quatern = glm::vec3(0, 0, 1);
  h.srow = glm::mat3x4(glm::vec4(9), glm::vec4(9), glm::vec4(9));
  const auto t = nifti(h);
  EXPECT_EQ(t->Spacing(), glm::vec3(0.5f, 0.5f, 2.0f));
  EXPECT_EQ(t->Direction(), glm::mat3(1.0f));
  EXPECT_EQ(t->Origin(), glm::vec3(0.0f));
}

TEST_F(VolumeOrientation, niftiDegenerateSformIsAnError) {
  NiftiHeader h;
  h.sformCode = 2;
  const std::string path = writeFile(dir_, "v.nii", niftiBytes(h, std::string(48, '\0')));
  EXPECT_EQ(fileError([&] { LoadTexture(path); }),
            path + ": srow_x, srow_y, srow_z: expected 3 finite, non-zero axes and a finite offset, got (0, 0, 0) "
                   "(0, 0, 0) (0, 0, 0) at 0, 0, 0");
}

TEST_F(VolumeOrientation, nrrdFlippedRasBecomesLps) {
  const auto t = nrrd(
      "space: right-anterior-superior\nspace directions: (-0.5,0,0) (0,0.5,0) (0,0,2)\nspace origin: (1,2,3)\n");
  EXPECT_EQ(t->Spacing(), glm::vec3(0.5f, 0.5f, 2.0f));
  expectOrientation(*t, {1, 0, 0}, {0, -1, 0}, {0, 0, 1}, {-1, -2, 3});
}

TEST_F(VolumeOrientation, nrrdObliqueLpsIsKept) {
  const auto t = nrrd("space: LPS\nspace directions: (3,4,0) (-4,3,0) (0,0,2)\nspace origin: (-10.5, 0, 7)\n");
  EXPECT_EQ(t->Spacing(), glm::vec3(5.0f, 5.0f, 2.0f));
  expectOrientation(*t, {0.6f, 0.8f, 0}, {-0.8f, 0.6f, 0}, {0, 0, 1}, {-10.5f, 0, 7});
}

TEST_F(VolumeOrientation, nrrdSpacingsAloneKeepVoxelOrder) {
  const auto t = nrrd("spacings: 1 2 3\n");
  EXPECT_EQ(t->Spacing(), glm::vec3(1.0f, 2.0f, 3.0f));
  EXPECT_EQ(t->Direction(), glm::mat3(1.0f));
  EXPECT_EQ(t->Origin(), glm::vec3(0.0f));
}

TEST_F(VolumeOrientation, nrrdBadSpaceOrOriginIsAnError) {
  for (const auto& c : std::vector<std::pair<std::string, std::string>>{
           {"space: sideways\n",
            "space: expected a 3D space such as left-posterior-superior or right-anterior-superior, got \"sideways\""},
           {"space origin: (1,2)\n", "space origin: expected a point such as (0,0,0), got \"(1,2)\""},
           {"space origin: (1,nan,2)\n", "space origin: expected a point such as (0,0,0), got \"(1,nan,2)\""}}) {
    EXPECT_EQ(fileError([&] { nrrd(c.first); }), dir_ + "/v.nrrd: " + c.second);  // fields, message
  }
}

// Colin27 (ch2) in MNI space: RAS axes, so -x and -y in LPS.
TEST(VolumeOrientationData, mriHeadNiftiIsPlacedByItsHeader) {
  AURA_REQUIRE_DATA(path, "mri-head.nii.gz");
  expectOrientation(*LoadTexture(path), {-1, 0, 0}, {0, -1, 0}, {0, 0, 1}, {90, 125, -71});
}

}  // namespace
}  // namespace aura
