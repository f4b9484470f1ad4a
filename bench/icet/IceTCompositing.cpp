// Sort-last compositing, IceT against Aura's strategies, on the same partial
// images: one RGBA8 image per rank (e.g. the slaves' bricks that
// `aura-launch --dump DIR` writes as DIR/rank<R>-frame_NNNN.png, with the
// visibility order in DIR/order-frame_NNNN.txt). Run it under mpirun, one
// process per rank:
//   mpirun -np 4 --mca pml ob1 --mca btl vader,self build/bench/aura-bench-icet --images DIR --csv out.csv
// IceT composites over MPI (ordered blending, one tile displayed on rank 0,
// each of its strategies). Aura's strategies run in the same processes over
// their own TcpCommunicator on loopback (MPI only starts the processes and
// tells each rank the others' ports) and over the MpiCommunicator, on the
// MPI transport IceT has (their frames are bracketed by a barrier over that
// communicator, IceT's by MPI_Barrier).
// A frame's time is the slowest rank's, from the barrier to the end of its
// part; the table gives the median over --frames frames after --warmup.
// Two results are timed: the final image on rank 0 (IceT collects its
// pieces, ICET_COLLECT_IMAGES; Aura's ranks send their tiles to rank 0,
// which assembles them as the display server would) and tiles only (IceT
// without collecting; Aura's Composite() alone). Every final image is
// compared with the sequential back-to-front composite of the inputs, and
// Aura's with each of IceT's.
// bench/README.md has the tables and the commands.
#include <IceT.h>
#include <IceTMPI.h>
#include <mpi.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "aura/Error.h"
#include "aura/Image.h"
#include "../RankOrder.h"
#include "core/base/Allocator.h"
#include "core/compositing/CompositingStrategy.h"
#include "core/compositing/CpuCompositor.h"
#include "core/compositing/OverKernels.h"
#include "core/compositing/SwapPlan.h"
#include "core/compositing/MpiCommunicator.h"
#include "core/compositing/TcpCommunicator.h"
#include "displayserver/FrameAssembly.h"

