// Every strategy against the oracle: n ranks composite on n threads, the
// display assembles what they send, and the result must equal compositing
// all n images back to front on one thread. In process for the whole grid,
// over loopback TCP for n = 4; plus the failures a peer can cause.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <future>
#include <iostream>
#include <numeric>
#include <random>
#include <thread>

#include "aura/Error.h"
#include "core/base/Lz4.h"
#include "core/compositing/CompositingStrategy.h"
#include "core/compositing/CpuCompositor.h"
#include "core/compositing/InProcessGroup.h"
#include "core/compositing/SwapPlan.h"
#include "core/compositing/TcpCommunicator.h"
#include "support/CompositingSupport.h"

namespace aura {
namespace {

using Ms = std::chrono::milliseconds;

// --- images and orders -----------------------------------------------------

enum class Content {
  Random,       // premultiplied, any alpha (with fully transparent and opaque pixels mixed in)
  BinaryAlpha,  // alpha 0 or 1: every `over` is exact, in any format and grouping
  Blob,         // a translucent rectangle per rank on transparent black, as a brick renders
};

Image makeImage(Image::Format format, unsigned w, unsigned h, Content content, std::mt19937& rng) {
  Image image(format, w, h);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const unsigned bx = rng() % w, by = rng() % h, bw = 1 + rng() % w, bh = 1 + rng() % h;
  const Color blob(u(rng), u(rng), u(rng), 0.2f + 0.6f * u(rng));
  for (unsigned y = 0; y < h; ++y)
    for (unsigned x = 0; x < w; ++x) {
      float a = 0.0f;
      switch (content) {
        case Content::Random: {
          const unsigned kind = rng() % 8;
          a = kind == 0 ? 0.0f : kind == 1 ? 1.0f : u(rng);
          break;
        }
        case Content::BinaryAlpha:
          a = rng() % 2 ? 1.0f : 0.0f;
          break;
        case Content::Blob:
          if (x >= bx && x < bx + bw && y >= by && y < by + bh)
            image.Set(x, y, Color(blob.r * blob.a, blob.g * blob.a, blob.b * blob.a, blob.a));
          continue;
      }
      image.Set(x, y, Color(a * u(rng), a * u(rng), a * u(rng), a));
    }
  return image;
}

// --- oracles -------------------------------------------------------------------

// All images back to front on one thread with the same kernels.
Image sequential(const std::vector<Image>& images, const std::vector<int>& order) {
  Image acc = images[std::size_t(order[0])];
  const CpuCompositor compositor;
  for (std::size_t q = 1; q < order.size(); ++q) {
    const Image& next = images[std::size_t(order[q])];
    compositor.Over(acc, FullRegion(acc), std::span(next.Data(), next.ByteSize()), Side::Front);
  }
  return acc;
}

// The exact composite in double, channel values normalised.
std::vector<double> exact(const std::vector<Image>& images, const std::vector<int>& order) {
  const Image& first = images[0];
  std::vector<double> acc(std::size_t(first.Width()) * first.Height() * 4, 0.0);
  for (const int r : order)
    for (unsigned y = 0; y < first.Height(); ++y)
      for (unsigned x = 0; x < first.Width(); ++x) {
        const Color c = images[std::size_t(r)].At(x, y);
        double* a = &acc[(std::size_t(y) * first.Width() + x) * 4];
        const double t = 1.0 - double(c.a);
        for (int k = 0; k < 4; ++k) a[k] = double(c[k]) + a[k] * t;
      }
  return acc;
}

double maxDiff(const Image& a, const Image& b) {
  double m = 0.0;
  for (unsigned y = 0; y < a.Height(); ++y)
    for (unsigned x = 0; x < a.Width(); ++x)
      for (int k = 0; k < 4; ++k) m = std::max(m, std::abs(double(a.At(x, y)[k]) - double(b.At(x, y)[k])));
  return m;
}

double maxDiff(const Image& a, const std::vector<double>& b) {
  double m = 0.0;
  for (unsigned y = 0; y < a.Height(); ++y)
    for (unsigned x = 0; x < a.Width(); ++x)
      for (int k = 0; k < 4; ++k)
        m = std::max(m, std::abs(double(a.At(x, y)[k]) - b[(std::size_t(y) * a.Width() + x) * 4 + std::size_t(k)]));
  return m;
}

// docs/compositing/common.md: any grouping of n RGBA8 images is within
// n(n-1)/4 steps of the exact composite.
double rgba8Bound(int n) { return n * (n - 1) / 4.0 / 255.0 + 1e-6; }

// --- running a strategy --------------------------------------------------------

// The strategies these oracles hold to the back-to-front composite; stencil
// mode resolves by depth instead (tests/displayserver/StencilCompositorTest).
std::vector<StrategyInfo> blendingStrategies() {
  std::vector<StrategyInfo> out;
  for (const StrategyInfo& s : Strategies())
    if (s.orderedBlending) out.push_back(s);
  return out;
}

struct StrategyRun {
  std::vector<CompositeResult> results;
  Image final;
};

StrategyRun runStrategy(const StrategyInfo& info, const std::function<Communicator&(int)>& comm, int n,
                std::vector<Image> images, const std::vector<int>& order, const SwapPlan* plan,
                Sparse sparse = Sparse::Off, Compress compress = Compress::Off) {
  const auto strategy = info.create();
  const unsigned w = images[0].Width(), h = images[0].Height();
  const Image::Format format = images[0].GetFormat();
  std::vector<std::future<CompositeResult>> futures;
  for (int r = 0; r < n; ++r)
    futures.push_back(std::async(std::launch::async, [&, r] {
      return strategy->Composite(std::move(images[std::size_t(r)]),
                                 CompositeContext{.comm = comm(r), .order = order, .swapPlan = plan, .sparse = sparse,
                                                  .compress = compress});
    }));
  StrategyRun run;
  for (auto& f : futures) run.results.push_back(f.get());
  std::vector<Tile> received;
  for (auto& result : run.results)
    for (auto& tile : result.tiles) received.push_back(std::move(tile));
  for (const Tile& t : received)
    EXPECT_EQ(t.layer == Tile::kFinalLayer, info.producesTiles) << info.name << ": tile " << t.region.ToString();
  run.final = AssembleFinalImage(w, h, format, received, CpuCompositor());
  return run;
}

const char* formatName(Image::Format f) { return f == Image::Format::RGBA8 ? "RGBA8" : "RGBA32F"; }

// Checks one run against the oracles; returns the largest error against the
// exact composite.
double check(const Image& result, const std::vector<Image>& images, const std::vector<int>& order, Content content,
             const std::string& what) {
  const int n = int(order.size());
  const Image seq = sequential(images, order);
  if (content == Content::BinaryAlpha) {
    EXPECT_EQ(std::memcmp(result.Data(), seq.Data(), seq.ByteSize()), 0) << what << ": not exact";
    return 0.0;
  }
  const auto ref = exact(images, order);
  if (result.GetFormat() == Image::Format::RGBA32F) {
    EXPECT_LE(maxDiff(result, seq), 1e-6) << what;
    return maxDiff(result, ref);
  }
  const double err = maxDiff(result, ref);
  EXPECT_LE(err, rgba8Bound(n)) << what;
  EXPECT_LE(maxDiff(seq, ref), (n - 1) / 2.0 / 255.0 + 1e-6) << what << ": the sequential oracle itself";
  return err;
}

std::string describe(const StrategyInfo& info, int n, Image::Format f, unsigned w, unsigned h,
                     const std::vector<int>& order, Content content) {
  std::string text = std::string(info.name) + " n=" + std::to_string(n) + " " + formatName(f) + " " +
                     std::to_string(w) + "x" + std::to_string(h) + " content " + std::to_string(int(content)) +
                     " order";
  for (const int r : order) text += " " + std::to_string(r);
  return text;
}

// Each run is repeated in every sparse setting, and with LZ4 on the dense
// and the rle form, which must give the same image bit for bit
// (docs/compositing/sparse.md).
TEST(StrategyOracle, everyStrategyMatchesSequentialCompositingInProcess) {
  std::mt19937 rng(21);
  double worst8 = 0.0, worstF = 0.0;
  int runs = 0;
  for (const StrategyInfo& info : blendingStrategies())
    for (const int n : {1, 2, 3, 4, 5, 6, 7, 8})
      for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F})
        for (const auto& [w, h] : {std::pair{1u, 1u}, std::pair{7u, 5u}, std::pair{64u, 48u}})
          for (const Content content : {Content::Random, Content::BinaryAlpha, Content::Blob})
            for (const bool tree : {true, false}) {
              const std::vector<int> order = tree ? test::TreeOrder(n, rng) : test::ShuffledOrder(n, rng);
              // Binary swap: the k-d tree's plan for tree orders, the order's own otherwise.
              SwapPlan plan;
              if (tree) plan = SwapPlanFromTree(order);
              std::vector<Image> images;
              for (int r = 0; r < n; ++r) images.push_back(makeImage(format, w, h, content, rng));
              InProcessGroup group(n);
              const StrategyRun run = runStrategy(info, [&](int r) -> Communicator& { return group.At(r); }, n, images,
                                          order, tree ? &plan : nullptr);
              const double err = check(run.final, images, order, content, describe(info, n, format, w, h, order, content));
              double& worst = format == Image::Format::RGBA8 ? worst8 : worstF;
              worst = std::max(worst, err);
              ++runs;
              for (const auto& [sparse, compress] : {std::pair{Sparse::Rect, Compress::Off},
                                                     std::pair{Sparse::Rle, Compress::Off},
                                                     std::pair{Sparse::Off, Compress::Lz4},
                                                     std::pair{Sparse::Rle, Compress::Lz4}}) {
                InProcessGroup sparseGroup(n);
                const StrategyRun sparseRun =
                    runStrategy(info, [&](int r) -> Communicator& { return sparseGroup.At(r); }, n, images, order,
                                tree ? &plan : nullptr, sparse, compress);
                EXPECT_EQ(std::memcmp(sparseRun.final.Data(), run.final.Data(), run.final.ByteSize()), 0)
                    << describe(info, n, format, w, h, order, content) << ": sparse " << int(sparse) << " compress "
                    << int(compress) << " differs from off";
                ++runs;
              }
            }
  std::cout << "[ oracle   ] " << runs << " runs; largest error against the exact composite: RGBA8 "
            << worst8 * 255.0 << " steps, float " << worstF << "\n";
}

