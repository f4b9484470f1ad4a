// The CPU `over` kernels of compositing/OverKernels.h and the sparse encodings,
// next to a plain memcpy of the same image in the same run: the bandwidth
// that bounds them. 512^2 and 1024^2 images (1 and 4 MiB in RGBA8, 4 and
// 16 MiB in RGBA32F: each buffer at least the 1 MiB L2 of the machine the
// README's numbers come from). bytes_per_second counts what the operation
// reads and writes by its definition, as if dense (bench/README.md):
// memcpy 2x the image, over 3x (incoming, dst, dst again), encode the image
// and the encoded bytes.
//   build/bench/aura-bench-compositing --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "core/compositing/CpuCompositor.h"
#include "core/compositing/OverKernels.h"
#include "core/compositing/Region.h"
#include "core/compositing/Sparse.h"

namespace {

using aura::Image;

constexpr unsigned kSizes[] = {512, 1024};
constexpr Image::Format kFormats[] = {Image::Format::RGBA8, Image::Format::RGBA32F};

std::string formatName(Image::Format f) { return f == Image::Format::RGBA8 ? "rgba8" : "rgba32f"; }

// The pixels of a partial image. Partial: modelled on rank 2 of 4 of the
// CT head (aura-bench-render's scene, ct-bone, orbit angle 0.7, 512^2),
// which has 39.8% active pixels in one blob, 58% of all pixels in 16-pixel
// blocks that are wholly transparent, about one transparent run a row, and
// active alphas that are 35% below 128, 55% in [224, 254] and 10% opaque:
// here an ellipse of 38% of the image, centred at (cx, cy), with alphas
// drawn from that distribution and colours uniform in [0, alpha]
// (premultiplied). Dense: every pixel active, alpha uniform in [1, 255], the
// kernels' compute-bound case.
enum class Mix { Partial, Dense };

Image makeImage(Image::Format format, unsigned size, Mix mix, double cx, double cy, unsigned seed) {
  std::mt19937 rng(seed);
  const auto uniform = [&](unsigned lo, unsigned hi) { return lo + unsigned(rng() % (hi - lo + 1)); };
  const double rx = 0.5 * 0.75, ry = 0.38 / (3.14159265358979 * rx);  // area 0.38
  Image image(format, size, size);
  for (unsigned y = 0; y < size; ++y)
    for (unsigned x = 0; x < size; ++x) {
      const double dx = ((x + 0.5) / size - cx) / rx, dy = ((y + 0.5) / size - cy) / ry;
      unsigned a = 0;
      if (mix == Mix::Dense)
        a = uniform(1, 255);
      else if (dx * dx + dy * dy < 1.0) {
        const unsigned kind = rng() % 100;
        a = kind < 35 ? uniform(1, 127) : kind < 90 ? uniform(224, 254) : 255;
      }
      const unsigned rgba[4] = {uniform(0, a), uniform(0, a), uniform(0, a), a};
      const std::size_t i = std::size_t(y) * size + x;
      for (int c = 0; c < 4; ++c) {
        if (format == Image::Format::RGBA8)
          reinterpret_cast<std::uint8_t*>(image.Data())[4 * i + c] = std::uint8_t(rgba[c]);
        else
          reinterpret_cast<float*>(image.Data())[4 * i + c] = float(rgba[c]) / 255.0f;
      }
    }
  return image;
}

// The incoming image and the one composited into: two partial images that
// overlap in part, as two ranks' bricks do.
struct Pair {
  Image incoming, own;
};

Pair makePair(Image::Format format, unsigned size, Mix mix) {
  return {makeImage(format, size, mix, 0.45, 0.5, 1), makeImage(format, size, mix, 0.55, 0.45, 2)};
}

void memcpyImage(benchmark::State& state, Image::Format format, unsigned size) {
  const Image src = makeImage(format, size, Mix::Dense, 0.5, 0.5, 1);
  Image dst(format, size, size);
  for (auto _ : state) {
    std::memcpy(dst.Data(), src.Data(), src.ByteSize());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * 2 * std::int64_t(src.ByteSize()));
}

// The kernels run in place on `own`, which is put back (untimed) before
// each iteration: composited into again and again, float colours decay
// into denormals where the incoming colour is 0, which costs twice the time.
enum class Kernel { PremultipliedFront, PremultipliedBehind, StraightFront, StraightBehind };

template <class T>
void runKernel(Kernel kernel, T* dst, const T* in, std::size_t pixels) {
  switch (kernel) {
    case Kernel::PremultipliedFront: return aura::OverFront(dst, in, pixels);
    case Kernel::PremultipliedBehind: return aura::OverBehind(dst, in, pixels);
    case Kernel::StraightFront: return aura::OverFrontStraight(dst, in, pixels);
    case Kernel::StraightBehind: return aura::OverBehindStraight(dst, in, pixels);
  }
}

void over(benchmark::State& state, Image::Format format, unsigned size, Kernel kernel, Mix mix, bool baseline) {
  Pair p = makePair(format, size, mix);
  const Image own = p.own;
  const bool previous = aura::UseBaselineOverKernels(baseline);
  const std::size_t pixels = std::size_t(size) * size;
  for (auto _ : state) {
    state.PauseTiming();
    std::memcpy(p.own.Data(), own.Data(), own.ByteSize());
    state.ResumeTiming();
    if (format == Image::Format::RGBA8)
      runKernel(kernel, reinterpret_cast<std::uint8_t*>(p.own.Data()),
                reinterpret_cast<const std::uint8_t*>(p.incoming.Data()), pixels);
    else
      runKernel(kernel, reinterpret_cast<float*>(p.own.Data()), reinterpret_cast<const float*>(p.incoming.Data()),
                pixels);
    benchmark::ClobberMemory();
  }
  if (format == Image::Format::RGBA8 &&
      (kernel == Kernel::PremultipliedFront || kernel == Kernel::PremultipliedBehind))
    state.SetLabel(std::string(aura::OverKernelIsa()));
  aura::UseBaselineOverKernels(previous);
  state.SetBytesProcessed(std::int64_t(state.iterations()) * 3 * std::int64_t(p.own.ByteSize()));
}

const char* sparseName(aura::Sparse s) {
  return s == aura::Sparse::Off ? "dense" : s == aura::Sparse::Rect ? "rect" : "rle";
}

// EncodeRegion of the whole partial image; encoded_bytes / the image's bytes
// is the fraction that would travel.
void encode(benchmark::State& state, Image::Format format, unsigned size, aura::Sparse sparse) {
  const Image image = makeImage(format, size, Mix::Partial, 0.45, 0.5, 1);
  std::size_t encoded = 0;
  for (auto _ : state) {
    const auto bytes = aura::EncodeRegion(image, aura::FullRegion(image), sparse);
    encoded = bytes.size();
    benchmark::DoNotOptimize(bytes.data());
  }
  state.counters["encoded_fraction"] = double(encoded) / double(image.ByteSize());
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(image.ByteSize() + encoded));
}

