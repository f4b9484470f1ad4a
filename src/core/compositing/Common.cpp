#include "core/compositing/Common.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "aura/Error.h"
#include "core/perf/PerformanceMonitor.h"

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

std::uint8_t* u8(std::byte* p) { return reinterpret_cast<std::uint8_t*>(p); }
const std::uint8_t* u8(const std::byte* p) { return reinterpret_cast<const std::uint8_t*>(p); }
float* f32(std::byte* p) { return reinterpret_cast<float*>(p); }
const float* f32(const std::byte* p) { return reinterpret_cast<const float*>(p); }

using RowKernel = void (*)(std::byte* dst, const std::byte* incoming, std::size_t pixels);

RowKernel rowKernel(Image::Format format, AlphaMode mode, Side side) {
  const bool front = side == Side::Front;
  if (format == Image::Format::RGBA8) {
    if (mode == AlphaMode::Straight) {
      if (front) return [](std::byte* d, const std::byte* s, std::size_t n) { straight8(u8(d), u8(s), n, true); };
      return [](std::byte* d, const std::byte* s, std::size_t n) { straight8(u8(d), u8(s), n, false); };
    }
    if (front) return [](std::byte* d, const std::byte* s, std::size_t n) { front8(u8(d), u8(s), n); };
    return [](std::byte* d, const std::byte* s, std::size_t n) { behind8(u8(d), u8(s), n); };
  }
  if (mode == AlphaMode::Straight) {
    if (front) return [](std::byte* d, const std::byte* s, std::size_t n) { straightF(f32(d), f32(s), n, true); };
    return [](std::byte* d, const std::byte* s, std::size_t n) { straightF(f32(d), f32(s), n, false); };
  }
  if (front) return [](std::byte* d, const std::byte* s, std::size_t n) { frontF(f32(d), f32(s), n); };
  return [](std::byte* d, const std::byte* s, std::size_t n) { behindF(f32(d), f32(s), n); };
}

std::string sizeText(unsigned w, unsigned h) { return std::to_string(w) + "x" + std::to_string(h); }

const char* formatName(Image::Format format) { return format == Image::Format::RGBA8 ? "RGBA8" : "RGBA32F"; }

// Bit 7 of a tile's format byte: a depth plane follows the pixels.
constexpr std::uint8_t kTileDepthFlag = 0x80;

void checkInside(const Image& image, const Region& region, const char* function) {
  AURA_ASSERT(Contains(FullRegion(image), region), std::string(function) + ": region " + region.ToString() +
                                                       " is outside the " +
                                                       sizeText(image.Width(), image.Height()) + " image");
}

// Appends `region`'s rows, packed (one block copy for whole rows).
void appendRows(std::vector<std::byte>& bytes, const Image& image, const Region& region) {
  if (region.Empty()) return;
  const std::size_t bpp = image.BytesPerPixel();
  if (region.x == 0 && region.w == image.Width()) {
    const std::byte* p = image.Data() + std::size_t(region.y) * image.Width() * bpp;
    bytes.insert(bytes.end(), p, p + region.Pixels() * bpp);
    return;
  }
  for (unsigned r = 0; r < region.h; ++r) {
    const std::byte* p = image.Data() + (std::size_t(region.y + r) * image.Width() + region.x) * bpp;
    bytes.insert(bytes.end(), p, p + std::size_t(region.w) * bpp);
  }
}

}  // namespace

std::string Region::ToString() const {
  return sizeText(w, h) + "+" + std::to_string(x) + "+" + std::to_string(y);
}

Region FullRegion(const Image& image) { return Region{0, 0, image.Width(), image.Height()}; }

bool Contains(const Region& outer, const Region& inner) {
  // 64-bit sums: x + w must not wrap around for a hostile region.
  return inner.x >= outer.x && inner.y >= outer.y &&
         std::uint64_t(inner.x) + inner.w <= std::uint64_t(outer.x) + outer.w &&
         std::uint64_t(inner.y) + inner.h <= std::uint64_t(outer.y) + outer.h;
}

std::size_t BytesPerPixel(Image::Format format) { return format == Image::Format::RGBA8 ? 4 : 16; }

std::size_t RegionBytes(const Region& region, Image::Format format) {
  return region.Pixels() * BytesPerPixel(format);
}

