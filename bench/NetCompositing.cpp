// Aura's compositing alone over real links, for the emulated cluster
// (bench/cluster-net.sh): one process per rank on its own host, plus a
// display process, each given every address. The ranks composite real
// partial images (what `aura-launch --dump DIR` writes: DIR/rank<R>-
// frame_NNNN.png and DIR/order-frame_NNNN.txt) with a strategy over the
// TcpCommunicator, then send their tiles to the display as send_buffer does
// (one DisplayTiles payload each), which assembles the final image as
// aura-display does. A frame runs from the display's "go" to its assembled
// image, so it is the network's and the compositing's part of a session's
// frame, without the render that the slaves of this machine's two cores
// would spend seconds on. The display checks the last final image against
// the sequential back-to-front composite of the inputs and prints one line:
//   n=4 mode=binaryswap sparse=off compress=off median_ms=83.2 peer_bytes=786432 display_bytes=1048788 max_diff=0
// peer_bytes: the most one rank sent to its peers per frame; display_bytes:
// what the display received per frame (payloads).
//   aura-bench-netcomposite --hosts "A0 A1 ... An" (--rank R | --display) --images DIR --mode M
//                           [--sparse off|rect|rle] [--compress off|lz4|auto] [--frames 8] [--warmup 2] [--port 7710]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "aura/Error.h"
#include "aura/Image.h"
#include "RankOrder.h"
#include "core/cluster/FramePackets.h"
#include "core/compositing/CompositingStrategy.h"
#include "core/compositing/CpuCompositor.h"
#include "core/compositing/OverKernels.h"
#include "core/compositing/SwapPlan.h"
#include "core/compositing/TcpCommunicator.h"

