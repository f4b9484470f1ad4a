// The `over` kernels on spans of RGBA pixels: premultiplied (thesis eq.
// 4.1) and straight (eq. 4.4), RGBA8 and float, the premultiplied RGBA8 ones
// in SSE2 and AVX2, chosen at run time. docs/compositing/common.md has the
// rounding rules, their error bounds and the vectorisation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace aura {

// Each works on `pixels` RGBA pixels, contiguous; the two pointers must not
// overlap. "Front" composites an image in front of dst (dst = front over dst);
// "Behind" composites one behind dst (dst = dst over back).
//
// Premultiplied, RGBA8: out = min(255, f + MulDiv255(b, 255 - f.alpha)) per
// channel: exact integer arithmetic, each result within 0.5/255 of the real
// value, the same for every split of the span and every instruction set
// (SSE2 on x86-64, AVX2 where the CPU has it, chosen at run time).
void OverFront(std::uint8_t* dst, const std::uint8_t* front, std::size_t pixels);
void OverBehind(std::uint8_t* dst, const std::uint8_t* back, std::size_t pixels);
// The instruction set those two use now: "avx2", "sse2" or "scalar" (not x86-64).
std::string_view OverKernelIsa();
// true: the baseline ("sse2") even where AVX2 is there, so tests and
// benchmarks can check both on one machine. Returns the previous setting.
bool UseBaselineOverKernels(bool on);
// Premultiplied, float: out = f + b * (1 - f.alpha), in this order of
// operations (no contraction), so results are bitwise reproducible.
void OverFront(float* dst, const float* front, std::size_t pixels);
void OverBehind(float* dst, const float* back, std::size_t pixels);
// Straight (non-premultiplied) alpha, thesis eq. 4.4: alpha = af + ab(1-af),
// colour = (af cf + ab cb (1-af)) / alpha (0 where alpha is 0). Computed in
// float; RGBA8 results are rounded to nearest. Not vectorised (a divide per
// pixel): the premultiplied path is the fast one, as the thesis argues.
void OverFrontStraight(std::uint8_t* dst, const std::uint8_t* front, std::size_t pixels);
void OverBehindStraight(std::uint8_t* dst, const std::uint8_t* back, std::size_t pixels);
void OverFrontStraight(float* dst, const float* front, std::size_t pixels);
void OverBehindStraight(float* dst, const float* back, std::size_t pixels);

// round(a * b / 255) for a, b in [0, 255], exactly (ties cannot occur).
inline std::uint8_t MulDiv255(unsigned a, unsigned b) {
  const unsigned x = a * b + 128u;
  return std::uint8_t((x + (x >> 8)) >> 8);
}

}  // namespace aura
