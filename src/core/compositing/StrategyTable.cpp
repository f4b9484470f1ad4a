#include "core/compositing/StrategyTable.h"

#include <array>

#include "core/compositing/CompositingStrategy.h"

namespace aura {
namespace {

// The one place that knows every strategy. Adding one: a file with its
// Make*Strategy(), a declaration in CompositingStrategy.h and a row here.
constexpr std::array kStrategies{
    //          name          ordered tiles  depth  swapPlan
    StrategyInfo{"normal",     true,   false, false, false, &MakeNormalStrategy},
    StrategyInfo{"binaryswap", true,   true,  false, true,  &MakeBinarySwapStrategy},
    StrategyInfo{"directsend", true,   true,  false, false, &MakeDirectSendStrategy},
    StrategyInfo{"pipeline",   true,   true,  false, false, &MakePipelineStrategy},
    StrategyInfo{"stencil",    false,  false, true,  false, &MakeStencilStrategy},
};

constexpr std::array kSparseModes{
    SparseInfo{"off", Sparse::Off},
    SparseInfo{"rect", Sparse::Rect},
    SparseInfo{"rle", Sparse::Rle},
};

constexpr std::array kCompressModes{
    CompressInfo{"off", Compress::Off},
    CompressInfo{"lz4", Compress::Lz4},
    CompressInfo{"auto", Compress::Auto},
};

template <class Entry, std::size_t N>
const Entry* find(const std::array<Entry, N>& table, std::string_view name) {
  for (const Entry& e : table)
    if (e.name == name) return &e;
  return nullptr;
}

template <class Entry, std::size_t N>
std::string names(const std::array<Entry, N>& table) {
  std::string out;
  for (const Entry& e : table) out += (out.empty() ? "" : ", ") + std::string(e.name);
  return out;
}

}  // namespace

std::span<const StrategyInfo> Strategies() { return kStrategies; }
const StrategyInfo* FindStrategy(std::string_view name) { return find(kStrategies, name); }
std::string StrategyNames() { return names(kStrategies); }

std::span<const SparseInfo> SparseModes() { return kSparseModes; }
const SparseInfo* FindSparse(std::string_view name) { return find(kSparseModes, name); }
std::string SparseNames() { return names(kSparseModes); }

std::span<const CompressInfo> CompressModes() { return kCompressModes; }
const CompressInfo* FindCompress(std::string_view name) { return find(kCompressModes, name); }

}  // namespace aura