TEST(StrategyOracle, theContextsCompositorIsUsed) {
  // A straight-alpha compositor (thesis eq. 4.4) instead of the premultiplied default.
  std::mt19937 rng(22);
  std::vector<Image> images;
  for (int r = 0; r < 2; ++r) images.push_back(makeImage(Image::Format::RGBA32F, 7, 5, Content::Random, rng));
  const std::vector<int> order{1, 0};
  InProcessGroup group(2);
  const CpuCompositor straight(AlphaMode::Straight);
  const auto strategy = CreateStrategy("directsend");
  std::vector<std::future<CompositeResult>> futures;
  for (int r = 0; r < 2; ++r)
    futures.push_back(std::async(std::launch::async, [&, r] {
      return strategy->Composite(images[std::size_t(r)], CompositeContext{group.At(r), order, nullptr, &straight});
    }));
  std::vector<Tile> tiles;
  for (auto& f : futures)
    for (auto& t : f.get().tiles) tiles.push_back(std::move(t));
  const Image out = AssembleFinalImage(7, 5, Image::Format::RGBA32F, tiles, straight);
  // Straight over, one pixel by hand: thesis eq. 4.4.
  const Color f = images[0].At(3, 2), b = images[1].At(3, 2);
  const float a = f.a + b.a * (1 - f.a);
  EXPECT_NEAR(out.At(3, 2).a, a, 1e-6);
  ASSERT_GT(a, 0.0f);
  EXPECT_NEAR(out.At(3, 2).r, (f.a * f.r + b.a * b.r * (1 - f.a)) / a, 1e-5);
}

