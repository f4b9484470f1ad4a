// The Compositor on the CPU.
#pragma once

#include <cstddef>
#include <span>

#include "core/compositing/Compositor.h"

namespace aura {

// The `over` kernels of OverKernels.h, row by row (one call for full-width
// regions), premultiplied or straight.
class CpuCompositor final : public Compositor {
 public:
  explicit CpuCompositor(AlphaMode mode = AlphaMode::Premultiplied) : mode_(mode) {}
  AlphaMode Mode() const { return mode_; }

 private:
  void doOver(Image& image, const Region& region, const std::byte* incoming, Side side) const override;
  // Run by run, the transparent ones skipped.
  void doOverRuns(Image& image, const Region& region, std::span<const std::byte> runs, const Region& bounds,
                  Side side) const override;
  AlphaMode mode_;
};

}  // namespace aura