Region StripRegion(unsigned k, unsigned n, unsigned width, unsigned height) {
  AURA_ASSERT(k < n, "aura::StripRegion(): strip " + std::to_string(k) + " of " + std::to_string(n));
  const auto row = [&](unsigned i) { return unsigned(std::uint64_t(i) * height / n); };
  return Region{0, row(k), width, row(k + 1) - row(k)};
}

std::vector<std::byte> PackRegion(const Image& image, const Region& region, std::size_t spareCapacity) {
  checkInside(image, region, "aura::PackRegion()");
  std::vector<std::byte> bytes;
  bytes.reserve(RegionBytes(region, image.GetFormat()) + spareCapacity);
  appendRows(bytes, image, region);
  return bytes;
}

void UnpackRegion(std::span<const std::byte> bytes, const Region& region, Image& image) {
  checkInside(image, region, "aura::UnpackRegion()");
  const std::size_t expected = RegionBytes(region, image.GetFormat());
  AURA_ASSERT(bytes.size() == expected, "aura::UnpackRegion(): " + std::to_string(bytes.size()) +
                                            " bytes for region " + region.ToString() + ", expected " +
                                            std::to_string(expected));
  const std::size_t bpp = image.BytesPerPixel();
  const std::size_t rowBytes = std::size_t(region.w) * bpp;
  for (unsigned r = 0; r < region.h; ++r)
    std::memcpy(image.Data() + (std::size_t(region.y + r) * image.Width() + region.x) * bpp,
                bytes.data() + r * rowBytes, rowBytes);
}

Image CopyRegion(const Image& image, const Region& region) {
  checkInside(image, region, "aura::CopyRegion()");
  Image out(image.GetFormat(), region.w, region.h);
  const std::size_t bpp = image.BytesPerPixel();
  const std::size_t rowBytes = std::size_t(region.w) * bpp;
  for (unsigned r = 0; r < region.h; ++r)
    std::memcpy(out.Data() + r * rowBytes,
                image.Data() + (std::size_t(region.y + r) * image.Width() + region.x) * bpp, rowBytes);
  return out;
}

void PasteRegion(const Image& pixels, const Region& region, Image& image) {
  AURA_ASSERT(pixels.Width() == region.w && pixels.Height() == region.h && pixels.GetFormat() == image.GetFormat(),
              "aura::PasteRegion(): a " + sizeText(pixels.Width(), pixels.Height()) + " " +
                  formatName(pixels.GetFormat()) + " image for region " + region.ToString() + " of an " +
                  formatName(image.GetFormat()) + " image");
  UnpackRegion(std::span(pixels.Data(), pixels.ByteSize()), region, image);
}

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

void Compositor::Over(Image& image, const Region& region, std::span<const std::byte> incoming, Side side) const {
  checkInside(image, region, "aura::Compositor::Over()");
  const std::size_t expected = RegionBytes(region, image.GetFormat());
  AURA_ASSERT(incoming.size() == expected, "aura::Compositor::Over(): " + std::to_string(incoming.size()) +
                                               " bytes for region " + region.ToString() + ", expected " +
                                               std::to_string(expected));
  if (region.Empty()) return;
  const PerfScope scope(monitor_, "compose");
  doOver(image, region, incoming.data(), side);
}

void CpuCompositor::doOver(Image& image, const Region& region, const std::byte* incoming, Side side) const {
  const RowKernel kernel = rowKernel(image.GetFormat(), mode_, side);
  const std::size_t bpp = image.BytesPerPixel();
  const bool wholeRows = region.x == 0 && region.w == image.Width();
  const unsigned rows = wholeRows ? 1 : region.h;
  const std::size_t rowPixels = wholeRows ? region.Pixels() : region.w;
  for (unsigned r = 0; r < rows; ++r)
    kernel(image.Data() + (std::size_t(region.y + r) * image.Width() + region.x) * bpp,
           incoming + r * rowPixels * bpp, rowPixels);
}

