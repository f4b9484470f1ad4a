// send_buffer on the ranks of a loopback session, sending to a display
// server in this process: what the display writes is what the ranks'
// images composite to in the session's visibility order.
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <thread>

#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/Image.h"
#include "aura/Scene.h"
#include "aura/Viewport.h"
#include "aura/sdk/Frame.h"
#include "displayserver/DisplayServer.h"
#include "support/LoopbackCluster.h"
#include "support/TestSupport.h"

namespace aura {
namespace {

constexpr unsigned kW = 8, kH = 4;  // test::LoopbackConfig()'s Display size

Config sendConfig(const Config& cluster, const std::string& mode, const std::string& display) {
  Config config = cluster;
  config.sortLast.mode = mode;
  config.server.display = SplitHostPort(display);  // "": none
  config.viewports = {ViewportConfig{"slave", {ProcessorConfig{"send_buffer", {}, "test.cfg", 6}}, 0}};
  return config;
}

// A display server on its own thread, writing frames into a test folder.
class DisplayThread {
 public:
  DisplayThread(const Config& config, const std::string& name, unsigned ranks)
      : dir_(test::TempDir("send-buffer-" + name)),
        server_(config, DisplayServerOptions{0, dir_ + "/frame_%04d.png", ranks, std::nullopt}),
        thread_([this] { server_.Run(); }) {}
  ~DisplayThread() {
    server_.Stop();
    thread_.join();
  }
  std::string Address() const { return server_.Address(); }
  // The frame once the display has written it (an empty image after 10 s).
  Image Shown(std::uint64_t number, std::uint64_t presented) const {
    const auto start = std::chrono::steady_clock::now();
    while (server_.FramesPresented() < presented && test::Since(start) < std::chrono::seconds(10))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (server_.FramesPresented() < presented) return Image();
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%04d.png", int(number));
    return Image::ReadPng(dir_ + name);
  }