// --- over TCP ----------------------------------------------------------------------

struct TcpWorld {
  std::vector<std::unique_ptr<TcpCommunicator>> ranks;

  TcpWorld(int n, Ms timeout) {
    std::vector<Endpoint> peers;
    for (int r = 0; r < n; ++r) {
      TcpCommunicator::Options o;
      o.token = "oracle";
      o.timeout = timeout;
      ranks.push_back(std::make_unique<TcpCommunicator>(r, n, o));
      peers.push_back(Endpoint{"127.0.0.1", ranks.back()->Port()});
    }
    for (auto& c : ranks) c->SetPeers(peers);
  }
  Communicator& At(int r) { return *ranks[std::size_t(r)]; }
};

TEST(StrategyOracle, everyStrategyMatchesSequentialCompositingOverTcp) {
  std::mt19937 rng(23);
  constexpr int n = 4;
  TcpWorld world(n, Ms(5000));
  std::uint64_t frame = 0;
  for (const StrategyInfo& info : blendingStrategies())
    for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F})
      for (const auto& [w, h] : {std::pair{7u, 5u}, std::pair{64u, 48u}})
        for (const Content content : {Content::Random, Content::Blob}) {
          const std::vector<int> order = test::TreeOrder(n, rng);
          const SwapPlan plan = SwapPlanFromTree(order);
          std::vector<Image> images;
          for (int r = 0; r < n; ++r) images.push_back(makeImage(format, w, h, content, rng));
          const std::string what = "tcp " + describe(info, n, format, w, h, order, content);
          Image off;
          for (const Sparse sparse : {Sparse::Off, Sparse::Rect, Sparse::Rle}) {
            ++frame;
            std::vector<std::uint64_t> before;
            for (auto& c : world.ranks) {
              c->SetFrame(frame);
              before.push_back(c->BytesSent());
            }
            const StrategyRun run = runStrategy(info, [&](int r) -> Communicator& { return world.At(r); }, n, images,
                                                order, &plan, sparse);
            // Binary swap's byte count holds over TCP too, payload only, no
            // framing: xy*bpp*(1 - 1/p) a rank (n = p = 4, 64x48 splits evenly).
            if (info.name == "binaryswap" && sparse == Sparse::Off && w == 64) {
              for (int r = 0; r < n; ++r) {
                EXPECT_EQ((world.At(r).BytesSent() - before[std::size_t(r)]) * n,
                          std::uint64_t(w) * h * BytesPerPixel(format) * (n - 1))
                    << what << ": rank " << r;
              }
            }
            if (sparse == Sparse::Off) {
              check(run.final, images, order, content, what);
              off = run.final;
            } else {
              EXPECT_EQ(std::memcmp(run.final.Data(), off.Data(), off.ByteSize()), 0) << what << ": sparse "
                                                                                      << int(sparse);
            }
          }
        }
}