Image AssembleFinalImage(unsigned width, unsigned height, Image::Format format, std::span<const Tile> tiles,
                         const Compositor& compositor) {
  Image out(format, width, height);
  const Region frame = FullRegion(out);
  std::vector<std::size_t> layered;
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const Tile& t = tiles[i];
    const std::string which = "tile " + std::to_string(i) + ": ";
    if (t.pixels.GetFormat() != format)
      throw DecodeError(which + "format " + formatName(t.pixels.GetFormat()) + ", the frame is " + formatName(format));
    if (t.pixels.Width() != t.region.w || t.pixels.Height() != t.region.h)
      throw DecodeError(which + sizeText(t.pixels.Width(), t.pixels.Height()) + " pixels for region " +
                        t.region.ToString());
    if (!Contains(frame, t.region))
      throw DecodeError(which + "region " + t.region.ToString() + " is outside the " + sizeText(width, height) +
                        " image");
    if (t.layer < Tile::kFinalLayer)
      throw DecodeError(which + "layer " + std::to_string(t.layer) + " (expected -1 or a position >= 0)");
    if (t.layer == Tile::kFinalLayer)
      PasteRegion(t.pixels, t.region, out);
    else
      layered.push_back(i);
  }
  std::stable_sort(layered.begin(), layered.end(),
                   [&](std::size_t a, std::size_t b) { return tiles[a].layer < tiles[b].layer; });
  for (const std::size_t i : layered)
    compositor.Over(out, tiles[i].region, std::span(tiles[i].pixels.Data(), tiles[i].pixels.ByteSize()),
                    Side::Front);
  return out;
}

void WriteTile(ByteWriter& w, const Tile& tile) {
  w.Put(std::int32_t(tile.layer));
  w.Put(std::uint32_t(tile.region.x));
  w.Put(std::uint32_t(tile.region.y));
  w.Put(std::uint32_t(tile.region.w));
  w.Put(std::uint32_t(tile.region.h));
  const bool depth = !tile.depth.empty();
  AURA_ASSERT(!depth || tile.depth.size() == tile.region.Pixels(),
              "aura::WriteTile(): " + std::to_string(tile.depth.size()) + " depths for region " +
                  tile.region.ToString());
  w.Put(std::uint8_t(std::uint8_t(tile.pixels.GetFormat()) | (depth ? kTileDepthFlag : 0)));
  w.PutBytes(std::span(tile.pixels.Data(), tile.pixels.ByteSize()));
  if (depth) w.PutArray(tile.depth.data(), tile.depth.size());
}

Tile ReadTile(ByteReader& r) {
  Tile tile;
  tile.layer = r.Get<std::int32_t>("layer");
  tile.region.x = r.Get<std::uint32_t>("x");
  tile.region.y = r.Get<std::uint32_t>("y");
  tile.region.w = r.Get<std::uint32_t>("w");
  tile.region.h = r.Get<std::uint32_t>("h");
  const auto byte = r.Get<std::uint8_t>("format");
  const bool depth = (byte & kTileDepthFlag) != 0;
  const auto format = std::uint8_t(byte & ~kTileDepthFlag);
  if (format > std::uint8_t(Image::Format::RGBA32F)) r.Fail("format: unknown value " + std::to_string(byte));
  const auto f = Image::Format(format);
  // Checked before allocating, so a hostile size cannot make us allocate.
  const std::size_t bpp = BytesPerPixel(f) + (depth ? sizeof(float) : 0);
  if (tile.region.Pixels() > r.Remaining() / bpp)
    r.Fail("pixels: " + sizeText(tile.region.w, tile.region.h) + " " + formatName(f) + (depth ? "+depth" : "") +
           " pixels need more than the " + std::to_string(r.Remaining()) + " bytes left");
  tile.pixels = Image(f, tile.region.w, tile.region.h);
  const auto bytes = r.GetBytes(tile.pixels.ByteSize(), "pixels");
  if (!bytes.empty()) std::memcpy(tile.pixels.Data(), bytes.data(), bytes.size());
  if (depth) {
    tile.depth.resize(tile.region.Pixels());
    r.GetArray(tile.depth.data(), tile.depth.size(), "depth");
    for (std::size_t i = 0; i < tile.depth.size(); ++i)
      // Negated so that NaN fails too.
      if (!(tile.depth[i] >= 0.0f && tile.depth[i] <= 1.0f))
        r.Fail("depth: pixel " + std::to_string(i) + " is " + std::to_string(tile.depth[i]) +
               " (expected a window depth in [0, 1])");
  }
  return tile;
}

