// The one table of the names aura.cfg uses for compositing: the strategies
// (SortLast mode), each with its capabilities and its factory, and the
// forms of the pixel messages between ranks (SortLast sparse). It includes
// only the standard library and aura/Config.h (for Sparse), so that the
// config layer can check names against it. docs/compositing/common.md lists
// the entries.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "aura/Config.h"

namespace aura {

class CompositingStrategy;

// One entry per strategy, capabilities as fields.
struct StrategyInfo {
  std::string_view name;   // the aura.cfg SortLast mode
  bool orderedBlending;    // blends with `over` in visibility order (needs the order)
  bool producesTiles;      // ends with tiles of the final image; false: whole images the display composites
  bool needsDepth;         // needs each rank's depth buffer
  bool usesSwapPlan;       // reads CompositeContext::swapPlan
  std::unique_ptr<CompositingStrategy> (*create)();
};

std::span<const StrategyInfo> Strategies();
const StrategyInfo* FindStrategy(std::string_view name);  // null if unknown
std::string StrategyNames();                               // "normal, binaryswap, directsend, pipeline, stencil"

// The forms of every pixel message between ranks (Sparse.h has the
// encodings).
struct SparseInfo {
  std::string_view name;  // the aura.cfg SortLast sparse value
  Sparse sparse;
};

std::span<const SparseInfo> SparseModes();
const SparseInfo* FindSparse(std::string_view name);  // null if unknown
std::string SparseNames();                             // "off, rect, rle"

// Compression on top of the sparse form (Lz4.h has the format).
struct CompressInfo {
  std::string_view name;  // the aura.cfg SortLast compress value
  Compress compress;
};

std::span<const CompressInfo> CompressModes();
const CompressInfo* FindCompress(std::string_view name);  // null if unknown

}  // namespace aura