// --- failures ----------------------------------------------------------------------

// Runs ranks 0..n-2 of a strategy; rank n-1 never takes part. Returns each
// participant's error ("" if none).
std::vector<std::string> runWithoutLastRank(const std::string& name, const std::function<Communicator&(int)>& comm,
                                            int n) {
  const auto strategy = CreateStrategy(name);
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::vector<std::future<std::string>> futures;
  for (int r = 0; r + 1 < n; ++r)
    futures.push_back(std::async(std::launch::async, [&, r] {
      try {
        strategy->Composite(Image(Image::Format::RGBA8, 7, 5), CompositeContext{comm(r), order});
      } catch (const net::NetError& e) {
        return std::string(e.what());
      }
      return std::string();
    }));
  std::vector<std::string> errors;
  for (auto& f : futures) errors.push_back(f.get());
  return errors;
}

void expectSilentRankNamed(const std::vector<std::string>& errors, const std::string& strategy) {
  int failed = 0;
  for (std::size_t r = 0; r < errors.size(); ++r) {
    if (errors[r].empty()) continue;
    ++failed;
    EXPECT_EQ(errors[r].rfind("rank " + std::to_string(r) + ": receive from rank 2 timed out after 200 ms", 0), 0u)
        << strategy << ": " << errors[r];
  }
  EXPECT_GE(failed, 1) << strategy;
}

