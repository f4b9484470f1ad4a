#include "core/compositing/OverKernels.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace aura {
namespace {

// One premultiplied RGBA8 channel: f + round(b * t / 255), clamped so that
// pixels that are not validly premultiplied (colour > alpha) saturate instead
// of wrapping. 16-bit lanes: b * t + 128 + 254 < 65536, and f + 255 fits a
// signed 16-bit min, which SSE2 has (pminsw); a 32-bit or unsigned min would
// keep GCC from vectorising at -O2.
inline std::uint8_t over8(std::uint8_t f, std::uint8_t b, std::uint16_t t) {
  const auto x = std::uint16_t(b * t + 128);
  const auto scaled = std::uint16_t((x + (x >> 8)) >> 8);
  return std::uint8_t(std::min<std::int16_t>(std::int16_t(f + scaled), 255));
}

inline void pixelFront8(std::uint8_t* __restrict d, const std::uint8_t* __restrict f) {
  const auto t = std::uint16_t(255 - f[3]);
  const std::uint8_t r = over8(f[0], d[0], t), g = over8(f[1], d[1], t), b = over8(f[2], d[2], t),
                     a = over8(f[3], d[3], t);
  d[0] = r, d[1] = g, d[2] = b, d[3] = a;
}

inline void pixelBehind8(std::uint8_t* __restrict d, const std::uint8_t* __restrict k) {
  const auto t = std::uint16_t(255 - d[3]);
  const std::uint8_t r = over8(d[0], k[0], t), g = over8(d[1], k[1], t), b = over8(d[2], k[2], t),
                     a = over8(d[3], k[3], t);
  d[0] = r, d[1] = g, d[2] = b, d[3] = a;
}

// GCC's -O2 cost model ("very cheap") vectorises a loop only if no scalar
// epilogue is needed, so the bulk runs over a multiple of 16 pixels and the
// rest goes through a second loop with the same per-pixel code. The x86-64
// kernels below use this only for their tails.
constexpr std::size_t kBlock = 16;

template <bool kFront>
void blend8Scalar(std::uint8_t* __restrict dst, const std::uint8_t* __restrict in, std::size_t n) {
  const auto pixel = kFront ? pixelFront8 : pixelBehind8;
  const std::size_t bulk = n & ~(kBlock - 1);
  for (std::size_t i = 0; i < bulk; ++i) pixel(dst + 4 * i, in + 4 * i);
  for (std::size_t i = bulk; i < n; ++i) pixel(dst + 4 * i, in + 4 * i);
}

#if defined(__x86_64__)
// The same integers as over8, a whole pixel per 32-bit lane instead of a
// channel per 16-bit lane (GCC's own vectorisation of the loop above spends
// most of its instructions de- and re-interleaving the channels). The even
// bytes (r, b) and the odd bytes (g, a) are multiplied in two sets of 16-bit
// lanes by t = 255 - alpha, which sits in both 16-bit halves of its pixel;
// round(x / 255) = mulhi(x + 128, 257), equal to over8's (y + (y >> 8)) >> 8
// for y = x + 128 < 65536; the clamp is an unsigned saturating byte add.
//
// A 16-pixel block (one cache line) of incoming pixels that are all zero
// bits leaves dst as it is on either side (f + round(b * 255 / 255) = b in
// front, d + 0 behind), so it is skipped without reading or writing dst:
// partial images of sort-last are mostly such blocks.
inline __m128i over4(__m128i f, __m128i b) {  // f + round(b * (255 - f.alpha) / 255), saturated
  __m128i t = _mm_srli_epi32(_mm_xor_si128(f, _mm_set1_epi8(-1)), 24);
  t = _mm_or_si128(t, _mm_slli_epi32(t, 16));
  const __m128i half = _mm_set1_epi16(128), k257 = _mm_set1_epi16(257);
  const __m128i even =
      _mm_mulhi_epu16(_mm_add_epi16(_mm_mullo_epi16(_mm_and_si128(b, _mm_set1_epi16(0xFF)), t), half), k257);
  const __m128i odd = _mm_mulhi_epu16(_mm_add_epi16(_mm_mullo_epi16(_mm_srli_epi16(b, 8), t), half), k257);
  return _mm_adds_epu8(f, _mm_or_si128(even, _mm_slli_epi16(odd, 8)));
}

template <bool kFront>
void blend8Sse2(std::uint8_t* __restrict dst, const std::uint8_t* __restrict in, std::size_t n) {
  std::size_t i = 0;
  for (; i + kBlock <= n; i += kBlock) {
    auto* d = reinterpret_cast<__m128i*>(dst + 4 * i);
    const auto* s = reinterpret_cast<const __m128i*>(in + 4 * i);
    const __m128i s0 = _mm_loadu_si128(s), s1 = _mm_loadu_si128(s + 1), s2 = _mm_loadu_si128(s + 2),
                  s3 = _mm_loadu_si128(s + 3);
    const __m128i any = _mm_or_si128(_mm_or_si128(s0, s1), _mm_or_si128(s2, s3));
    if (_mm_movemask_epi8(_mm_cmpeq_epi8(any, _mm_setzero_si128())) == 0xFFFF) continue;
    // Unrolled by hand: -O2 would keep an array of the four in memory.
    const auto blend = [d](int k, __m128i v) {
      const __m128i old = _mm_loadu_si128(d + k);
      _mm_storeu_si128(d + k, kFront ? over4(v, old) : over4(old, v));
    };
    blend(0, s0);
    blend(1, s1);
    blend(2, s2);
    blend(3, s3);
  }
  blend8Scalar<kFront>(dst + 4 * i, in + 4 * i, n - i);
}

// over4 on 8 pixels, t placed by one byte shuffle; the CPU is asked at run
// time (blend8).
[[gnu::target("avx2")]] inline __m256i over8(__m256i f, __m256i b) {
  const __m256i alphaBytes = _mm256_setr_epi8(3, -1, 3, -1, 7, -1, 7, -1, 11, -1, 11, -1, 15, -1, 15, -1,  // -1: zero
                                              3, -1, 3, -1, 7, -1, 7, -1, 11, -1, 11, -1, 15, -1, 15, -1);
  const __m256i t = _mm256_shuffle_epi8(_mm256_xor_si256(f, _mm256_set1_epi8(-1)), alphaBytes);
  const __m256i half = _mm256_set1_epi16(128), k257 = _mm256_set1_epi16(257);
  const __m256i even = _mm256_mulhi_epu16(
      _mm256_add_epi16(_mm256_mullo_epi16(_mm256_and_si256(b, _mm256_set1_epi16(0xFF)), t), half), k257);
  const __m256i odd =
      _mm256_mulhi_epu16(_mm256_add_epi16(_mm256_mullo_epi16(_mm256_srli_epi16(b, 8), t), half), k257);
  return _mm256_adds_epu8(f, _mm256_or_si256(even, _mm256_slli_epi16(odd, 8)));
}

template <bool kFront>
[[gnu::target("avx2")]] void blend8Avx2(std::uint8_t* __restrict dst, const std::uint8_t* __restrict in,
                                        std::size_t n) {
  std::size_t i = 0;
  for (; i + kBlock <= n; i += kBlock) {
    auto* d = reinterpret_cast<__m256i*>(dst + 4 * i);
    const auto* s = reinterpret_cast<const __m256i*>(in + 4 * i);
    const __m256i s0 = _mm256_loadu_si256(s), s1 = _mm256_loadu_si256(s + 1);
    const __m256i any = _mm256_or_si256(s0, s1);
    if (_mm256_testz_si256(any, any)) continue;
    const __m256i d0 = _mm256_loadu_si256(d), d1 = _mm256_loadu_si256(d + 1);
    _mm256_storeu_si256(d, kFront ? over8(s0, d0) : over8(d0, s0));
    _mm256_storeu_si256(d + 1, kFront ? over8(s1, d1) : over8(d1, s1));
  }
  blend8Scalar<kFront>(dst + 4 * i, in + 4 * i, n - i);
}
#endif

std::atomic<bool> baselineKernels{false};

bool hasAvx2() {
#if defined(__x86_64__)
  static const bool avx2 = (__builtin_cpu_init(), __builtin_cpu_supports("avx2"));
  return avx2;
#else
  return false;
#endif
}

template <bool kFront>
void blend8(std::uint8_t* dst, const std::uint8_t* in, std::size_t n) {
#if defined(__x86_64__)
  if (hasAvx2() && !baselineKernels.load(std::memory_order_relaxed)) return blend8Avx2<kFront>(dst, in, n);
  blend8Sse2<kFront>(dst, in, n);
#else
  blend8Scalar<kFront>(dst, in, n);
#endif
}

void front8(std::uint8_t* dst, const std::uint8_t* front, std::size_t n) { blend8<true>(dst, front, n); }
void behind8(std::uint8_t* dst, const std::uint8_t* back, std::size_t n) { blend8<false>(dst, back, n); }

// A pixel is one 4-float vector; GCC vectorises these at -O2 as they stand.
void frontF(float* __restrict dst, const float* __restrict front, std::size_t n) {
  for (std::size_t i = 0; i < 4 * n; i += 4) {
    const float t = 1.0f - front[i + 3];
    for (std::size_t c = 0; c < 4; ++c) dst[i + c] = front[i + c] + dst[i + c] * t;
  }
}

void behindF(float* __restrict dst, const float* __restrict back, std::size_t n) {
  for (std::size_t i = 0; i < 4 * n; i += 4) {
    const float t = 1.0f - dst[i + 3];
    for (std::size_t c = 0; c < 4; ++c) dst[i + c] = dst[i + c] + back[i + c] * t;
  }
}

// Thesis eq. 4.4 on straight colours, giving a straight result again (divided
// by the new alpha) so that the next step can apply it once more.
inline void straight(const float* f, const float* b, float* out) {
  const float af = f[3];
  const float wb = b[3] * (1.0f - af);
  const float a = af + wb;
  for (int c = 0; c < 3; ++c) out[c] = a > 0.0f ? (af * f[c] + wb * b[c]) / a : 0.0f;
  out[3] = a;
}

void straightF(float* dst, const float* other, std::size_t n, bool otherInFront) {
  for (std::size_t i = 0; i < 4 * n; i += 4) {
    float out[4];
    if (otherInFront)
      straight(other + i, dst + i, out);
    else
      straight(dst + i, other + i, out);
    std::memcpy(dst + i, out, sizeof out);
  }
}

void straight8(std::uint8_t* dst, const std::uint8_t* other, std::size_t n, bool otherInFront) {
  for (std::size_t i = 0; i < 4 * n; i += 4) {
    float d[4], o[4], out[4];
    for (int c = 0; c < 4; ++c) {
      d[c] = float(dst[i + c]) / 255.0f;
      o[c] = float(other[i + c]) / 255.0f;
    }
    if (otherInFront)
      straight(o, d, out);
    else
      straight(d, o, out);
    for (int c = 0; c < 4; ++c) dst[i + c] = std::uint8_t(std::lround(std::clamp(out[c], 0.0f, 1.0f) * 255.0f));
  }
}

}  // namespace

