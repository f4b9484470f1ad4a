// compress="auto"'s decision: LZ4 where the link is slow against what
// compressing costs here, dense where it is fast or unknown, probes to keep
// the ratio fresh, and the best recent rate as the link's.
#include <gtest/gtest.h>

#include "core/compositing/LinkModel.h"

namespace aura {
namespace {

constexpr double kMB = 1e6;
constexpr std::size_t kBytes = 1 << 20;

// A model that has sent one message for `link` before the kernel had a
// rate, then compressed one: 1 MiB to a third in 2 ms (about 520 MB/s),
// decompressed in 0.5 ms.
LinkModel measured(int link, double rate) {
  LinkModel m;
  EXPECT_FALSE(m.ShouldCompress(link, kBytes, std::nullopt));
  EXPECT_TRUE(m.ShouldCompress(link, kBytes, rate));  // the first message with a rate is a probe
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

TEST(LinkModel, aLinksRateIsTheMedianOfItsRecentSamples) {
  LinkModel m = measured(1, 10000 * kMB);
  // One low sample, then another, do not make the fast link slow ...
  EXPECT_FALSE(m.ShouldCompress(1, kBytes, 5 * kMB));
  EXPECT_DOUBLE_EQ(*m.Rate(1), 10000 * kMB);  // the upper median of two
  EXPECT_FALSE(m.ShouldCompress(1, kBytes, 10000 * kMB));
  EXPECT_FALSE(m.ShouldCompress(1, kBytes, 5 * kMB));
  EXPECT_DOUBLE_EQ(*m.Rate(1), 10000 * kMB);
  // ... but a majority of low samples does.
  EXPECT_TRUE(m.ShouldCompress(1, kBytes, 5 * kMB));
  EXPECT_DOUBLE_EQ(*m.Rate(1), 5 * kMB);
  // Once the window has turned over, only the new samples count.
  for (std::size_t i = 0; i < LinkModel::kRateWindow; ++i) {
    m.ShouldCompress(1, kBytes, 7 * kMB);
    m.Compressed(1, kBytes, kBytes / 3, 0.002);
  }
  EXPECT_DOUBLE_EQ(*m.Rate(1), 7 * kMB);
  // Links are apart: the display link has no rate yet.
  EXPECT_FALSE(m.Rate(LinkModel::kDisplayLink));
  EXPECT_FALSE(m.ShouldCompress(LinkModel::kDisplayLink, kBytes, std::nullopt));
}

TEST(LinkModel, aSampleAfterASmallMessageIsIgnored) {
  // A shaper lets a short burst through at line rate: the kernel's sample
  // after 16 KiB reads far above the link.
  LinkModel m = measured(1, 11.8 * kMB);
  m.Compressed(1, kBytes, 16 << 10, 0.002);  // what went out was small
  EXPECT_TRUE(m.ShouldCompress(1, 16 << 10, 5000 * kMB));
  EXPECT_DOUBLE_EQ(*m.Rate(1), 11.8 * kMB);  // not taken
  EXPECT_TRUE(m.ShouldCompress(1, kBytes, 5000 * kMB));
  EXPECT_DOUBLE_EQ(*m.Rate(1), 11.8 * kMB);  // after the 16 KiB message: not taken either
  m.Compressed(1, kBytes, kBytes / 3, 0.002);
  m.ShouldCompress(1, kBytes, 12 * kMB);  // after a third of a MiB: taken
  EXPECT_DOUBLE_EQ(*m.Rate(1), 12 * kMB);
}

}  // namespace
}  // namespace aura