TEST(StrategyOracle, aSilentPeerTimesOutWithAnErrorNamingItInProcess) {
  for (const StrategyInfo& info : Strategies()) {
    if (!info.producesTiles) continue;  // normal mode talks to no peer
    InProcessGroup group(3, Ms(200));
    const auto start = std::chrono::steady_clock::now();
    const auto errors = runWithoutLastRank(std::string(info.name), [&](int r) -> Communicator& { return group.At(r); }, 3);
    EXPECT_LT(std::chrono::steady_clock::now() - start, Ms(3000)) << info.name;
    expectSilentRankNamed(errors, std::string(info.name));
    if (info.name == "directsend") {
      EXPECT_EQ(errors[0], "rank 0: receive from rank 2 timed out after 200 ms (tag 1)");
      EXPECT_EQ(errors[1], "rank 1: receive from rank 2 timed out after 200 ms (tag 1)");
    }
  }
}

TEST(StrategyOracle, aSilentPeerTimesOutWithAnErrorNamingItOverTcp) {
  for (const std::string name : {"binaryswap", "directsend", "pipeline"}) {
    TcpWorld world(3, Ms(5000));  // rank 2 listens and reads, but composites nothing
    // Connecting and the handshake keep the generous timeout (an instrumented
    // run missed a Challenge at 200 ms); the receives from rank 2 time out.
    for (auto& c : world.ranks) c->SetTimeout(Ms(200));
    const auto start = std::chrono::steady_clock::now();
    const auto errors = runWithoutLastRank(name, [&](int r) -> Communicator& { return world.At(r); }, 3);
    EXPECT_LT(std::chrono::steady_clock::now() - start, Ms(3000)) << name;
    expectSilentRankNamed(errors, name);
  }
}

TEST(StrategyOracle, aPeerThatIsGoneFailsAtOnceOverTcp) {
  TcpWorld world(3, Ms(5000));
  world.At(1).Send(0, 1, std::vector<std::byte>(4));
  EXPECT_EQ(world.At(0).Receive(1, 1).size(), 4u);
  world.ranks[1].reset();  // says Bye on its connections and stops listening
  const auto start = std::chrono::steady_clock::now();
  try {
    world.At(0).Receive(1, 1);
    FAIL() << "no error";
  } catch (const net::NetError& e) {
    EXPECT_STREQ(e.what(), "rank 0: receive from rank 1 failed: rank 1 closed the connection");
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, Ms(1000));
  try {
    world.At(2).Send(1, 1, std::vector<std::byte>(4));
    FAIL() << "no error";
  } catch (const net::NetError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("rank 2: send to rank 1: connect to 127.0.0.1:", 0), 0u) << e.what();
  }
}

TEST(StrategyOracle, pixelsOfTheWrongSizeAreRejectedNamingTheSender) {
  InProcessGroup group(2, Ms(2000));
  const std::vector<int> order{0, 1};
  const auto strategy = CreateStrategy("directsend");
  auto other = std::async(std::launch::async, [&] {
    try {
      strategy->Composite(Image(Image::Format::RGBA8, 8, 8), CompositeContext{group.At(1), order});
    } catch (const net::NetError&) {
    }
  });
  try {
    strategy->Composite(Image(Image::Format::RGBA8, 7, 5), CompositeContext{group.At(0), order});
    FAIL() << "no error";
  } catch (const net::NetError& e) {
    EXPECT_STREQ(e.what(), "rank 0: rank 1 sent 128 bytes for region 7x2+0+0 (RGBA8), expected 56");
  }
  other.get();
}