std::string_view OverKernelIsa() {
#if defined(__x86_64__)
  return hasAvx2() && !baselineKernels.load(std::memory_order_relaxed) ? "avx2" : "sse2";
#else
  return "scalar";
#endif
}
bool UseBaselineOverKernels(bool on) { return baselineKernels.exchange(on); }

void OverFront(std::uint8_t* dst, const std::uint8_t* front, std::size_t pixels) { front8(dst, front, pixels); }
void OverBehind(std::uint8_t* dst, const std::uint8_t* back, std::size_t pixels) { behind8(dst, back, pixels); }
void OverFront(float* dst, const float* front, std::size_t pixels) { frontF(dst, front, pixels); }
void OverBehind(float* dst, const float* back, std::size_t pixels) { behindF(dst, back, pixels); }
void OverFrontStraight(std::uint8_t* dst, const std::uint8_t* front, std::size_t pixels) {
  straight8(dst, front, pixels, true);
}
void OverBehindStraight(std::uint8_t* dst, const std::uint8_t* back, std::size_t pixels) {
  straight8(dst, back, pixels, false);
}
void OverFrontStraight(float* dst, const float* front, std::size_t pixels) { straightF(dst, front, pixels, true); }
void OverBehindStraight(float* dst, const float* back, std::size_t pixels) { straightF(dst, back, pixels, false); }

}  // namespace aura
