// The strategy table: the strategies and sparse forms by their aura.cfg
// names, with their capabilities.
#include "core/compositing/StrategyTable.h"

#include <gtest/gtest.h>

#include "aura/Error.h"
#include "core/compositing/CompositingStrategy.h"

namespace aura {
namespace {

TEST(StrategyTable, tableListsEveryStrategyWithItsCapabilities) {
  EXPECT_EQ(StrategyNames(), "normal, binaryswap, directsend, pipeline, stencil");
  const StrategyInfo* normal = FindStrategy("normal");
  ASSERT_NE(normal, nullptr);
  EXPECT_FALSE(normal->producesTiles);
  EXPECT_TRUE(FindStrategy("binaryswap")->usesSwapPlan);
  EXPECT_FALSE(FindStrategy("directsend")->usesSwapPlan);
  for (const StrategyInfo& s : Strategies()) {
    EXPECT_EQ(s.orderedBlending, s.name != "stencil") << s.name;
    EXPECT_EQ(s.needsDepth, s.name == "stencil") << s.name;
    EXPECT_EQ(s.producesTiles, s.name != "normal" && s.name != "stencil") << s.name;
  }
  EXPECT_EQ(FindStrategy("binary_swap"), nullptr);
  try {
    CreateStrategy("radixk");
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "aura::CreateStrategy(): unknown compositing strategy \"radixk\" (known: normal, binaryswap, "
                 "directsend, pipeline, stencil)");
  }
}

TEST(StrategyTable, sparseFormsAreListedByTheirConfigNames) {
  EXPECT_EQ(SparseNames(), "off, rect, rle");
  ASSERT_EQ(SparseModes().size(), 3u);
  const SparseInfo* rle = FindSparse("rle");
  ASSERT_NE(rle, nullptr);
  EXPECT_EQ(rle->sparse, Sparse::Rle);
  EXPECT_EQ(FindSparse("off")->sparse, Sparse::Off);
  EXPECT_EQ(FindSparse("rect")->sparse, Sparse::Rect);
  EXPECT_EQ(FindSparse("RLE"), nullptr);
}

}  // namespace
}  // namespace aura