namespace {

using aura::Image;
using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kReadyTag = 999, kGoTag = 1000, kTilesTag = 1001, kBytesTag = 1002;  // on the display link

struct Options {
  std::vector<std::string> hosts;  // rank i at hosts[i], the display at hosts[n]
  int rank = -1;
  bool display = false;
  std::string images;
  std::string mode = "binaryswap";
  std::string sparse = "off";
  std::string compress = "off";
  unsigned frames = 8, warmup = 2;
  std::uint16_t port = 7710;  // the ranks' communicator; the display link's is port + 1
};

int ranks(const Options& o) { return int(o.hosts.size()) - 1; }

std::string imagePath(const Options& o, const std::string& prefix) {
  return (std::filesystem::path(o.images) / (prefix + "-frame_0000")).string();
}

std::unique_ptr<aura::TcpCommunicator> connect(const Options& o, int rank, int size, std::uint16_t port) {
  aura::TcpCommunicator::Options options;
  options.listenAddress = o.hosts[std::size_t(rank)];
  options.port = port;
  options.token = "aura-bench-netcomposite";
  options.timeout = std::chrono::milliseconds(60000);
  auto comm = std::make_unique<aura::TcpCommunicator>(rank, size, options);
  std::vector<aura::Endpoint> peers;
  for (int r = 0; r < size; ++r) peers.push_back({o.hosts[std::size_t(r)], port});
  comm->SetPeers(std::move(peers));
  return comm;
}

std::vector<std::byte> u64(std::uint64_t v) {
  std::vector<std::byte> b(8);
  for (int i = 0; i < 8; ++i) b[std::size_t(i)] = std::byte(v >> (8 * i));
  return b;
}

std::uint64_t u64(const std::vector<std::byte>& b) {
  if (b.size() != 8) throw std::runtime_error("bad byte count message");
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t(b[std::size_t(i)]) << (8 * i);
  return v;
}

void runRank(const Options& o) {
  const int n = ranks(o);
  const Image mine = Image::ReadPng(imagePath(o, "rank" + std::to_string(o.rank)) + ".png");
  const std::vector<int> order = aura::bench::ReadRankOrder(imagePath(o, "order") + ".txt", n);
  const aura::SparseInfo* sparse = aura::FindSparse(o.sparse);
  if (!sparse) throw aura::UsageError("--sparse " + o.sparse + " (known: " + aura::SparseNames() + ")");
  const aura::CompressInfo* compress = aura::FindCompress(o.compress);
  if (!compress) throw aura::UsageError("--compress " + o.compress);
  const auto strategy = aura::CreateStrategy(o.mode);
  const aura::SwapPlan plan = aura::SwapPlanFromTree(order);
  auto comm = connect(o, o.rank, n, o.port);
  auto link = connect(o, o.rank, n + 1, std::uint16_t(o.port + 1));
  aura::LinkModel links;
  const aura::CompositeContext context{*comm, order, &plan, nullptr, {}, sparse->sparse, compress->compress, &links};
  link->Send(n, kReadyTag, {});  // both listen: the peers may connect (lazily, on their first send)
  for (std::uint64_t f = 1; f <= o.warmup + o.frames; ++f) {
    comm->SetFrame(f);
    link->SetFrame(f);
    link->Receive(n, kGoTag);
    if (f == o.warmup + 1) comm->ResetCounters();
    aura::CompositeResult result = strategy->Composite(mine, context);
    const aura::DisplayPiece piece{std::uint32_t(o.rank), std::uint32_t(n), mine.Width(), mine.Height(),
                                   Image::Format::RGBA8, std::move(result.tiles)};
    aura::net::Message tiles = compress->compress == aura::Compress::Auto
                                   ? aura::PackDisplayTilesAuto(piece, f, links, link->LinkRate(n))
                                   : aura::PackDisplayTiles(piece, f, compress->compress);
    // The type last (compress="auto" varies it per frame), where the display pops it.
    tiles.payload.push_back(std::byte(tiles.type));
    link->Send(n, kTilesTag, std::move(tiles.payload));
  }
  link->Send(n, kBytesTag, u64(comm->BytesSent() / o.frames));
  link->Receive(n, kGoTag);  // the display has everything: the links may close
}

Image sequentialComposite(const Options& o, const std::vector<int>& order) {
  Image result;
  for (const int r : order) {
    const Image in = Image::ReadPng(imagePath(o, "rank" + std::to_string(r)) + ".png");
    if (result.ByteSize() == 0) result = Image(Image::Format::RGBA8, in.Width(), in.Height());
    aura::OverFront(reinterpret_cast<std::uint8_t*>(result.Data()), reinterpret_cast<const std::uint8_t*>(in.Data()),
                    in.ByteSize() / 4);
  }
  return result;
}

void runDisplay(const Options& o) {
  const int n = ranks(o);
  const std::vector<int> order = aura::bench::ReadRankOrder(imagePath(o, "order") + ".txt", n);
  auto link = connect(o, n, n + 1, std::uint16_t(o.port + 1));
  std::cout << "listening" << std::endl;  // the ranks may start
  for (int r = 0; r < n; ++r) link->Receive(r, kReadyTag);
  std::vector<double> ms;
  Image final;
  for (std::uint64_t f = 1; f <= o.warmup + o.frames; ++f) {
    link->SetFrame(f);
    if (f == o.warmup + 1) link->ResetCounters();
    const auto start = Clock::now();
    for (int r = 0; r < n; ++r) link->Send(r, kGoTag, std::vector<std::byte>(1));
    std::vector<aura::Tile> tiles;
    unsigned width = 0, height = 0;
    for (int r = 0; r < n; ++r) {
      std::vector<std::byte> payload = link->Receive(r, kTilesTag);
      if (payload.empty()) throw std::runtime_error("rank " + std::to_string(r) + " sent no tiles message");
      const auto type = aura::net::MessageType(payload.back());
      payload.pop_back();
      const aura::net::Message message{type, f, std::move(payload)};
      aura::DisplayPiece piece = aura::UnpackDisplayTiles(message);
      width = piece.width;
      height = piece.height;
      for (aura::Tile& t : piece.tiles) tiles.push_back(std::move(t));
    }
    final = aura::AssembleFinalImage(width, height, Image::Format::RGBA8, tiles, aura::CpuCompositor());
    if (f > o.warmup) ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
  }
  const std::uint64_t displayBytes = link->BytesReceived() / o.frames;
  std::uint64_t peerBytes = 0;
  for (int r = 0; r < n; ++r) peerBytes = std::max(peerBytes, u64(link->Receive(r, kBytesTag)));
  for (int r = 0; r < n; ++r) link->Send(r, kGoTag, std::vector<std::byte>(1));
  const Image reference = sequentialComposite(o, order);
  unsigned worst = 0;
  const auto* p = reinterpret_cast<const std::uint8_t*>(final.Data());
  const auto* q = reinterpret_cast<const std::uint8_t*>(reference.Data());
  for (std::size_t i = 0; i < final.ByteSize(); ++i) worst = std::max(worst, unsigned(std::abs(int(p[i]) - int(q[i]))));
  std::sort(ms.begin(), ms.end());
  const double median = ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
  std::cout << "n=" << n << " mode=" << o.mode << " sparse=" << o.sparse << " compress=" << o.compress << " median_ms=" << median
            << " peer_bytes=" << peerBytes << " display_bytes=" << displayBytes << " max_diff=" << worst << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Aura's compositing alone over real links (bench/cluster-net.sh)"};
  Options o;
  std::string hosts;
  cli.add_option("--hosts", hosts, "the ranks' addresses, then the display's")->required();
  auto* rank = cli.add_option("--rank", o.rank, "this process's rank");
  cli.add_flag("--display", o.display, "this process is the display")->excludes(rank);
  cli.add_option("--images", o.images, "folder of rank<R>-frame_0000.png and order-frame_0000.txt")->required();
  cli.add_option("--mode", o.mode, "SortLast mode (not stencil)")->capture_default_str();
  cli.add_option("--sparse", o.sparse, "SortLast sparse")->capture_default_str();
  cli.add_option("--compress", o.compress, "SortLast compress")->capture_default_str();
  cli.add_option("--frames", o.frames, "timed frames")->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--warmup", o.warmup, "untimed frames before them")->capture_default_str();
  cli.add_option("--port", o.port, "the ranks' port (the display link: port + 1)")->capture_default_str();
  CLI11_PARSE(cli, argc, argv);
  std::istringstream words(hosts);
  for (std::string h; words >> h;) o.hosts.push_back(h);
  try {
    if (o.hosts.size() < 2) throw aura::UsageError("--hosts: at least one rank and the display");
    if (o.display) {
      runDisplay(o);
    } else {
      if (o.rank < 0 || o.rank >= ranks(o)) throw aura::UsageError("--rank: 0.." + std::to_string(ranks(o) - 1));
      runRank(o);
    }
  } catch (const std::exception& e) {
    std::cerr << "aura-bench-netcomposite: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