// --- sparse images -----------------------------------------------------------

namespace {

// The alpha tests of the two formats, for one pixel and for four at once
// (one branch per four pixels where runs are long). RGBA8 tests a pixel as
// one 32-bit word against a mask of its alpha byte, built from the bytes so
// that it does not depend on the host's byte order. Float alpha is tested
// by its bits without the sign, the same as alpha != 0.0f.
struct Alpha8 {
  static constexpr std::size_t kBytes = 4;
  static constexpr std::uint32_t kMask = std::bit_cast<std::uint32_t>(std::array<std::uint8_t, 4>{0, 0, 0, 0xFF});
  static std::uint32_t alpha(const std::byte* p, std::size_t i) {
    std::uint32_t v;
    std::memcpy(&v, p + 4 * i, sizeof v);
    return v & kMask;
  }
  static bool active(const std::byte* p) { return alpha(p, 0) != 0; }
  static bool anyOf4(const std::byte* p) { return (alpha(p, 0) | alpha(p, 1) | alpha(p, 2) | alpha(p, 3)) != 0; }
  static bool allOf4(const std::byte* p) {
    return (alpha(p, 0) != 0) & (alpha(p, 1) != 0) & (alpha(p, 2) != 0) & (alpha(p, 3) != 0);
  }
};

struct AlphaF {
  static constexpr std::size_t kBytes = 16;
  static std::uint32_t alpha(const std::byte* p, std::size_t i) {
    std::uint32_t v;
    std::memcpy(&v, p + 16 * i + 12, sizeof v);
    return v & 0x7FFFFFFFu;
  }
  static bool active(const std::byte* p) { return alpha(p, 0) != 0; }
  static bool anyOf4(const std::byte* p) { return (alpha(p, 0) | alpha(p, 1) | alpha(p, 2) | alpha(p, 3)) != 0; }
  static bool allOf4(const std::byte* p) {
    return (alpha(p, 0) != 0) & (alpha(p, 1) != 0) & (alpha(p, 2) != 0) & (alpha(p, 3) != 0);
  }
};

// The first x in [from, to) whose pixel is active (Active) or transparent
// (!Active), or `to`.
template <class Px, bool Active>
unsigned skipWhile(const std::byte* row, unsigned from, unsigned to) {
  const auto at = [row](unsigned x) { return row + std::size_t(x) * Px::kBytes; };
  if constexpr (Active)
    while (from + 4 <= to && Px::allOf4(at(from))) from += 4;
  else
    while (from + 4 <= to && !Px::anyOf4(at(from))) from += 4;
  while (from < to && Px::active(at(from)) == Active) ++from;
  return from;
}

// The last active x in (after, to), or `after`.
template <class Px>
unsigned lastActive(const std::byte* row, unsigned after, unsigned to) {
  const auto at = [row](unsigned x) { return row + std::size_t(x) * Px::kBytes; };
  while (to >= after + 5 && !Px::anyOf4(at(to - 4))) to -= 4;
  for (; to > after + 1; --to)
    if (Px::active(at(to - 1))) return to - 1;
  return after;
}

constexpr std::uint8_t kDenseMode = 0, kRectMode = 1, kRleMode = 2;

const std::byte* rowOf(const Image& image, const Region& region, unsigned r, std::size_t bpp) {
  return image.Data() + (std::size_t(region.y + r) * image.Width() + region.x) * bpp;
}

template <class Px>
Region activeBounds(const Image& image, const Region& region) {
  const unsigned w = region.w, h = region.h;
  const auto row = [&](unsigned r) { return rowOf(image, region, r, Px::kBytes); };
  const auto firstIn = [](const std::byte* p, unsigned from, unsigned to) { return skipWhile<Px, false>(p, from, to); };
  const auto lastAfter = [w](const std::byte* p, unsigned after) { return lastActive<Px>(p, after, w); };
  unsigned y0 = 0, x0 = w;
  while (y0 < h && (x0 = firstIn(row(y0), 0, w)) == w) ++y0;
  if (y0 == h) return Region{region.x, region.y, 0, 0};
  unsigned x1 = lastAfter(row(y0), x0);
  unsigned y1 = h - 1;
  for (; y1 > y0; --y1) {
    const unsigned f = firstIn(row(y1), 0, w);
    if (f == w) continue;
    x0 = std::min(x0, f);
    x1 = lastAfter(row(y1), std::max(f, x1));
    break;
  }
  // Rows in between can only widen the bounds: look at their margins.
  for (unsigned y = y0 + 1; y < y1; ++y) {
    const std::byte* p = row(y);
    x0 = firstIn(p, 0, x0);
    x1 = lastAfter(p, x1);
  }
  return Region{region.x + x0, region.y + y0, x1 - x0 + 1, y1 - y0 + 1};
}

void putCounts(std::byte* at, std::uint32_t a, std::uint32_t b) {
  const std::uint32_t counts[2] = {a, b};
  std::memcpy(at, counts, sizeof counts);
}

// Appends `region`'s runs to `out` in one pass; false as soon as `out` would
// grow past `limit` bytes (the dense form is smaller then).
template <class Px>
bool appendRuns(std::vector<std::byte>& out, const Image& image, const Region& region, std::size_t limit) {
  constexpr std::size_t bpp = Px::kBytes;
  constexpr std::size_t kClosed = ~std::size_t(0);
  const unsigned w = region.w;
  std::uint32_t transparent = 0, active = 0;
  std::size_t open = kClosed;  // where the open run's counts go
  for (unsigned r = 0; r < region.h; ++r) {
    const std::byte* p = rowOf(image, region, r, bpp);
    unsigned x = 0;
    while (x < w) {
      if (open == kClosed) {
        const unsigned start = x;
        x = skipWhile<Px, false>(p, x, w);
        transparent += x - start;
        if (x == w) break;
        if (out.size() + kSparseRunBytes > limit) return false;
        open = out.size();
        out.resize(open + kSparseRunBytes);
        active = 0;
      }
      const unsigned start = x;
      x = skipWhile<Px, true>(p, x, w);
      if (out.size() + (x - start) * bpp > limit) return false;
      out.insert(out.end(), p + start * bpp, p + x * bpp);
      active += x - start;
      if (x < w) {  // the run ends inside the row; one spanning rows stays open
        putCounts(out.data() + open, transparent, active);
        open = kClosed;
        transparent = 0;
      }
    }
  }
  if (open != kClosed) putCounts(out.data() + open, transparent, active);
  return true;
}

// A checked encoding: `body` is mode 0's or 1's packed rows of `bounds`
// (mode 0: the region), or mode 2's runs, whose active pixels lie in `bounds`.
struct Encoded {
  std::uint8_t mode;
  Region bounds;
  std::span<const std::byte> body;
};

[[noreturn]] void badEncoding(const Region& region, Image::Format format, const std::string& why) {
  throw DecodeError("sparse region " + region.ToString() + " (" + formatName(format) + "): " + why);
}

Encoded parseEncoded(std::span<const std::byte> bytes, const Region& region, Image::Format format) {
  const auto fail = [&](const std::string& why) { badEncoding(region, format, why); };
  const std::size_t bpp = BytesPerPixel(format);
  if (bytes.size() < kSparseHeaderBytes)
    fail(std::to_string(bytes.size()) + " bytes, shorter than the " + std::to_string(kSparseHeaderBytes) +
         "-byte header");
  const auto mode = std::uint8_t(bytes[0]);
  if (bytes[1] != std::byte{0} || bytes[2] != std::byte{0} || bytes[3] != std::byte{0})
    fail("header bytes 1-3 are not zero");
  const std::span<const std::byte> body = bytes.subspan(kSparseHeaderBytes);
  switch (mode) {
    case kDenseMode:
      if (body.size() != region.Pixels() * bpp)
        fail("dense: " + std::to_string(body.size()) + " pixel bytes, expected " +
             std::to_string(region.Pixels() * bpp));
      return Encoded{mode, region, body};
    case kRectMode: {
      if (body.size() < kSparseRectBytes)
        fail("rect: " + std::to_string(body.size()) + " bytes after the header, expected at least " +
             std::to_string(kSparseRectBytes));
      std::uint32_t v[4];
      std::memcpy(v, body.data(), sizeof v);
      const Region rect{v[0], v[1], v[2], v[3]};
      if (!Contains(Region{0, 0, region.w, region.h}, rect)) fail("rect " + rect.ToString() + " is outside the region");
      const std::span<const std::byte> pixels = body.subspan(kSparseRectBytes);
      if (pixels.size() != rect.Pixels() * bpp)
        fail("rect " + rect.ToString() + ": " + std::to_string(pixels.size()) + " pixel bytes, expected " +
             std::to_string(rect.Pixels() * bpp));
      return Encoded{mode, Region{region.x + rect.x, region.y + rect.y, rect.w, rect.h}, pixels};
    }
    case kRleMode: {
      Region bounds{region.x, region.y, 0, 0};
      std::uint64_t covered = 0;
      std::size_t pos = 0;
      for (std::size_t run = 0; pos < body.size(); ++run) {
        const auto which = [run] { return "rle: run " + std::to_string(run) + ": "; };
        if (body.size() - pos < kSparseRunBytes)
          fail(which() + std::to_string(body.size() - pos) + " bytes left, a run's counts take " +
               std::to_string(kSparseRunBytes));
        std::uint32_t counts[2];
        std::memcpy(counts, body.data() + pos, sizeof counts);
        pos += kSparseRunBytes;
        const std::uint64_t first = covered + counts[0], end = first + counts[1];
        if (end > region.Pixels())
          fail(which() + "reaches pixel " + std::to_string(end) + ", the region has " +
               std::to_string(region.Pixels()));
        if (body.size() - pos < std::size_t(counts[1]) * bpp)
          fail(which() + std::to_string(counts[1]) + " active pixels need " +
               std::to_string(std::size_t(counts[1]) * bpp) + " bytes, " + std::to_string(body.size() - pos) + " left");
        pos += std::size_t(counts[1]) * bpp;
        if (counts[1] > 0) {
          const auto r0 = unsigned(first / region.w), r1 = unsigned((end - 1) / region.w);
          const Region rows = r0 == r1 ? Region{region.x + unsigned(first % region.w), region.y + r0, counts[1], 1}
                                       : Region{region.x, region.y + r0, region.w, r1 - r0 + 1};
          bounds = BoundingUnion(bounds, rows);
        }
        covered = end;
      }
      return Encoded{mode, bounds, body};
    }
    default:
      fail("mode " + std::to_string(mode) + " (expected 0 dense, 1 rect or 2 rle)");
  }
  return {};
}

// Calls fn(piece, pixels) for each row piece of each active run of a checked
// mode-2 body: the runs cut at the region's row ends.
template <class Fn>
void forEachRunPiece(std::span<const std::byte> body, const Region& region, std::size_t bpp, Fn&& fn) {
  std::uint64_t at = 0;
  for (std::size_t pos = 0; pos < body.size();) {
    std::uint32_t counts[2];
    std::memcpy(counts, body.data() + pos, sizeof counts);
    pos += kSparseRunBytes;
    at += counts[0];
    const std::byte* p = body.data() + pos;
    pos += std::size_t(counts[1]) * bpp;
    for (std::uint32_t left = counts[1]; left > 0;) {
      const auto col = unsigned(at % region.w);
      const unsigned n = std::min(left, region.w - col);
      fn(Region{region.x + col, region.y + unsigned(at / region.w), n, 1}, p);
      p += std::size_t(n) * bpp;
      at += n;
      left -= n;
    }
  }
}

}  // namespace