TEST(StrategyOracle, aMalformedSparseRegionIsRejectedNamingTheSender) {
  InProcessGroup group(2, Ms(2000));
  const std::vector<int> order{0, 1};
  group.At(1).Send(0, 1, std::vector<std::byte>{std::byte{9}, std::byte{0}, std::byte{0}, std::byte{0}});
  try {
    CreateStrategy("directsend")
        ->Composite(Image(Image::Format::RGBA8, 7, 5),
                    CompositeContext{.comm = group.At(0), .order = order, .sparse = Sparse::Rle});
    FAIL() << "no error";
  } catch (const net::NetError& e) {
    EXPECT_STREQ(e.what(),
                 "rank 0: rank 1 sent a bad sparse region 7x2+0+0 (RGBA8): mode 9 (expected 0 dense, 1 rect or 2 rle)");
  }
}

// An LZ4 message that is no LZ4 block, or that declares more bytes than the
// region's dense form, is rejected before anything is allocated for it.
TEST(StrategyOracle, aMalformedLz4MessageIsRejectedNamingTheSender) {
  const std::vector<int> order{0, 1};
  const auto expectRejected = [&](Sparse sparse, std::vector<std::byte> bytes, const char* text) {
    InProcessGroup group(2, Ms(2000));
    group.At(1).Send(0, 1, std::move(bytes));
    try {
      CreateStrategy("directsend")
          ->Composite(Image(Image::Format::RGBA8, 7, 5),
                      CompositeContext{.comm = group.At(0), .order = order, .sparse = sparse, .compress = Compress::Lz4});
      FAIL() << "no error";
    } catch (const net::NetError& e) {
      EXPECT_STREQ(e.what(), text);
    }
  };
  // 7x2 RGBA8 is 56 bytes dense, 60 with the sparse header.
  expectRejected(Sparse::Off, {std::byte{57}, std::byte{0}, std::byte{0}, std::byte{0}, std::byte{0}},
                 "rank 0: rank 1 sent a bad LZ4 message for region 7x2+0+0: LZ4 size 57 above the 56 bytes expected "
                 "at most");
  expectRejected(Sparse::Rle, {std::byte{0}, std::byte{0}, std::byte{0}, std::byte{1}},
                 "rank 0: rank 1 sent a bad LZ4 message for region 7x2+0+0: LZ4 size 16777216 above the 60 bytes "
                 "expected at most");
  expectRejected(Sparse::Off, {std::byte{56}, std::byte{0}, std::byte{0}, std::byte{0}, std::byte{0xFF}},
                 "rank 0: rank 1 sent a bad LZ4 message for region 7x2+0+0: the LZ4 block is malformed, expected 56");
  expectRejected(Sparse::Off, Lz4Compress(std::vector<std::byte>(20)),
                 "rank 0: rank 1 sent a bad LZ4 message for region 7x2+0+0: 20 bytes, expected 56");
}

// LZ4 is on the wire: binary swap's half images of transparent black shrink
// to a small fraction of their dense bytes.
TEST(StrategyOracle, lz4MessagesOfTransparentImagesAreSmall) {
  InProcessGroup group(2);
  const std::vector<int> order{0, 1};
  std::vector<Image> images(2, Image(Image::Format::RGBA8, 64, 48));
  const StrategyRun run = runStrategy(*FindStrategy("binaryswap"), [&](int r) -> Communicator& { return group.At(r); },
                                      2, images, order, nullptr, Sparse::Off, Compress::Lz4);
  const std::size_t half = 64 * 24 * 4;  // each rank's dense message
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(group.At(r).MessagesSent(), 1u) << r;
    EXPECT_LT(group.At(r).BytesSent(), half / 50) << r;
  }
  EXPECT_EQ(std::memcmp(run.final.Data(), Image(Image::Format::RGBA8, 64, 48).Data(), half * 2), 0);
}