// The CpuCompositor on the partial pair, premultiplied, incoming in front:
// Over on the packed rows ("dense") or OverEncoded on the encoded form, own
// put back as above. Bytes as for the dense over, so the rates compare
// directly.
void compositeEncoded(benchmark::State& state, Image::Format format, unsigned size, aura::Sparse sparse) {
  Pair p = makePair(format, size, Mix::Partial);
  const aura::Region whole = aura::FullRegion(p.own);
  const auto encoded = aura::EncodeRegion(p.incoming, whole, sparse);
  const auto packed = aura::PackRegion(p.incoming, whole);
  const aura::CpuCompositor compositor;
  const Image own = p.own;
  for (auto _ : state) {
    state.PauseTiming();
    std::memcpy(p.own.Data(), own.Data(), own.ByteSize());
    state.ResumeTiming();
    if (sparse == aura::Sparse::Off)
      compositor.Over(p.own, whole, packed, aura::Side::Front);
    else
      compositor.OverEncoded(p.own, whole, encoded, aura::Side::Front);
    benchmark::ClobberMemory();
  }
  state.SetLabel(std::string(aura::OverKernelIsa()));
  state.SetBytesProcessed(std::int64_t(state.iterations()) * 3 * std::int64_t(p.own.ByteSize()));
}

void registerAll() {
  const struct {
    Kernel kernel;
    const char* name;
  } kernels[] = {{Kernel::PremultipliedFront, "premultiplied_front"},
                 {Kernel::PremultipliedBehind, "premultiplied_behind"},
                 {Kernel::StraightFront, "straight_front"},
                 {Kernel::StraightBehind, "straight_behind"}};
  const aura::Sparse encodings[] = {aura::Sparse::Off, aura::Sparse::Rect, aura::Sparse::Rle};
  for (const Image::Format format : kFormats)
    for (const unsigned size : kSizes) {
      const std::string suffix = "/" + formatName(format) + "/" + std::to_string(size);
      benchmark::RegisterBenchmark(("memcpy" + suffix).c_str(), memcpyImage, format, size);
      for (const auto& k : kernels) {
        const bool premultiplied = k.kernel == Kernel::PremultipliedFront || k.kernel == Kernel::PremultipliedBehind;
        for (const Mix mix : {Mix::Partial, Mix::Dense}) {
          if (!premultiplied && mix == Mix::Dense) continue;  // straight: for reference only
          const std::string name =
              std::string("over_") + k.name + (mix == Mix::Partial ? "/partial" : "/dense") + suffix;
          benchmark::RegisterBenchmark(name.c_str(), over, format, size, k.kernel, mix, false);
          // The SSE2 kernels that a CPU without AVX2 gets.
          if (premultiplied && format == Image::Format::RGBA8)
            benchmark::RegisterBenchmark((name + "/baseline").c_str(), over, format, size, k.kernel, mix, true);
        }
      }
      for (const aura::Sparse s : encodings)
        benchmark::RegisterBenchmark((std::string("encode_") + sparseName(s) + suffix).c_str(), encode, format, size,
                                     s);
      for (const aura::Sparse s : encodings)
        benchmark::RegisterBenchmark((std::string("composite_") + sparseName(s) + suffix).c_str(), compositeEncoded,
                                     format, size, s);
    }
}

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