namespace {

using aura::Image;

constexpr std::uint32_t kGatherTag = 1000;  // above the strategies' own tags

struct Options {
  std::string images;
  unsigned frame = 0;
  unsigned frames = 25;
  unsigned warmup = 3;
  std::string csv;
  std::string out;
  std::string transport = "default";
  std::vector<std::string> auraTransports{"tcp", "mpi"};  // Aura's transports to time
  std::vector<std::string> sparse{"off"};                 // the SortLast sparse forms Aura's strategies use
};

struct IceTConfig {
  const char* name;
  IceTEnum strategy;
  IceTEnum singleImage;
};

// Single tile: the multi-tile strategies other than DIRECT reduce to the
// single-image strategy they are given.
constexpr IceTConfig kIceTConfigs[] = {
    {"direct", ICET_STRATEGY_DIRECT, ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC},
    {"sequential+bswap", ICET_STRATEGY_SEQUENTIAL, ICET_SINGLE_IMAGE_STRATEGY_BSWAP},
    {"sequential+radixk", ICET_STRATEGY_SEQUENTIAL, ICET_SINGLE_IMAGE_STRATEGY_RADIXK},
    {"sequential+tree", ICET_STRATEGY_SEQUENTIAL, ICET_SINGLE_IMAGE_STRATEGY_TREE},
    {"sequential+automatic", ICET_STRATEGY_SEQUENTIAL, ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC},
    {"reduce+automatic", ICET_STRATEGY_REDUCE, ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC},
};

int worldRank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int worldSize() {
  int n = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

std::string framePath(const Options& o, const std::string& prefix) {
  char name[64];
  std::snprintf(name, sizeof name, "%s-frame_%04u", prefix.c_str(), o.frame);
  return (std::filesystem::path(o.images) / name).string();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// How the ranks line up around a timed frame. IceT's: MPI. Aura's: its own
// TcpCommunicator, which waits without spinning; Open MPI's waits poll and,
// with more ranks than cores, would take the cores from the ranks still
// compositing over TCP.
struct Sync {
  std::function<void()> barrier;
  std::function<double(double)> slowest;  // the largest of every rank's value, on rank 0
};

Sync mpiSync() {
  return {[] { MPI_Barrier(MPI_COMM_WORLD); },
          [](double mine) {
            double slowest = 0.0;
            MPI_Reduce(&mine, &slowest, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
            return slowest;
          }};
}

constexpr std::uint32_t kSyncTag = 1001;

// Every rank sends `mine` to rank 0; rank 0 answers each once it has them all.
double gatherMax(aura::Communicator& comm, double mine) {
  if (comm.Rank() != 0) {
    std::vector<std::byte> bytes(sizeof mine);
    std::memcpy(bytes.data(), &mine, sizeof mine);
    comm.Send(0, kSyncTag, std::move(bytes));
    comm.Receive(0, kSyncTag);
    return mine;
  }
  double slowest = mine;
  for (int r = 1; r < comm.Size(); ++r) {
    const std::vector<std::byte> bytes = comm.Receive(r, kSyncTag);
    if (bytes.size() != sizeof mine) throw std::runtime_error("sync message of rank " + std::to_string(r));
    double theirs = 0.0;
    std::memcpy(&theirs, bytes.data(), sizeof theirs);
    slowest = std::max(slowest, theirs);
  }
  for (int r = 1; r < comm.Size(); ++r) comm.Send(r, kSyncTag, std::vector<std::byte>(1));
  return slowest;
}

Sync auraSync(aura::Communicator& comm) {
  return {[&comm] { gatherMax(comm, 0.0); }, [&comm](double mine) { return gatherMax(comm, mine); }};
}

// Times warmup + frames frames: prepare() untimed, then run() from a barrier;
// returns the slowest rank's milliseconds per timed frame (on rank 0).
std::vector<double> timeFrames(const Options& o, const Sync& sync, const std::function<void()>& prepare,
                               const std::function<void()>& run) {
  std::vector<double> ms;
  for (unsigned f = 0; f < o.warmup + o.frames; ++f) {
    prepare();
    sync.barrier();
    const double start = MPI_Wtime();
    run();
    const double slowest = sync.slowest(MPI_Wtime() - start);
    if (f >= o.warmup) ms.push_back(1000.0 * slowest);
  }
  return ms;
}

unsigned maxDifference(const Image& a, const Image& b) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(a.Data());
  const auto* q = reinterpret_cast<const std::uint8_t*>(b.Data());
  unsigned worst = 0;
  for (std::size_t i = 0; i < a.ByteSize(); ++i) worst = std::max(worst, unsigned(std::abs(int(p[i]) - int(q[i]))));
  return worst;
}

class Report {
 public:
  Report(const Options& o, unsigned width, unsigned height, Image reference)
      : o_(o), width_(width), height_(height), reference_(std::move(reference)) {}

  // One CSV row; `final` is the image on rank 0 (null for tiles only). IceT's
  // final images are kept: each of Aura's is compared with all of them.
  void Add(const std::string& library, const std::string& strategy, const std::string& detail,
           const std::vector<double>& ms, const Image* final) {
    if (worldRank() != 0) return;
    std::string diff, diffIceT;
    if (final) {
      diff = std::to_string(maxDifference(*final, reference_));
      if (library == "icet") {
        icetFinals_.push_back(*final);
      } else if (!icetFinals_.empty()) {
        unsigned worst = 0;
        for (const Image& i : icetFinals_) worst = std::max(worst, maxDifference(*final, i));
        diffIceT = std::to_string(worst);
      }
      if (!o_.out.empty()) final->WritePng((std::filesystem::path(o_.out) / (library + "-" + strategy + ".png")).string());
    }
    const bool header = !std::filesystem::exists(o_.csv);
    std::ofstream csv(o_.csv, std::ios::app);
    if (header) csv << "ranks,width,height,transport,library,strategy,detail,result,median_ms,frames,max_diff,max_diff_icet\n";
    csv << worldSize() << "," << width_ << "," << height_ << "," << o_.transport << "," << library << ","
        << strategy << ",\"" << detail << "\"," << (final ? "image" : "tiles") << "," << median(ms) << ","
        << ms.size() << "," << diff << "," << diffIceT << "\n";
    std::cout << "n=" << worldSize() << " " << width_ << "x" << height_ << " " << library << " " << strategy << " ("
              << (final ? "image on rank 0" : "tiles") << "): median " << median(ms) << " ms"
              << (final ? ", max diff from sequential " + diff + "/255" : "")
              << (diffIceT.empty() ? "" : ", from IceT's " + diffIceT + "/255") << "\n";
  }

 private:
  const Options& o_;
  unsigned width_, height_;
  Image reference_;
  std::vector<Image> icetFinals_;
};

// Rank 0: the inputs composited back to front, one after the other.
Image sequentialComposite(const Image& mine, const std::vector<int>& order) {
  const int n = worldSize();
  std::vector<std::byte> all(worldRank() == 0 ? mine.ByteSize() * std::size_t(n) : 0);
  MPI_Gather(mine.Data(), int(mine.ByteSize()), MPI_BYTE, all.data(), int(mine.ByteSize()), MPI_BYTE, 0,
             MPI_COMM_WORLD);
  Image result(Image::Format::RGBA8, mine.Width(), mine.Height());
  if (worldRank() != 0) return result;
  const std::size_t bytes = mine.ByteSize(), pixels = bytes / 4;
  for (const int r : order)
    aura::OverFront(reinterpret_cast<std::uint8_t*>(result.Data()),
                    reinterpret_cast<const std::uint8_t*>(all.data() + bytes * std::size_t(r)), pixels);
  return result;
}

void runIceT(const Options& o, const Image& mine, const std::vector<int>& order, Report& report) {
  const IceTCommunicator comm = icetCreateMPICommunicator(MPI_COMM_WORLD);
  const IceTContext context = icetCreateContext(comm);
  icetDiagnostics(ICET_DIAG_ERRORS | ICET_DIAG_ALL_NODES);
  icetResetTiles();
  icetAddTile(0, 0, IceTInt(mine.Width()), IceTInt(mine.Height()), 0);
  icetSetColorFormat(ICET_IMAGE_COLOR_RGBA_UBYTE);
  icetSetDepthFormat(ICET_IMAGE_DEPTH_NONE);
  icetCompositeMode(ICET_COMPOSITE_MODE_BLEND);
  icetEnable(ICET_ORDERED_COMPOSITE);
  // IceT wants the ranks front to back.
  const std::vector<IceTInt> frontToBack(order.rbegin(), order.rend());
  icetCompositeOrder(frontToBack.data());
  IceTInt magicK = 0;
  icetGetIntegerv(ICET_MAGIC_K, &magicK);
  const IceTFloat black[4] = {0, 0, 0, 0};

  for (const IceTConfig& c : kIceTConfigs) {
    icetStrategy(c.strategy);
    icetSingleImageStrategy(c.singleImage);
    IceTBoolean ordered = ICET_FALSE;
    icetGetBooleanv(ICET_STRATEGY_SUPPORTS_ORDERING, &ordered);
    if (!ordered) {
      if (worldRank() == 0) std::cout << "IceT " << c.name << ": no ordered compositing, skipped\n";
      continue;
    }
    std::string detail = std::string(icetGetStrategyName()) + " / " + icetGetSingleImageStrategyName();
    if (c.singleImage == ICET_SINGLE_IMAGE_STRATEGY_RADIXK) detail += " (k=" + std::to_string(magicK) + ")";
    for (const bool collect : {true, false}) {
      collect ? icetEnable(ICET_COLLECT_IMAGES) : icetDisable(ICET_COLLECT_IMAGES);
      IceTImage result = icetImageNull();
      const auto ms = timeFrames(o, mpiSync(), [] {}, [&] {
        result = icetCompositeImage(mine.Data(), nullptr, nullptr, nullptr, nullptr, black);
      });
      if (icetGetError() != ICET_NO_ERROR) throw std::runtime_error(std::string("IceT ") + c.name + " failed");
      Image final(Image::Format::RGBA8, mine.Width(), mine.Height());
      if (collect && worldRank() == 0)
        icetImageCopyColorub(result, reinterpret_cast<IceTUByte*>(final.Data()), ICET_IMAGE_COLOR_RGBA_UBYTE);
      report.Add("icet", c.name, detail, ms, collect ? &final : nullptr);
    }
  }
  icetDestroyContext(context);
  icetDestroyMPICommunicator(comm);
}

// Every rank sends its tiles to rank 0 as send_buffer sends them to the
// display (one DisplayTiles payload); rank 0 assembles the final image.
Image gatherTiles(aura::Communicator& comm, aura::CompositeResult result, unsigned width, unsigned height) {
  aura::DisplayPiece piece{std::uint32_t(comm.Rank()), std::uint32_t(comm.Size()), width, height,
                           Image::Format::RGBA8, std::move(result.tiles)};
  if (comm.Rank() != 0) {
    comm.Send(0, kGatherTag, aura::PackDisplayTiles(piece, comm.Frame()).payload);
    return {};
  }
  std::vector<aura::Tile> tiles = std::move(piece.tiles);
  for (int r = 1; r < comm.Size(); ++r) {
    const aura::net::Message message{aura::net::MessageType::DisplayTiles, comm.Frame(), comm.Receive(r, kGatherTag)};
    for (aura::Tile& t : aura::UnpackDisplayTiles(message).tiles) tiles.push_back(std::move(t));
  }
  return aura::AssembleFinalImage(width, height, Image::Format::RGBA8, tiles, aura::CpuCompositor());
}

// Aura's strategies over `comm` with the sparse form `form`; `library` names
// the transport in the CSV, "+form" the form unless it is off.
void runAura(const Options& o, aura::Communicator& comm, const std::string& library, const std::string& form,
             const Image& mine, const std::vector<int>& order, Report& report) {
  // The k-d tree's pairing when the order comes from it (the bsp order does), else one from the order.
  aura::SwapPlan plan;
  std::string planName = "tree plan";
  try {
    plan = aura::SwapPlanFromTree(order);
  } catch (const aura::UsageError&) {
    plan = aura::SwapPlanFromOrder(order);
    planName = "order plan";
  }
  const aura::CompositeContext context{comm, order, &plan, nullptr, {}, aura::FindSparse(form)->sparse};
  const std::string label = form == "off" ? library : library + "+" + form;
  for (const aura::StrategyInfo& info : aura::Strategies()) {
    if (info.needsDepth) continue;  // colour + depth: not a blending strategy
    const auto strategy = info.create();
    for (const bool gather : {true, false}) {
      Image work;
      Image final;
      const auto ms = timeFrames(
          o, auraSync(comm),
          [&] {
            comm.SetFrame(comm.Frame() + 1);
            work = mine;
          },
          [&] {
            aura::CompositeResult result = strategy->Composite(std::move(work), context);
            if (gather) final = gatherTiles(comm, std::move(result), mine.Width(), mine.Height());
          });
      report.Add(label, std::string(info.name), info.usesSwapPlan ? planName : "", ms, gather ? &final : nullptr);
    }
  }
}

void runAuraTcp(const Options& o, const Image& mine, const std::vector<int>& order, Report& report) {
  aura::TcpCommunicator::Options options;
  options.token = "aura-bench-icet";
  options.timeout = std::chrono::milliseconds(60000);  // eight ranks on two cores can stall for a while
  aura::TcpCommunicator comm(worldRank(), worldSize(), options);
  const int port = comm.Port();
  std::vector<int> ports(static_cast<std::size_t>(worldSize()));
  MPI_Allgather(&port, 1, MPI_INT, ports.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::vector<aura::Endpoint> peers;
  for (const int p : ports) peers.push_back({"127.0.0.1", std::uint16_t(p)});
  comm.SetPeers(std::move(peers));
  for (const std::string& form : o.sparse) runAura(o, comm, "aura", form, mine, order, report);
}

// Over the MpiCommunicator: the same MPI transport as IceT's run.
void runAuraMpi(const Options& o, const Image& mine, const std::vector<int>& order, Report& report) {
  aura::MpiCommunicator comm(worldRank(), worldSize(), {std::chrono::milliseconds(60000), 512u << 20});
  for (const std::string& form : o.sparse) runAura(o, comm, "aura-mpi", form, mine, order, report);
}

int run(const Options& o) {
  const int n = worldSize();
  const Image mine = Image::ReadPng(framePath(o, "rank" + std::to_string(worldRank())) + ".png");
  if (mine.GetFormat() != Image::Format::RGBA8) throw aura::FileError("expected RGBA8 images");
  unsigned size[2] = {mine.Width(), mine.Height()}, lo[2], hi[2];
  MPI_Allreduce(size, lo, 2, MPI_UNSIGNED, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(size, hi, 2, MPI_UNSIGNED, MPI_MAX, MPI_COMM_WORLD);
  if (lo[0] != hi[0] || lo[1] != hi[1]) throw aura::FileError(o.images + ": the ranks' images differ in size");
  const std::vector<int> order = aura::bench::ReadRankOrder(framePath(o, "order") + ".txt", n);
  if (!o.out.empty() && worldRank() == 0) std::filesystem::create_directories(o.out);

  Image reference = sequentialComposite(mine, order);
  if (!o.out.empty() && worldRank() == 0) reference.WritePng((std::filesystem::path(o.out) / "sequential.png").string());
  Report report(o, mine.Width(), mine.Height(), std::move(reference));
  runIceT(o, mine, order, report);
  for (const std::string& transport : o.auraTransports) {
    if (transport == "tcp") runAuraTcp(o, mine, order, report);
    else runAuraMpi(o, mine, order, report);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  aura::KeepFrameBuffersMapped();  // as aura-slave and aura-display do
  MPI_Init(&argc, &argv);
  CLI::App cli{"Composites one partial image per MPI rank with IceT and with Aura's strategies; times both.",
               "aura-bench-icet"};
  Options o;
  cli.add_option("--images", o.images, "folder of rank<R>-frame_NNNN.png and order-frame_NNNN.txt (aura-launch --dump)")
      ->required();
  cli.add_option("--frame", o.frame, "which dumped frame NNNN")->capture_default_str();
  cli.add_option("--frames", o.frames, "timed frames")->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--warmup", o.warmup, "untimed frames before them")->capture_default_str();
  cli.add_option("--csv", o.csv, "append the results here (header if new)")->required();
  cli.add_option("--out", o.out, "write the final images (rank 0) to this folder");
  cli.add_option("--transport", o.transport, "label of the MPI transport for the CSV (e.g. vader, tcp)")
      ->capture_default_str();
  cli.add_option("--aura", o.auraTransports, "Aura's transports to time: tcp (its own, loopback), mpi (MpiCommunicator); none: IceT only")
      ->check(CLI::IsMember({"tcp", "mpi"}))
      ->expected(0, 2)
      ->capture_default_str();
  cli.add_option("--sparse", o.sparse, "the sparse forms (SortLast sparse) Aura's strategies use: off, rect, rle")
      ->check(CLI::IsMember({"off", "rect", "rle"}))
      ->capture_default_str();
  int status = 0;
  try {
    cli.parse(argc, argv);
    status = run(o);
  } catch (const CLI::ParseError& e) {
    status = worldRank() == 0 ? cli.exit(e) : 1;
  } catch (const std::exception& e) {
    std::cerr << "aura-bench-icet: rank " << worldRank() << ": error: " << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return status;
}
