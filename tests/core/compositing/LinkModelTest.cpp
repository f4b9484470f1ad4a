// compress="auto"'s decision: LZ4 where the link is slow against what
// compressing costs here, dense where it is fast or unknown, probes to keep
// the ratio fresh, and the best recent rate as the link's.
#include <gtest/gtest.h>

#include "core/compositing/LinkModel.h"

namespace aura {
namespace {

constexpr double kMB = 1e6;
constexpr std::size_t kBytes = 1 << 20;

// A model that has compressed one message for `link`: 1 MiB to a third in
// 2 ms (about 520 MB/s), decompressed in 0.5 ms.
LinkModel measured(int link, double rate) {
  LinkModel m;
  EXPECT_TRUE(m.ShouldCompress(link, kBytes, rate));  // the first message is a probe
  m.Compressed(link, kBytes, kBytes / 3, 0.002);
  m.Decompressed(kBytes, 0.0005);
  return m;
}

TEST(LinkModel, anUnknownRateCompressesNothingNotEvenAProbe) {
  LinkModel m;
  for (int i = 0; i < 3 * LinkModel::kProbeEvery; ++i) EXPECT_FALSE(m.ShouldCompress(1, kBytes, std::nullopt)) << i;
  EXPECT_FALSE(m.Rate(1));
  EXPECT_FALSE(m.Ratio(1));
}

TEST(LinkModel, aSlowLinkCompressesEveryMessage) {
  // 100 Mbit/s: 88 ms dense against 2 + 29 + 0.5 ms.
  LinkModel m = measured(2, 11.8 * kMB);
  for (int i = 0; i < 3 * LinkModel::kProbeEvery; ++i) {
    ASSERT_TRUE(m.ShouldCompress(2, kBytes, 11.8 * kMB)) << i;
    m.Compressed(2, kBytes, kBytes / 3, 0.002);
  }
  EXPECT_NEAR(*m.Ratio(2), 1.0 / 3, 1e-6);
  EXPECT_NEAR(*m.CompressSpeed(), kBytes / 0.002, 1);
}

TEST(LinkModel, aFastLinkSendsDenseButProbesEveryKProbeEvery) {
  // 10 GB/s: 0.1 ms dense against 2 ms to compress alone.
  LinkModel m = measured(3, 10000 * kMB);
  int compressed = 0;
  for (int i = 0; i < 4 * LinkModel::kProbeEvery; ++i)
    if (m.ShouldCompress(3, kBytes, 10000 * kMB)) {
      ++compressed;
      m.Compressed(3, kBytes, kBytes / 3, 0.002);
    }
  EXPECT_EQ(compressed, 4);
}

TEST(LinkModel, theCrossoverFollowsTheMeasuredSpeeds) {
  // Dense b/r against b/c + q·b/r + b/d with c = 524, d = 2097 MB/s, q = 1/3:
  // compressing pays below r = (1 - q) / (1/c + 1/d), about 280 MB/s.
  EXPECT_TRUE(measured(1, 250 * kMB).ShouldCompress(1, kBytes, 250 * kMB));
  EXPECT_FALSE(measured(1, 320 * kMB).ShouldCompress(1, kBytes, 320 * kMB));
  // The same slow link with a receiver that decompresses at 10 MB/s: dense.
  LinkModel slowReceiver = measured(1, 11.8 * kMB);
  for (int i = 0; i < 40; ++i) slowReceiver.Decompressed(kBytes, kBytes / (10 * kMB));
  EXPECT_FALSE(slowReceiver.ShouldCompress(1, kBytes, 11.8 * kMB));
  // Messages that do not shrink: dense.
  LinkModel incompressible = measured(1, 11.8 * kMB);
  incompressible.Compressed(1, kBytes, kBytes + 16, 0.002);
  EXPECT_FALSE(incompressible.ShouldCompress(1, kBytes, 11.8 * kMB));
}

TEST(LinkModel, aLinkIsAsFastAsItsBestRecentSample) {
  LinkModel m = measured(1, 10000 * kMB);
  // Low samples (the sender had little to send) do not make it slow ...
  for (std::size_t i = 0; i + 1 < LinkModel::kRateWindow; ++i) {
    EXPECT_FALSE(m.ShouldCompress(1, kBytes, 5 * kMB)) << i;
  }
  EXPECT_DOUBLE_EQ(*m.Rate(1), 10000 * kMB);
  // ... until they are all the window holds.
  EXPECT_TRUE(m.ShouldCompress(1, kBytes, 5 * kMB));
  EXPECT_DOUBLE_EQ(*m.Rate(1), 5 * kMB);
  // Links are apart: the display link has no rate yet.
  EXPECT_FALSE(m.Rate(LinkModel::kDisplayLink));
  EXPECT_FALSE(m.ShouldCompress(LinkModel::kDisplayLink, kBytes, std::nullopt));
}

}  // namespace
}  // namespace aura