Region BoundingUnion(const Region& a, const Region& b) {
  if (a.Empty()) return b;
  if (b.Empty()) return a;
  const unsigned x = std::min(a.x, b.x), y = std::min(a.y, b.y);
  return Region{x, y, std::max(a.x + a.w, b.x + b.w) - x, std::max(a.y + a.h, b.y + b.h) - y};
}

bool Overlaps(const Region& a, const Region& b) {
  return std::uint64_t(a.x) < std::uint64_t(b.x) + b.w && std::uint64_t(b.x) < std::uint64_t(a.x) + a.w &&
         std::uint64_t(a.y) < std::uint64_t(b.y) + b.h && std::uint64_t(b.y) < std::uint64_t(a.y) + a.h;
}

Region ActiveBounds(const Image& image, const Region& region) {
  checkInside(image, region, "aura::ActiveBounds()");
  return image.GetFormat() == Image::Format::RGBA8 ? activeBounds<Alpha8>(image, region)
                                                   : activeBounds<AlphaF>(image, region);
}

std::vector<std::byte> EncodeRegion(const Image& image, const Region& region, Sparse sparse,
                                    std::size_t spareCapacity) {
  checkInside(image, region, "aura::EncodeRegion()");
  AURA_ASSERT(region.Pixels() <= 0xFFFFFFFFu,
              "aura::EncodeRegion(): region " + region.ToString() + " has more pixels than a run count holds");
  const std::size_t bpp = image.BytesPerPixel();
  const std::size_t dense = kSparseHeaderBytes + region.Pixels() * bpp;
  std::vector<std::byte> out;
  out.reserve(dense + spareCapacity);
  const auto header = [&](std::uint8_t mode) {
    out.assign(kSparseHeaderBytes, std::byte{0});
    out[0] = std::byte{mode};
  };
  if (sparse == Sparse::Rect) {
    const Region b = ActiveBounds(image, region);
    if (kSparseHeaderBytes + kSparseRectBytes + b.Pixels() * bpp <= dense) {
      header(kRectMode);
      out.resize(kSparseHeaderBytes + kSparseRectBytes);
      const std::uint32_t rect[4] = {b.x - region.x, b.y - region.y, b.w, b.h};
      std::memcpy(out.data() + kSparseHeaderBytes, rect, sizeof rect);
      appendRows(out, image, b);
      return out;
    }
  } else if (sparse == Sparse::Rle) {
    header(kRleMode);
    const bool smaller = image.GetFormat() == Image::Format::RGBA8 ? appendRuns<Alpha8>(out, image, region, dense)
                                                                   : appendRuns<AlphaF>(out, image, region, dense);
    if (smaller) return out;
  }
  header(kDenseMode);
  appendRows(out, image, region);
  return out;
}