// Direct send's messages carry only the sender's own pixels, so its bytes
// follow from the format alone. Rank r's image is one opaque rectangle
// blob(r), narrower than the image, of A = |blob(r)| pixels; the message to
// rank k holds its part in strip k, c = |blob(r) ∩ strip k| pixels in
// rows(blob(r) ∩ strip k) rows (one run each), and costs the 4-byte header
// plus min(P·bpp, the sparse body) for a strip of P pixels:
//   rect: 16 + c·bpp,   rle: 8·rows + c·bpp.
// Summed over the n-1 strips: rect <= A·bpp + 20(n-1), rle <= A·bpp +
// 4(n-1) + 8·(the blob's rows), against off's (n-1)/n·xy·bpp.
TEST(StrategyOracle, sparseMessagesCostTheActivePixelsAndTheFormatsOverheadOnly) {
  constexpr int n = 4;
  constexpr unsigned w = 64, h = 48;
  const auto blob = [](int r) {
    return Region{4 + 8 * unsigned(r), 6 + 9 * unsigned(r), 10 + unsigned(r), 7 + 2 * unsigned(r)};
  };
  const auto intersect = [](const Region& a, const Region& b) {
    const unsigned x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
    const unsigned x1 = std::min(a.x + a.w, b.x + b.w), y1 = std::min(a.y + a.h, b.y + b.h);
    return x1 > x0 && y1 > y0 ? Region{x0, y0, x1 - x0, y1 - y0} : Region{};
  };
  const std::vector<int> order{2, 0, 3, 1};
  for (const auto format : {Image::Format::RGBA8, Image::Format::RGBA32F})
    for (const Sparse sparse : {Sparse::Off, Sparse::Rect, Sparse::Rle}) {
      const std::size_t bpp = BytesPerPixel(format);
      std::vector<Image> images;
      for (int r = 0; r < n; ++r) {
        Image image(format, w, h);
        const Region b = blob(r);
        for (unsigned y = b.y; y < b.y + b.h; ++y)
          for (unsigned x = b.x; x < b.x + b.w; ++x) image.Set(x, y, Color(0.25f, 0.5f, 0.75f, 1.0f));
        images.push_back(std::move(image));
      }
      InProcessGroup group(n);
      const StrategyRun run = runStrategy(
          *FindStrategy("directsend"), [&](int r) -> Communicator& { return group.At(r); }, n, images, order, nullptr,
          sparse);
      check(run.final, images, order, Content::BinaryAlpha, "sparse " + std::to_string(int(sparse)));
      for (int r = 0; r < n; ++r) {
        const std::size_t active = blob(r).Pixels();
        std::uint64_t expected = 0;
        for (int k = 0; k < n; ++k) {
          if (k == r) continue;
          const Region strip = StripRegion(unsigned(k), n, w, h);
          const Region part = intersect(blob(r), strip);
          const std::size_t dense = strip.Pixels() * bpp;
          const std::size_t body =
              sparse == Sparse::Rect ? 16 + part.Pixels() * bpp : 8 * std::size_t(part.h) + part.Pixels() * bpp;
          expected += sparse == Sparse::Off ? dense : 4 + std::min(dense, body);
        }
        EXPECT_EQ(group.At(r).BytesSent(), expected) << "rank " << r << " sparse " << int(sparse) << " bpp " << bpp;
        EXPECT_EQ(group.At(r).MessagesSent(), std::uint64_t(n - 1));
        const std::uint64_t bound = sparse == Sparse::Rect  ? active * bpp + 20 * (n - 1)
                                    : sparse == Sparse::Rle ? active * bpp + 4 * (n - 1) + 8 * blob(r).h
                                                            : std::uint64_t(n - 1) * w * h / n * bpp;
        EXPECT_LE(expected, bound) << "rank " << r << " sparse " << int(sparse);
        if (sparse == Sparse::Off) {
          EXPECT_EQ(expected, bound);
        }
      }
    }
  // Normal mode sends each rank's layer to the display: its blob's rectangle.
  Image image(Image::Format::RGBA8, w, h);
  image.Set(5, 7, Color(1.0f));
  image.Set(9, 8, Color(1.0f));
  InProcessGroup one(1);
  const std::vector<int> single{0};
  CompositeResult layer = CreateStrategy("normal")->Composite(
      image, CompositeContext{.comm = one.At(0), .order = single, .sparse = Sparse::Rect});
  ASSERT_EQ(layer.tiles.size(), 1u);
  EXPECT_EQ(layer.tiles[0].region, (Region{5, 7, 5, 2}));
  EXPECT_EQ(layer.tiles[0].layer, 0);
  EXPECT_EQ(layer.tiles[0].pixels.At(4, 1), Color(1.0f));
  EXPECT_TRUE(CreateStrategy("normal")
                  ->Composite(Image(Image::Format::RGBA8, w, h),
                              CompositeContext{.comm = one.At(0), .order = single, .sparse = Sparse::Rle})
                  .tiles.empty());
}

