// The over kernels against scalar references: every RGBA8 value triple on
// each instruction set, float bit for bit, straight alpha against eq. 4.4.
#include "core/compositing/OverKernels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace aura {
namespace {

// Sizes that exercise the kernels' 16-pixel bulk and their tail.
const std::vector<std::size_t> kSpanSizes{1, 2, 3, 5, 7, 13, 15, 16, 17, 31, 97, 1009};

std::uint8_t refOver8(unsigned f, unsigned b, unsigned fa) {
  const unsigned scaled = unsigned(std::lround(double(b) * (255 - fa) / 255.0));
  return std::uint8_t(std::min(f + scaled, 255u));
}

// Runs `check` with the RGBA8 kernels the CPU gets, then with the baseline
// ones (the same ones where it has no AVX2).
template <class F>
void forEachKernelIsa(F check) {
  for (const bool baseline : {false, true}) {
    const bool previous = UseBaselineOverKernels(baseline);
    SCOPED_TRACE("kernels " + std::string(OverKernelIsa()));
    check();
    UseBaselineOverKernels(previous);
  }
}

// Valid premultiplied RGBA8 pixels (colour <= alpha), some fully transparent
// or opaque.
std::vector<std::uint8_t> randomPremultiplied8(std::size_t pixels, std::mt19937& rng) {
  std::vector<std::uint8_t> p(pixels * 4);
  for (std::size_t i = 0; i < pixels; ++i) {
    const unsigned kind = rng() % 8;
    const unsigned a = kind == 0 ? 0 : kind == 1 ? 255 : rng() % 256;
    for (int c = 0; c < 3; ++c) p[4 * i + c] = std::uint8_t(a ? rng() % (a + 1) : 0);
    p[4 * i + 3] = std::uint8_t(a);
  }
  return p;
}

std::vector<float> randomPremultipliedF(std::size_t pixels, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> p(pixels * 4);
  for (std::size_t i = 0; i < pixels; ++i) {
    const float a = u(rng);
    for (int c = 0; c < 3; ++c) p[4 * i + c] = a * u(rng);
    p[4 * i + 3] = a;
  }
  return p;
}

TEST(OverKernels, mulDiv255RoundsToNearestForEveryPair) {
  for (unsigned a = 0; a < 256; ++a)
    for (unsigned b = 0; b < 256; ++b)
      ASSERT_EQ(MulDiv255(a, b), std::lround(a * b / 255.0)) << a << " * " << b;
}

TEST(OverKernels, rgba8OverEqualsTheRoundedScalarReferenceForEveryValueTriple) {
  // Every (colour, alpha, other value) triple on both sides, 256 pixels a
  // span, so the vectorised bulk is what runs; the colour is not limited to
  // the alpha, so the clamp is covered too.
  std::vector<std::uint8_t> ref(256 * 256);  // [alpha][other]
  for (unsigned a = 0; a < 256; ++a)
    for (unsigned b = 0; b < 256; ++b) ref[a * 256 + b] = refOver8(0, b, a);
  const auto expected = [&](unsigned f, unsigned b, unsigned a) { return std::min(f + ref[a * 256 + b], 255u); };
  forEachKernelIsa([&] {
    std::vector<std::uint8_t> front(256 * 4), others(256 * 4), viaFront(256 * 4), viaBehind(256 * 4);
    for (unsigned b = 0; b < 256; ++b)
      for (int c = 0; c < 4; ++c) others[4 * b + c] = std::uint8_t(b);
    for (unsigned fa = 0; fa < 256; ++fa)
      for (unsigned f = 0; f < 256; ++f) {
        for (unsigned b = 0; b < 256; ++b) {
          front[4 * b + 0] = front[4 * b + 1] = front[4 * b + 2] = std::uint8_t(f);
          front[4 * b + 3] = std::uint8_t(fa);
        }
        viaFront = others;
        OverFront(viaFront.data(), front.data(), 256);
        viaBehind = front;
        OverBehind(viaBehind.data(), others.data(), 256);
        for (unsigned b = 0; b < 256; ++b) {
          ASSERT_EQ(viaFront[4 * b], expected(f, b, fa)) << "f " << f << " fa " << fa << " b " << b;
          ASSERT_EQ(viaFront[4 * b + 3], expected(fa, b, fa)) << "alpha, fa " << fa << " b " << b;
          ASSERT_EQ(viaBehind[4 * b], viaFront[4 * b]) << "behind, f " << f << " fa " << fa << " b " << b;
          ASSERT_EQ(viaBehind[4 * b + 3], viaFront[4 * b + 3]) << "behind alpha, fa " << fa << " b " << b;
        }
      }
  });
}

TEST(OverKernels, rgba8OverTailsEqualTheRoundedScalarReferenceForEveryPair) {
  // Every (alpha, other value) pair again, in spans of 1..15 pixels (all
  // tail) and of 16k + 1..15 (bulk, then tail), so each tail path meets
  // every pair; the 256-pixel spans above never reach the tails.
  forEachKernelIsa([] {
    for (const bool bulk : {false, true}) {
      for (unsigned fa = 0; fa < 256; ++fa) {
        std::vector<std::uint8_t> front(256 * 4), others(256 * 4);
        for (unsigned b = 0; b < 256; ++b) {
          const std::uint8_t f[4] = {0, std::uint8_t(fa / 2), std::uint8_t(fa), std::uint8_t(fa)};
          for (int c = 0; c < 4; ++c) {
            front[4 * b + c] = f[c];
            others[4 * b + c] = std::uint8_t(b);
          }
        }
        auto viaFront = others, viaBehind = front;
        std::size_t at = 0;
        for (std::size_t k = 0; at < 256; ++k) {
          const std::size_t n = std::min<std::size_t>(256 - at, 1 + k % 15 + (bulk ? 16 * (1 + k % 3) : 0));
          OverFront(viaFront.data() + 4 * at, front.data() + 4 * at, n);
          OverBehind(viaBehind.data() + 4 * at, others.data() + 4 * at, n);
          at += n;
        }
        for (unsigned b = 0; b < 256; ++b)
          for (int c = 0; c < 4; ++c) {
            const std::uint8_t want = refOver8(front[4 * b + c], b, fa);
            ASSERT_EQ(viaFront[4 * b + c], want) << "fa " << fa << " b " << b << " channel " << c << " bulk " << bulk;
            ASSERT_EQ(viaBehind[4 * b + c], want) << "behind, fa " << fa << " b " << b << " channel " << c;
          }
      }
    }
  });
}

TEST(OverKernels, rgba8OverIsWithinHalfAStepOfTheRealValue) {
  forEachKernelIsa([] {
    std::mt19937 rng(1);
    for (const std::size_t n : kSpanSizes) {
      const auto front = randomPremultiplied8(n, rng), back = randomPremultiplied8(n, rng);
      const auto front2 = front, back2 = back;
      auto viaFront = back;
      OverFront(viaFront.data(), front.data(), n);
      auto viaBehind = front;
      OverBehind(viaBehind.data(), back.data(), n);
      for (std::size_t i = 0; i < 4 * n; ++i) {
        const double fa = front[(i & ~std::size_t(3)) + 3];
        const double exact = front[i] + back[i] * (255.0 - fa) / 255.0;
        ASSERT_LE(std::abs(viaFront[i] - exact), 0.5) << "n " << n << " channel " << i;
        ASSERT_EQ(viaFront[i], viaBehind[i]) << "n " << n << " channel " << i;
      }
      EXPECT_EQ(front, front2);  // the incoming side is left alone
      EXPECT_EQ(back, back2);
    }
  });
}

TEST(OverKernels, rgba8OverGivesEveryPixelItsValueInSpansWithTransparentRuns) {
  // Runs of transparent pixels, as in partial images, make whole 16-pixel
  // blocks of the incoming side zero, which the kernels skip.
  forEachKernelIsa([] {
    std::mt19937 rng(4);
    for (int span = 0; span < 16; ++span) {
      const std::size_t n = 200 + rng() % 300;
      auto incoming = randomPremultiplied8(n, rng);
      for (std::size_t i = 0; i < n;) {
        const std::size_t run = rng() % 48;
        for (std::size_t k = i; k < std::min(n, i + run); ++k)
          for (int c = 0; c < 4; ++c) incoming[4 * k + c] = 0;
        i += run + rng() % 24;
      }
      const auto own = randomPremultiplied8(n, rng);
      auto viaFront = own, viaBehind = own;
      OverFront(viaFront.data(), incoming.data(), n);
      OverBehind(viaBehind.data(), incoming.data(), n);
      for (std::size_t i = 0; i < 4 * n; ++i) {
        const std::size_t alpha = (i & ~std::size_t(3)) + 3;
        ASSERT_EQ(viaFront[i], refOver8(incoming[i], own[i], incoming[alpha])) << "span " << span << " channel " << i;
        ASSERT_EQ(viaBehind[i], refOver8(own[i], incoming[i], own[alpha])) << "span " << span << " channel " << i;
      }
    }
  });
}

TEST(OverKernels, rgba8OverSaturatesPixelsThatAreNotPremultiplied) {
  std::uint8_t dst[4] = {255, 255, 255, 255};
  const std::uint8_t front[4] = {200, 0, 0, 10};  // colour above alpha
  OverFront(dst, front, 1);
  EXPECT_EQ(dst[0], 255);  // 200 + 245: clamped, not wrapped
  EXPECT_EQ(dst[1], 245);
  EXPECT_EQ(dst[3], 255);
}

TEST(OverKernels, floatOverEqualsTheScalarReferenceExactly) {
  std::mt19937 rng(2);
  for (const std::size_t n : kSpanSizes) {
    const auto front = randomPremultipliedF(n, rng), back = randomPremultipliedF(n, rng);
    auto viaFront = back;
    OverFront(viaFront.data(), front.data(), n);
    auto viaBehind = front;
    OverBehind(viaBehind.data(), back.data(), n);
    for (std::size_t i = 0; i < 4 * n; ++i) {
      const float t = 1.0f - front[(i & ~std::size_t(3)) + 3];
      const float expected = front[i] + back[i] * t;
      ASSERT_EQ(viaFront[i], expected) << "n " << n << " channel " << i;
      ASSERT_EQ(viaBehind[i], expected) << "n " << n << " channel " << i;
    }
  }
}

// Thesis eq. 4.4 in double: the premultiplied result divided by its alpha.
void refStraight(const double* f, const double* b, double* out) {
  const double a = f[3] + b[3] * (1 - f[3]);
  for (int c = 0; c < 3; ++c) out[c] = a > 0 ? (f[3] * f[c] + b[3] * b[c] * (1 - f[3])) / a : 0;
  out[3] = a;
}

TEST(OverKernels, straightOverFollowsEquation44) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (const std::size_t n : kSpanSizes) {
    std::vector<float> front(4 * n), back(4 * n);
    for (auto& v : front) v = u(rng);
    for (auto& v : back) v = u(rng);
    front[3] = 0.0f;  // a transparent front pixel over ...
    back[3] = 0.0f;   // ... a transparent back: colour 0
    auto viaFront = back;
    OverFrontStraight(viaFront.data(), front.data(), n);
    auto viaBehind = front;
    OverBehindStraight(viaBehind.data(), back.data(), n);
    for (std::size_t i = 0; i < n; ++i) {
      double f[4], b[4], ref[4];
      for (int c = 0; c < 4; ++c) f[c] = front[4 * i + c], b[c] = back[4 * i + c];
      refStraight(f, b, ref);
      for (int c = 0; c < 4; ++c) {
        ASSERT_NEAR(viaFront[4 * i + c], ref[c], 1e-6) << "n " << n << " pixel " << i << " channel " << c;
        ASSERT_EQ(viaBehind[4 * i + c], viaFront[4 * i + c]);
      }
    }
    EXPECT_EQ(viaFront[0], 0.0f);
  }
  // RGBA8: the double result rounded to nearest, within half a step.
  for (const std::size_t n : kSpanSizes) {
    std::vector<std::uint8_t> front(4 * n), back(4 * n);
    for (auto& v : front) v = std::uint8_t(rng());
    for (auto& v : back) v = std::uint8_t(rng());
    auto dst = back;
    OverFrontStraight(dst.data(), front.data(), n);
    for (std::size_t i = 0; i < n; ++i) {
      double f[4], b[4], ref[4];
      for (int c = 0; c < 4; ++c) f[c] = front[4 * i + c] / 255.0, b[c] = back[4 * i + c] / 255.0;
      refStraight(f, b, ref);
      for (int c = 0; c < 4; ++c) ASSERT_LE(std::abs(dst[4 * i + c] - ref[c] * 255.0), 0.5 + 1e-3);
    }
  }
}

TEST(OverKernels, straightOverMatchesPremultipliedOverAfterConversion) {
  // Straight (c, a) is premultiplied (c a, a): both paths give one colour.
  const float front[4] = {0.8f, 0.4f, 0.2f, 0.5f}, back[4] = {0.1f, 0.6f, 1.0f, 0.25f};
  float straight[4];
  std::memcpy(straight, back, sizeof straight);
  OverFrontStraight(straight, front, 1);
  float pf[4] = {0.4f, 0.2f, 0.1f, 0.5f}, pb[4] = {0.025f, 0.15f, 0.25f, 0.25f};
  OverFront(pb, pf, 1);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(straight[c] * straight[3], pb[c], 1e-6) << c;
  EXPECT_FLOAT_EQ(straight[3], 0.625f);
  EXPECT_FLOAT_EQ(pb[3], 0.625f);
}

}  // namespace
}  // namespace aura