Region PasteEncoded(std::span<const std::byte> encoded, const Region& region, Image& image) {
  checkInside(image, region, "aura::PasteEncoded()");
  const Encoded e = parseEncoded(encoded, region, image.GetFormat());
  const std::size_t bpp = image.BytesPerPixel();
  if (e.mode == kRleMode)
    forEachRunPiece(e.body, region, bpp, [&](const Region& piece, const std::byte* p) {
      std::memcpy(image.Data() + (std::size_t(piece.y) * image.Width() + piece.x) * bpp, p, piece.w * bpp);
    });
  else
    UnpackRegion(e.body, e.bounds, image);
  return e.bounds;
}

Region Compositor::OverEncoded(Image& image, const Region& region, std::span<const std::byte> encoded,
                               Side side) const {
  checkInside(image, region, "aura::Compositor::OverEncoded()");
  const Encoded e = parseEncoded(encoded, region, image.GetFormat());
  if (e.bounds.Empty()) return e.bounds;
  const PerfScope scope(monitor_, "compose");
  if (e.mode == kRleMode)
    doOverRuns(image, region, e.body, e.bounds, side);
  else
    doOver(image, e.bounds, e.body.data(), side);
  return e.bounds;
}

void Compositor::doOverRuns(Image& image, const Region& region, std::span<const std::byte> runs, const Region& bounds,
                            Side side) const {
  const std::size_t bpp = image.BytesPerPixel();
  std::vector<std::byte> block(bounds.Pixels() * bpp);
  forEachRunPiece(runs, region, bpp, [&](const Region& piece, const std::byte* p) {
    std::memcpy(block.data() + ((std::size_t(piece.y - bounds.y) * bounds.w) + (piece.x - bounds.x)) * bpp, p,
                piece.w * bpp);
  });
  doOver(image, bounds, block.data(), side);
}

void CpuCompositor::doOverRuns(Image& image, const Region& region, std::span<const std::byte> runs, const Region&,
                               Side side) const {
  const RowKernel kernel = rowKernel(image.GetFormat(), mode_, side);
  const std::size_t bpp = image.BytesPerPixel();
  forEachRunPiece(runs, region, bpp, [&](const Region& piece, const std::byte* p) {
    kernel(image.Data() + (std::size_t(piece.y) * image.Width() + piece.x) * bpp, p, piece.w);
  });
}

}  // namespace aura