TEST(StrategyOracle, aBadOrderIsAUsageError) {
  InProcessGroup group(3);
  const auto strategy = CreateStrategy("pipeline");
  const std::vector<int> twice{0, 1, 1}, shorter{0, 1};
  try {
    strategy->Composite(Image(Image::Format::RGBA8, 1, 1), CompositeContext{group.At(0), twice});
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "aura::CompositingStrategy::Composite(): the order names rank 1 twice");
  }
  try {
    strategy->Composite(Image(Image::Format::RGBA8, 1, 1), CompositeContext{group.At(0), shorter});
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "aura::CompositingStrategy::Composite(): the order has 2 ranks, the world 3");
  }
}

// --- the communicators' frames -------------------------------------------------------

void framesKeepMessagesApart(Communicator& a, Communicator& b) {
  a.SetFrame(1);
  b.SetFrame(1);
  a.Send(1, 5, std::vector<std::byte>(3, std::byte{1}));  // never received: frame 1 is abandoned
  a.SetFrame(2);
  a.Send(1, 5, std::vector<std::byte>(2, std::byte{2}));
  // Let the frame-1 message arrive before the receiver moves on.
  std::this_thread::sleep_for(Ms(50));
  b.SetFrame(2);
  const auto got = b.Receive(0, 5);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], std::byte{2});
  a.SetFrame(3);
  a.Send(1, 5, std::vector<std::byte>(1));
  // The one receive that must time out gets a short timeout; every other
  // wait (connect, Welcome, the messages that do come) keeps the world's
  // generous one, so a slow (instrumented, loaded) run cannot miss them.
  const auto generous = b.Timeout();
  b.SetTimeout(Ms(100));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(b.Receive(0, 5), net::NetError);  // frame 3's message is not frame 2's
  EXPECT_GE(std::chrono::steady_clock::now() - t0, Ms(90));
  b.SetTimeout(generous);
  b.SetFrame(3);
  EXPECT_EQ(b.Receive(0, 5).size(), 1u);
  EXPECT_EQ(a.BytesSent(), 6u);
  EXPECT_EQ(b.BytesReceived(), 3u);
  EXPECT_EQ(b.MessagesReceived(), 2u);
}

TEST(StrategyOracle, messagesOfAnAbandonedFrameAreDroppedInProcess) {
  InProcessGroup group(2, Ms(5000));
  framesKeepMessagesApart(group.At(0), group.At(1));
}

TEST(StrategyOracle, messagesOfAnAbandonedFrameAreDroppedOverTcp) {
  TcpWorld world(2, Ms(5000));
  framesKeepMessagesApart(world.At(0), world.At(1));
}

}  // namespace
}  // namespace aura
