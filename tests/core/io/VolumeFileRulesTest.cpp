// The rules for the files a volume header names (#12): regular files only,
// inside the header's folder unless allowed, and inflation no further than
// the header's claim.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <future>
#include <numeric>
#include <random>

#include "aura/Volume.h"
#include "support/TestSupport.h"
#include "support/VolumeFileSupport.h"

namespace aura {
namespace {

using namespace test;

const std::string kMhd = "NDims = 3\nDimSize = 10 10 10\nElementType = MET_SHORT\n";
const std::string kNrrd = "NRRD0004\ntype: int16\ndimension: 3\nsizes: 10 10 10\nendian: little\nencoding: raw\n";
const std::string kOutsideHint = " (set VolumeOptions::allowDataOutsideHeaderFolder to allow it)";

class VolumeFileRules : public ::testing::Test {
 protected:
  std::string dir_ = TempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());

  // LoadTexture's FileError, with a FIFO's reader let go if it blocks (as it
  // did before data files had to be regular files).
  std::string loadError(const std::string& header, const std::string& fifo = "") {
    auto result = std::async(std::launch::async, [&] { return fileError([&] { LoadTexture(header); }); });
    if (result.wait_for(std::chrono::seconds(5)) == std::future_status::timeout && !fifo.empty()) {
      const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
      if (fd >= 0) ::close(fd);
      return "(blocked on the FIFO) " + result.get();
    }
    return result.get();
  }
};

TEST_F(VolumeFileRules, fifoAsDataFileIsRefusedWithoutBlocking) {
  const std::string fifo = dir_ + "/x.raw";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string header = writeFile(dir_, "x.mhd", kMhd + "ElementDataFile = x.raw\n");
  EXPECT_EQ(loadError(header, fifo), header + ": ElementDataFile: cannot open \"" + fifo + "\": not a regular file");
}

TEST_F(VolumeFileRules, fifoAsHeaderIsRefused) {
  const std::string fifo = dir_ + "/x.nrrd";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(loadError(fifo, fifo), fifo + ": cannot open: not a regular file");
}

TEST_F(VolumeFileRules, deviceAsDataFileIsRefused) {
  const std::string header = writeFile(dir_, "x.nhdr", kNrrd + "data file: zero\n");
  std::filesystem::create_symlink("/dev/zero", dir_ + "/zero");
  VolumeOptions o;
  o.allowDataOutsideHeaderFolder = true;  // the link leads out; the device is what is refused
  EXPECT_EQ(fileError([&] { LoadTexture(header, o); }),
            header + ": data file: cannot open \"" + dir_ + "/zero\": not a regular file");
}

TEST_F(VolumeFileRules, absoluteDataFileIsRefusedBeforeItIsOpened) {
  const std::string header = writeFile(dir_, "x.mhd", kMhd + "ElementDataFile = /etc/shadow\n");
  EXPECT_EQ(loadError(header),
            header + ": ElementDataFile: expected a file in the header's folder, got \"/etc/shadow\"" + kOutsideHint);
}

TEST_F(VolumeFileRules, dataFileAboveTheFolderIsRefused) {
  std::filesystem::create_directories(dir_ + "/scans");
  writeFile(dir_, "secret.raw", std::string(2000, '\0'));
  const std::string header = writeFile(dir_ + "/scans", "x.nhdr", kNrrd + "data file: ../secret.raw\n");
  EXPECT_EQ(loadError(header),
            header + ": data file: expected a file in the header's folder, got \"../secret.raw\"" + kOutsideHint);
}

TEST_F(VolumeFileRules, symbolicLinkOutOfTheFolderIsRefused) {
  std::filesystem::create_directories(dir_ + "/scans");
  writeFile(dir_, "secret.raw", std::string(2000, '\0'));
  std::filesystem::create_symlink("../secret.raw", dir_ + "/scans/x.raw");
  const std::string header = writeFile(dir_ + "/scans", "x.mhd", kMhd + "ElementDataFile = x.raw\n");
  EXPECT_EQ(loadError(header),
            header + ": ElementDataFile: expected a file in the header's folder, got \"x.raw\"" + kOutsideHint);
}

TEST_F(VolumeFileRules, dataFilesInTheFolderOrBelowAreRead) {
  std::filesystem::create_directories(dir_ + "/sub");
  writeFile(dir_ + "/sub", "x.raw", std::string(2000, '\1'));
  std::filesystem::create_symlink("sub/x.raw", dir_ + "/link.raw");
  for (const char* name : {"sub/x.raw", "./sub/../sub/x.raw", "link.raw"}) {
    const auto tex = LoadTexture(writeFile(dir_, "x.mhd", kMhd + "ElementDataFile = " + std::string(name) + "\n"));
    EXPECT_EQ(tex->Data().size(), 2000u) << name;
  }
}

TEST_F(VolumeFileRules, allowDataOutsideHeaderFolderReadsAnAbsoluteName) {
  const std::string other = TempDir("VolumeFileRules_other");
  const std::string data = writeFile(other, "x.raw", std::string(2000, '\0'));
  const std::string header = writeFile(dir_, "x.nhdr", kNrrd + "data file: " + data + "\n");
  VolumeOptions o;
  o.allowDataOutsideHeaderFolder = true;
  EXPECT_EQ(LoadTexture(header, o)->Data().size(), 2000u);
}

// A stream of 64 MiB behind a header that claims 1 MiB: gzip members back to
// back, each 1 MiB of zeros in about 1 kB. Before the fix the loader inflated
// all of it to count it ("got 67108864"); now it stops at 1 MiB + 1 byte.
TEST_F(VolumeFileRules, inflationStopsAtTheSizeTheHeaderClaims) {
  const std::string member = gzipBytes(std::string(std::size_t(1) << 20, '\0'));
  std::string stream;
  for (int i = 0; i < 64; ++i) stream += member;
  const std::string header = writeFile(
      dir_, "x.nrrd",
      "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1024 1024 1\nencoding: gzip\n\n" + stream);
  EXPECT_EQ(fileError([&] { LoadTexture(header); }),
            header + ": data: expected 1048576 bytes (1024 x 1024 x 1 x 1) once decompressed, got more than 1048576");
}

long peakRssKiB() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

// 1 MiB of incompressible bytes behind a header that claims 1 GiB: the
// stream is counted before the texture is allocated, so the error costs no
// 1 GiB (before, the texture was allocated and zeroed first; each test runs
// in a process of its own, so the peak RSS is this test's).
TEST_F(VolumeFileRules, aSmallStreamClaimingAGibibyteFailsBeforeAllocatingIt) {
  std::string random(std::size_t(1) << 20, '\0');
  std::mt19937 rng(7);
  for (char& c : random) c = char(rng());
  const std::string header = writeFile(
      dir_, "x.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1024 1024 1024\nencoding: gzip\n\n" + gzipBytes(random));
  const long before = peakRssKiB();
  EXPECT_EQ(fileError([&] { LoadTexture(header); }),
            header + ": data: expected 1073741824 bytes (1024 x 1024 x 1024 x 1) once decompressed, got 1048576");
  EXPECT_LT(peakRssKiB() - before, 256 * 1024) << "KiB of peak RSS for the error";
}

// A stream that compresses far beyond real scans but holds what it claims is
// counted, then inflated again into the texture.
TEST_F(VolumeFileRules, aHighlyCompressedStreamThatHoldsItsClaimIsRead) {
  std::string runs(std::size_t(4) << 20, '\0');
  for (std::size_t i = 0; i < runs.size(); ++i) runs[i] = char((i >> 12) % 251);
  const std::string stream = gzipBytes(runs);
  ASSERT_LT(stream.size() * 64, runs.size());  // the counting path
  const std::string header = writeFile(
      dir_, "x.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 256 256 64\nencoding: gzip\n\n" + stream);
  const auto tex = LoadTexture(header);
  ASSERT_EQ(tex->Data().size(), runs.size());
  EXPECT_EQ(texelSum(*tex), std::accumulate(runs.begin(), runs.end(), std::uint64_t(0),
                                            [](std::uint64_t a, char c) { return a + std::uint8_t(c); }));
}

}  // namespace
}  // namespace aura
