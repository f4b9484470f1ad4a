#include "support/TestSupport.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "aura/Error.h"

namespace aura::test {

std::string DataFile(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(AURA_TEST_DATA_DIR) / name;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

ImageDiff Compare(const Image& a, const Image& b) {
  AURA_ASSERT(a.Width() == b.Width() && a.Height() == b.Height(),
              "aura::test::Compare(): images differ in size");
  ImageDiff d;
  double sum = 0.0;
  for (unsigned y = 0; y < a.Height(); ++y)
    for (unsigned x = 0; x < a.Width(); ++x) {
      const Color ca = a.At(x, y), cb = b.At(x, y);
      for (int c = 0; c < 4; ++c) {
        const double diff = std::abs(double(ca[c]) - double(cb[c]));
        d.max = std::max(d.max, diff);
        sum += diff;
      }
    }
  const double n = 4.0 * a.Width() * a.Height();
  d.mean = n > 0 ? sum / n : 0.0;
  return d;
}

std::string TempDir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(AURA_BINARY_DIR) / "test-output" / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

}  // namespace aura::test
