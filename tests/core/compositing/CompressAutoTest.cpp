// compress="auto" in the strategies: per message LZ4 or dense as the link's
// rate says, one marker byte saying which, and the same final image as
// compress="off" either way.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aura/Error.h"
#include "core/compositing/CompositingStrategy.h"
#include "core/compositing/CpuCompositor.h"
#include "core/compositing/InProcessGroup.h"
#include "core/compositing/LinkModel.h"
#include "core/compositing/PixelExchange.h"
#include "core/compositing/TcpCommunicator.h"
#include "core/net/Message.h"

namespace aura {
namespace {

constexpr unsigned kW = 64, kH = 48;
constexpr int kFrames = 3;

// Rank r's image: a smooth opaque band of rows, the rest transparent.
Image imageOf(int r, int n) {
  Image image(Image::Format::RGBA8, kW, kH);
  const unsigned y0 = unsigned(r) * kH / unsigned(n + 1), y1 = std::min(y0 + kH / 2, kH);
  for (unsigned y = y0; y < y1; ++y)
    for (unsigned x = 4; x < kW - 4; ++x) image.Set(x, y, Color(float(x) / kW, float(r + 1) / float(n), 0.5f, 1.0f));
  return image;
}

struct Outcome {
  Image final;
  std::uint64_t lastFrameBytes = 0;  // sent by all ranks in the last frame
  std::uint64_t lastFrameMessages = 0;
};

// kFrames frames of `mode` on the n ranks `at` gives, rank r deciding with models[r].
Outcome runOn(const std::function<Communicator&(int)>& at, int n, const std::string& mode, Sparse sparse,
              Compress compress, std::vector<LinkModel>& models) {
  std::vector<int> order;
  for (int r = 0; r < n; ++r) order.push_back(r);
  const auto strategy = CreateStrategy(mode);
  Outcome out;
  for (int frame = 1; frame <= kFrames; ++frame) {
    for (int r = 0; r < n; ++r) {
      at(r).SetFrame(std::uint64_t(frame));
      at(r).ResetCounters();
    }
    std::vector<std::future<CompositeResult>> futures;
    for (int r = 0; r < n; ++r) {
      futures.push_back(std::async(std::launch::async, [&, r] {
        return strategy->Composite(imageOf(r, n), CompositeContext{.comm = at(r), .order = order, .sparse = sparse,
                                                                   .compress = compress,
                                                                   .links = &models[std::size_t(r)]});
      }));
    }
    std::vector<Tile> tiles;
    for (auto& f : futures)
      for (Tile& t : f.get().tiles) tiles.push_back(std::move(t));
    out.final = AssembleFinalImage(kW, kH, Image::Format::RGBA8, tiles, CpuCompositor());
  }
  for (int r = 0; r < n; ++r) {
    out.lastFrameBytes += at(r).BytesSent();
    out.lastFrameMessages += at(r).MessagesSent();
  }
  return out;
}

// The same in one process, every link reporting `rate`.
Outcome run(const std::string& mode, int n, Sparse sparse, Compress compress, std::optional<double> rate) {
  InProcessGroup group(n);
  group.SetLinkRate(rate);
  std::vector<LinkModel> models(static_cast<std::size_t>(n), LinkModel(0));  // small images
  return runOn([&](int r) -> Communicator& { return group.At(r); }, n, mode, sparse, compress, models);
}

bool same(const Image& a, const Image& b) { return std::memcmp(a.Data(), b.Data(), a.ByteSize()) == 0; }

// Normal mode sends its layers to the display only (SendBufferProcessor
// decides there; SortLastOracleAuto).
class CompressAuto : public ::testing::TestWithParam<std::tuple<std::string, Sparse>> {};

TEST_P(CompressAuto, slowLinksCompressFastAndUnknownOnesSendDense) {
  const auto& [mode, sparse] = GetParam();
  for (const int n : {2, 3, 4}) {
    SCOPED_TRACE(mode + " n=" + std::to_string(n) + " sparse " + std::to_string(int(sparse)));
    const Outcome off = run(mode, n, sparse, Compress::Off, std::nullopt);
    // 10 kB/s: LZ4 pays even if a compression was preempted (2 cores, tests in parallel).
    const Outcome slow = run(mode, n, sparse, Compress::Auto, 1e4);
    const Outcome fast = run(mode, n, sparse, Compress::Auto, 1e12);        // far beyond LZ4's speed
    const Outcome unknown = run(mode, n, sparse, Compress::Auto, std::nullopt);
    EXPECT_TRUE(same(slow.final, off.final));
    EXPECT_TRUE(same(fast.final, off.final));
    EXPECT_TRUE(same(unknown.final, off.final));
    ASSERT_GT(off.lastFrameMessages, 0u);
    // Dense plus the marker byte; a probe only on a link's first message.
    EXPECT_EQ(unknown.lastFrameBytes, off.lastFrameBytes + off.lastFrameMessages);
    EXPECT_EQ(fast.lastFrameBytes, off.lastFrameBytes + off.lastFrameMessages);
    EXPECT_LT(slow.lastFrameBytes, off.lastFrameBytes * 3 / 4);
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, CompressAuto,
                         ::testing::Combine(::testing::Values("binaryswap", "directsend", "pipeline"),
                                            ::testing::Values(Sparse::Off, Sparse::Rle)));

// Over TCP a link's rate is the kernel's delivery rate, known once the rank
// has sent on it, and the models take it.
TEST(CompressAutoTcp, linksAreRatedByTheKernelOnceARankSentOnThem) {
  constexpr int n = 2;
  std::vector<std::unique_ptr<TcpCommunicator>> ranks;
  std::vector<Endpoint> peers;
  for (int r = 0; r < n; ++r) {
    TcpCommunicator::Options o;
    o.token = "auto";
    ranks.push_back(std::make_unique<TcpCommunicator>(r, n, o));
    peers.push_back(Endpoint{"127.0.0.1", ranks.back()->Port()});
  }
  for (auto& c : ranks) c->SetPeers(peers);
  EXPECT_FALSE(ranks[0]->LinkRate(1));
  std::vector<LinkModel> models(n, LinkModel(0));
  const Outcome tcp = runOn([&](int r) -> Communicator& { return *ranks[std::size_t(r)]; }, n, "binaryswap",
                            Sparse::Rle, Compress::Auto, models);
  EXPECT_TRUE(same(tcp.final, run("binaryswap", n, Sparse::Rle, Compress::Off, std::nullopt).final));
  for (int r = 0; r < n; ++r) {
    const auto rate = ranks[std::size_t(r)]->LinkRate(1 - r);
    ASSERT_TRUE(rate) << r;
    EXPECT_GT(*rate, 1e6) << r;  // loopback: far above 1 MB/s
    EXPECT_TRUE(models[std::size_t(r)].Rate(1 - r)) << r;
    EXPECT_TRUE(models[std::size_t(r)].Ratio(1 - r)) << r;  // the first message's probe
  }
  EXPECT_FALSE(ranks[0]->LinkRate(0));  // no link to itself
}

// A marker that is neither dense nor LZ4, or none at all, names the sender.
TEST(CompressAutoMarker, aBadMarkerIsRejectedNamingTheSender) {
  const std::vector<int> order{0, 1};
  const auto expectRejected = [&](std::vector<std::byte> bytes, const char* text) {
    InProcessGroup group(2, std::chrono::milliseconds(2000));
    group.At(1).Send(0, 1, std::move(bytes));
    LinkModel links;
    try {
      CreateStrategy("directsend")
          ->Composite(Image(Image::Format::RGBA8, 7, 5),
                      CompositeContext{.comm = group.At(0), .order = order, .compress = Compress::Auto,
                                       .links = &links});
      FAIL() << "no error";
    } catch (const net::NetError& e) {
      EXPECT_STREQ(e.what(), text);
    }
  };
  expectRejected({}, "rank 0: rank 1 sent a bad message for region 7x2+0+0: no compression marker");
  std::vector<std::byte> wrong(57);
  wrong.back() = std::byte{7};
  expectRejected(wrong,
                 "rank 0: rank 1 sent a bad message for region 7x2+0+0: compression marker 7 (expected 0, dense, or "
                 "1, LZ4)");
  std::vector<std::byte> shortDense(21);
  shortDense.back() = kDenseMarker;
  expectRejected(shortDense, "rank 0: rank 1 sent a bad message for region 7x2+0+0: 20 bytes, expected 56");
}

}  // namespace
}  // namespace aura