 private:
  std::string dir_;
  DisplayServer server_;
  std::thread thread_;
};

Image uniform(const Color& c) {
  Image image(Image::Format::RGBA8, kW, kH);
  for (unsigned y = 0; y < kH; ++y)
    for (unsigned x = 0; x < kW; ++x) image.Set(x, y, c);
  return image;
}

void send(Environment& env, std::uint64_t number, Image image) {
  Scene scene;
  Frame frame{scene, env, env.Target()};
  frame.number = number;
  frame.image = std::move(image);  // as opengl and a read-back leave it
  env.GetViewport().Run(frame);
}

void expectPixel(const Image& image, unsigned x, unsigned y, const Color& expected) {
  const Color got = image.At(x, y);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(got[i], expected[i], 1.5 / 255) << "pixel (" << x << ", " << y << ") channel " << i;
}

TEST(SendBufferProcessor, aSingleRankSendsItsWholeImageToTheDisplay) {
  test::LoopbackCluster cluster(1, test::LoopbackConfig());
  const auto master = cluster.ConnectMaster();
  DisplayThread display(cluster.GetConfig(), "single", 1);
  ClusterSession& session = cluster.Session(0);
  Environment env(sendConfig(cluster.GetConfig(), "normal", display.Address()), "slave", &session);
  Image image = uniform(Color(0.0f));
  image.Set(1, 2, Color(1, 0, 0, 1));
  image.Set(7, 0, Color(0, 0.6f, 0, 0.6f));
  session.SetVisibility({0});
  send(env, 0, image);
  const Image shown = display.Shown(0, 1);
  ASSERT_EQ(shown.Width(), kW);
  EXPECT_EQ(test::Compare(shown, image).max, 0.0) << test::Compare(shown, image).Where();
}

// Two ranks with binary swap: rank 0 is translucent red on the left half
// only, rank 1 translucent blue everywhere; premultiplied "over" in the
// visibility order, the front one first.
TEST(SendBufferProcessor, twoRanksCompositeInTheVisibilityOrder) {
  test::LoopbackCluster cluster(2, test::LoopbackConfig());
  const auto master = cluster.ConnectMaster();
  DisplayThread display(cluster.GetConfig(), "two", 2);
  std::unique_ptr<Environment> env[2];
  for (unsigned r = 0; r < 2; ++r)
    env[r] = std::make_unique<Environment>(sendConfig(cluster.GetConfig(), "binaryswap", display.Address()), "slave",
                                           &cluster.Session(r));
  const Color red(0.4f, 0, 0, 0.4f), blue(0, 0, 0.6f, 0.6f);
  Image left = uniform(Color(0.0f));
  for (unsigned y = 0; y < kH; ++y)
    for (unsigned x = 0; x < kW / 2; ++x) left.Set(x, y, red);
  const Image images[2] = {left, uniform(blue)};
  const auto over = [](const Color& front, const Color& back) { return front + (1.0f - front.a) * back; };

  const struct {
    std::vector<unsigned> order;  // back to front
    Color leftHalf;
  } cases[] = {{{1, 0}, over(red, blue)}, {{0, 1}, over(blue, red)}};
  std::uint64_t number = 0;
  for (const auto& c : cases) {
    SCOPED_TRACE("order " + std::to_string(c.order[0]) + " " + std::to_string(c.order[1]));
    for (unsigned r = 0; r < 2; ++r) cluster.Session(r).SetVisibility(c.order);
    // The ranks exchange halves with each other, so both run at once.
    auto rank1 = std::async(std::launch::async, [&] { send(*env[1], number, images[1]); });
    send(*env[0], number, images[0]);
    rank1.get();
    const Image shown = display.Shown(number, number + 1);
    ASSERT_EQ(shown.Width(), kW);
    for (unsigned y = 0; y < kH; ++y) {
      expectPixel(shown, 0, y, c.leftHalf);
      expectPixel(shown, kW / 2 - 1, y, c.leftHalf);
      expectPixel(shown, kW / 2, y, blue);
      expectPixel(shown, kW - 1, y, blue);
    }
    ++number;
  }
}

TEST(SendBufferProcessor, withoutAVisibilityOrderIsAUsageError) {
  test::LoopbackCluster cluster(1, test::LoopbackConfig());
  const auto master = cluster.ConnectMaster();
  DisplayThread display(cluster.GetConfig(), "no-order", 1);
  Environment env(sendConfig(cluster.GetConfig(), "normal", display.Address()), "slave", &cluster.Session(0));
  EXPECT_EQ(test::ErrorOf<UsageError>([&] { send(env, 0, uniform(Color(1.0f))); }),
            "aura::SendBufferProcessor: no visibility order (put sort_last before opengl)");
}

TEST(SendBufferProcessor, withoutADisplayIsAConfigError) {
  test::LoopbackCluster cluster(1, test::LoopbackConfig());
  const auto master = cluster.ConnectMaster();
  const Config config = sendConfig(cluster.GetConfig(), "normal", "");
  EXPECT_EQ(test::ErrorOf<ConfigError>([&] { Environment env(config, "slave", &cluster.Session(0)); }),
            "test.cfg:0: Server.display: the host:port of aura-display, which send_buffer sends pixels to "
            "(aura-launch --display sets it)");
}

TEST(SendBufferProcessor, anUnknownModeIsAConfigError) {
  test::LoopbackCluster cluster(1, test::LoopbackConfig());
  const auto master = cluster.ConnectMaster();
  const Config config = sendConfig(cluster.GetConfig(), "radixk", "127.0.0.1:1");
  EXPECT_EQ(test::ErrorOf<ConfigError>([&] { Environment env(config, "slave", &cluster.Session(0)); }),
            "test.cfg:0: SortLast.mode: bad value \"radixk\" (expected one of the strategies send_buffer "
            "composites with: normal, binaryswap, directsend, pipeline, stencil)");
}

TEST(SendBufferProcessor, outsideASlaveChainIsAConfigError) {
  Config config = test::LoopbackConfig();
  config.viewports = {ViewportConfig{"default", {ProcessorConfig{"send_buffer", {}, "test.cfg", 6}}, 0}};
  EXPECT_EQ(test::ErrorOf<ConfigError>([&] { Environment env(config, "default"); }),
            "test.cfg:6: send_buffer.name: bad value \"send_buffer\" (expected a slave chain: send_buffer runs "
            "only in aura-slave)");
}

}  // namespace
}  // namespace aura
