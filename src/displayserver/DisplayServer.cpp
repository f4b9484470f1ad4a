#include "displayserver/DisplayServer.h"

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>
#include <set>
#include <system_error>

#include "aura/Config.h"
#include "aura/Error.h"
#include "core/cluster/ConnectAs.h"
#include "core/cluster/FramePackets.h"
#include "core/io/Screenshot.h"
#include "core/perf/PerformanceMonitor.h"
#include "core/net/Server.h"
#include "displayserver/BrowserViewer.h"
#include "displayserver/DisplayCompositing.h"
#include "displayserver/FrameAssembly.h"
#include "displayserver/LatencyLog.h"
#include "displayserver/Ticker.h"
#include "displayserver/WindowViewer.h"

namespace aura {
namespace {

using Ms = std::chrono::milliseconds;

// Acknowledgements kept for a master that has not connected yet; beyond
// this the oldest are dropped (a master that late has lost its pacing anyway).
constexpr std::size_t kMaxQueuedAcks = 1024;
// Frames kept that the master asked a screenshot of.
constexpr std::size_t kMaxScreenshots = 64;

net::ServerOptions serverOptions(const Config& config, std::uint16_t port, PerformanceMonitor& performance) {
  net::ServerOptions o;
  o.address = config.server.bind;
  o.port = port;
  o.self = HelloAs(config, net::Role::Display, "aura-display");
  o.accepts = {net::Role::Slave, net::Role::Master};
  o.timeout = Ms(config.server.timeoutMs);
  o.maxPayload = config.server.maxMessageBytes;
  o.maxSessions = config.server.maxConnections;
  // Slaves send a piece every frame; the master only listens for FrameDone.
  o.idleTimeout = Ms(config.server.idleTimeoutMs);
  o.idleExempt = {net::Role::Master};
  o.tls = TlsOf(config);
  // The master's link is read at both ends: a frozen master is named by its
  // silence, whatever a frame takes. A slave's is only written: a silent
  // slave is named by the frame it leaves unfinished.
  o.heartbeat = {net::Role::Master};
  o.logPrefix = "aura-display: ";
  if (performance.Enabled()) o.monitor = &performance;
  return o;
}

// With a window the tick also polls its events. Input wakes it at once
// (Ticker); this catches what Xlib read into its queue behind the socket.
constexpr Ms kWindowTick{8};

}  // namespace

struct DisplayServer::Impl {
  Impl(const Config& config, DisplayServerOptions options)
      : pattern(options.output.empty() ? config.display.output : options.output),
        writePngs((!options.http && config.display.mode != "window") || !options.output.empty()),
        gl(config),
        assembly(AssemblyOptions(config, options.expect, gl)),
        timeout(config.server.timeoutMs),
        maxMessageBytes(config.server.maxMessageBytes),
        tick(config.display.mode == "window" ? kWindowTick
                                              : std::clamp(Ms(config.server.timeoutMs / 10), Ms(10), Ms(200))),
        performance(config.performance, "display"),
        server(serverOptions(config, options.port, performance),
               net::ServerHandlers{
                   [this](const net::SessionPtr& s) { onOpened(s); },
                   [this](const net::SessionPtr& s, net::Message m) { onMessage(s, std::move(m)); },
                   [this](const net::SessionPtr& s, const std::string& reason) { onClosed(s, reason); },
               }) {
    if (config.display.mode == "window") window = std::make_unique<WindowViewer>(config, gl.context.get());
    if (!options.http) return;
    BrowserViewerOptions o;
    o.address = config.server.bind;
    o.port = *options.http;
    o.token = config.server.token;
    o.timeout = Ms(config.server.timeoutMs);
    o.steering = !window;  // the window steers; browsers watch it
    viewer = std::make_unique<BrowserViewer>(
        o, [this](std::vector<InputEvent> events) { SendInputLater(std::move(events)); },
        [this](const std::string& line) { server.Log(line); });
  }

  void SendInputLater(std::vector<InputEvent> events) {
    server.Post([this, events = std::move(events)]() mutable { sendInput(std::move(events)); });
  }

  // Everything below runs on the server thread.
  void onOpened(const net::SessionPtr& session) {
    if (session->PeerHello().role == net::Role::Slave) slaves.insert(session.get());
    if (session->PeerHello().role != net::Role::Master) return;
    if (master && master->IsOpen()) return reject(session, "a master is already connected");
    master = session;
    while (!pendingAcks.empty()) {
      master->Send(PackFrameDone({}, pendingAcks.front()));
      pendingAcks.pop_front();
    }
  }

  void onMessage(const net::SessionPtr& session, net::Message m) {
    const net::Role role = session->PeerHello().role;
    if (m.type == net::MessageType::FrameInput && role == net::Role::Master) return onFrameInput(session, m);
    if (m.type == net::MessageType::Screenshot && role == net::Role::Master) return onScreenshot(session, m);
    const bool tiles = m.type == net::MessageType::DisplayTiles || m.type == net::MessageType::DisplayTilesLz4;
    if (!tiles || role != net::Role::Slave)
      return reject(session, "unexpected " + net::TypeName(m.type) + " message from a " + net::RoleName(role) +
                                 " (the display takes DisplayTiles from slaves, FrameInput and Screenshot from the "
                                 "master)");
    // The display's frame runs from the first piece to a present, then from
    // one present to the next.
    if (!performance.InFrame()) performance.BeginFrame();
    FrameAssembly::Result result;
    try {
      DisplayPiece piece;
      {
        const PerfScope scope(&performance, "receive");
        piece = UnpackDisplayTiles(m, maxMessageBytes);
      }
      // Remembered only once the assembly has checked the piece: a rejected
      // one must not size the missing-ranks report when its session closes.
      const std::uint32_t rank = piece.rank, world = piece.worldSize;
      {
        const PerfScope scope(&performance, "compose");
        result = assembly.Add(m.frame, std::move(piece), FrameAssembly::Clock::now());
      }
      rankOf[session.get()] = rank;
      worldSize = world;
    } catch (const DecodeError& e) {
      return reject(session, e.what());
    }
    if (result.status == FrameAssembly::Status::Late)
      server.Log(session->Describe() + ": frame " + std::to_string(m.frame) +
                 " arrived after the frame was dropped; ignored");
    if (result.status != FrameAssembly::Status::Complete) return;
    {
      const PerfScope scope(&performance, "present");
      present(m.frame, result.image);
    }
    performance.EndFrame(m.frame);
    performance.BeginFrame();
  }

  // The master names the display's events that a frame applies.
  void onFrameInput(const net::SessionPtr& session, const net::Message& m) {
    try {
      latency.Applies(m.frame, UnpackFrameInput(m));
    } catch (const DecodeError& e) {
      reject(session, e.what());
    }
  }

  // Sent before the frame's SceneUpdate, so before any rank delivers it.
  void onScreenshot(const net::SessionPtr& session, const net::Message& m) {
    if (!m.payload.empty()) return reject(session, "malformed Screenshot message: a payload of " +
                                                       std::to_string(m.payload.size()) + " bytes (expected none)");
    if (m.frame < nextFrame)
      return server.Log("screenshot: frame " + std::to_string(m.frame) + " was shown already; none written");
    screenshots.insert(m.frame);
    if (screenshots.size() > kMaxScreenshots) screenshots.erase(screenshots.begin());
  }

  // Input taken at this display (window, browser viewer), for the master.
  void sendInput(std::vector<InputEvent> events) {
    if (!master || !master->IsOpen() || events.empty()) return;
    for (std::size_t i = 0; i < events.size(); i += kMaxDisplayInputEvents) {
      const auto first = events.begin() + std::ptrdiff_t(i);
      const auto last = events.begin() + std::ptrdiff_t(std::min(events.size(), i + kMaxDisplayInputEvents));
      master->Send(PackDisplayInput(std::vector<InputEvent>(first, last)));
    }
  }

  void onClosed(const net::SessionPtr& session, const std::string& reason) {
    if (session->PeerHello().role == net::Role::Slave) return onSlaveClosed(session, reason);
    if (session != master) return;
    // As for a slave: a master that leaves without its goodbye died or failed.
    if (reason != "bye" && reason != "server stopping")
      server.Log("the master " + session->Describe() + " disconnected without a goodbye (" + reason + ")");
    master.reset();
    if (!ending) endingSince = FrameAssembly::Clock::now();
    ending = true;
    stopIfDone();
  }

  // A slave that leaves without its goodbye died or failed: say at once
  // which frame it leaves unfinished, rather than only at the frame's timeout.
  void onSlaveClosed(const net::SessionPtr& session, const std::string& reason) {
    slaves.erase(session.get());
    // The slave said goodbye, or the server closed it while stopping (at the
    // session's end, or on SIGTERM from a launcher): it was not lost.
    const bool lost = reason != "bye" && reason != "server stopping";
    const auto it = rankOf.find(session.get());
    if (it == rankOf.end()) {
      if (lost)
        server.Log(session->Describe() + " disconnected without a goodbye (" + reason + ") before its first frame");
      return;
    }
    const std::uint32_t rank = it->second;
    rankOf.erase(it);
    if (!lost) return;
    std::string missing;
    for (std::uint32_t r : assembly.Missing(nextFrame, worldSize))
      missing += (missing.empty() ? "" : ", ") + std::to_string(r);
    server.Log("frame " + std::to_string(nextFrame) + ": rank " + std::to_string(rank) + " (" + session->Describe() +
               ") disconnected without a goodbye (" + reason + "); missing ranks " + missing);
  }

  void reject(const net::SessionPtr& session, const std::string& reason) {
    server.Log(session->Describe() + ": " + reason + "; closing the session");
    session->Refuse(reason);
  }

  void present(std::uint64_t frame, const Image& image) {
    if (window) {
      window->Show(frame, image);
      pollWindow();  // the swap may have read input into Xlib's queue, where the socket does not show it
    }
    if (viewer) {
      try {
        viewer->Publish(frame, image);
      } catch (const std::exception& e) {
        server.Log("frame " + std::to_string(frame) + ": viewer: " + e.what());
      }
    }
    if (writePngs) writePng(frame, image);
    forgetScreenshotsBefore(frame);  // those frames were dropped
    if (screenshots.erase(frame) != 0) server.Log(WriteScreenshot(image, pattern, frame));
    acknowledge(frame);
  }

  // The user asked for a picture: say why none came.
  void logNoScreenshot(std::uint64_t frame) {
    server.Log("screenshot: frame " + std::to_string(frame) + " was dropped; none written");
  }
  void forgetScreenshotsBefore(std::uint64_t frame) {
    for (auto it = screenshots.begin(); it != screenshots.end() && *it < frame; it = screenshots.erase(it))
      logNoScreenshot(*it);
  }

  void writePng(std::uint64_t frame, const Image& image) {
    try {
      const std::filesystem::path path = FramePath(pattern, frame);
      if (path.has_parent_path()) {
        std::error_code error;
        std::filesystem::create_directories(path.parent_path(), error);
        if (error)
          throw FileError(path.parent_path().string() + ": cannot create the folder for frames: " + error.message());
      }
      image.WritePng(path.string());
    } catch (const std::exception& e) {
      // Still acknowledged: a full disk must not stall the whole session.
      server.Log("frame " + std::to_string(frame) + ": " + e.what());
    }
  }

  void acknowledge(std::uint64_t frame) {
    ++presented;
    nextFrame = std::max(nextFrame, frame + 1);
    latency.Presented(frame, InputClock());
    if (master && master->IsOpen()) {
      master->Send(PackFrameDone({}, frame));
    } else {
      pendingAcks.push_back(frame);
      if (pendingAcks.size() > kMaxQueuedAcks) pendingAcks.pop_front();
    }
  }

  // The window's events go to the master. Its closing ends the session:
  // the master's loop ends on the Close, and it leaves as after its last frame.
  void pollWindow() {
    if (!window || window->Closed()) return;
    std::vector<InputEvent> events = window->Poll(ticker ? ticker->Seen() : 0);
    if (ticker) ticker->Rearm();
    if (window->Closed()) {
      server.Log("the window was closed; ending the session");
      ending = true;
      endingSince = FrameAssembly::Clock::now();
    }
    sendInput(std::move(events));
  }

  void onTick() {
    pollWindow();
    for (const FrameAssembly::Dropped& d : assembly.Expire(FrameAssembly::Clock::now())) {
      server.Log(d.Describe());
      if (screenshots.erase(d.frame) != 0) logNoScreenshot(d.frame);
      ++dropped;
    }
    stopIfDone();
  }

  // Once the master has left (or the window closed), the session is over when
  // nothing is in flight and every peer has gone. The master leaves first also
  // when the session failed, and a slave's death may be read after it: so the
  // others get a timeout to leave, and whoever is left then is named.
  void stopIfDone() {
    if (!ending) return;
    const bool drained = assembly.InFlight() == 0 && slaves.empty() && !master;
    if (!drained && FrameAssembly::Clock::now() - endingSince < timeout) return;
    // A closed slave has left rankOf: every entry is still connected.
    const std::string after = " still connected " + std::to_string(timeout.count()) + " ms after " +
                              (master ? "the window closed" : "the master left") + "; closing it";
    if (master) server.Log(master->Describe() + after);
    for (const auto& [session, rank] : rankOf)
      server.Log("rank " + std::to_string(rank) + " (" + session->Describe() + ")" + after);
    server.Stop();
  }

  std::string pattern;
  bool writePngs;
  GlCompositing gl;  // before the assembly, which composites with it
  FrameAssembly assembly;
  Ms timeout;  // Server.timeoutMs
  std::size_t maxMessageBytes;  // also the bound of a decompressed DisplayTilesLz4
  Ms tick;
  net::SessionPtr master;  // reset when it leaves
  bool ending = false;     // the master left, or the window closed
  FrameAssembly::Clock::time_point endingSince;
  std::set<const net::Session*> slaves;  // open slave sessions
  std::map<const net::Session*, std::uint32_t> rankOf;  // slave sessions by the rank their pieces name
  std::uint32_t worldSize = 0;                           // as the last piece said
  std::uint64_t nextFrame = 0;                           // after the newest presented frame
  std::deque<std::uint64_t> pendingAcks;
  std::set<std::uint64_t> screenshots;                   // frames the master asked a screenshot of
  std::atomic<std::uint64_t> presented{0}, dropped{0};
  PerformanceMonitor performance;  // <Performance>: aura-perf-display.csv
  LatencyLog latency{performance};

  std::unique_ptr<Ticker> ticker;  // while Run() runs

  net::Server server;  // destroyed after the viewer, which posts to it
  std::unique_ptr<WindowViewer> window;  // Display mode="window"; on the server thread
  std::unique_ptr<BrowserViewer> viewer;  // last: destroyed first, so no input outlives the state above
};

DisplayServer::DisplayServer(const Config& config, DisplayServerOptions options)
    : impl_(std::make_unique<Impl>(config, std::move(options))) {}

DisplayServer::~DisplayServer() = default;

std::uint16_t DisplayServer::Port() const { return impl_->server.Port(); }
std::string DisplayServer::Address() const { return impl_->server.Address(); }

void DisplayServer::StopOnSignals() {
  impl_->server.StopOnSignals({SIGINT, SIGTERM}, [impl = impl_.get()](int signal) {
    impl->server.Log(std::string("stopping (") + (signal == SIGINT ? "SIGINT" : "SIGTERM") + ")");
  });
}

void DisplayServer::Run() {
  Impl& impl = *impl_;
  impl.ticker = std::make_unique<Ticker>(impl.tick, impl.window ? impl.window->EventFd() : -1,
                                         [&impl] { impl.server.Post([&impl] { impl.onTick(); }); });
  // Joins the ticker however Run() ends, so no tick is posted after it.
  struct Stop {
    Impl& impl;
    ~Stop() { impl.ticker.reset(); }
  } stop{impl};
  impl_->server.Run();
  const PerformanceMonitor::Latency latency = impl_->performance.InputLatency();
  if (latency.count > 0) {
    char line[240];
    std::snprintf(line, sizeof line,
                  "input-to-display latency over %zu events: median %.1f ms, p95 %.1f ms; "
                  "the %zu frames that applied them: median %.1f ms",
                  latency.count, latency.medianMs, latency.p95Ms, latency.frames, latency.frameMedianMs);
    impl_->server.Log(line);
  }
}

void DisplayServer::Stop() { impl_->server.Stop(); }

void DisplayServer::SendInput(std::vector<InputEvent> events) { impl_->SendInputLater(std::move(events)); }

std::string DisplayServer::ViewerUrl() const { return impl_->viewer ? impl_->viewer->Url() : ""; }

PerformanceMonitor::Latency DisplayServer::InputLatency() const { return impl_->performance.InputLatency(); }

std::uint64_t DisplayServer::FramesPresented() const { return impl_->presented.load(); }
std::uint64_t DisplayServer::FramesDropped() const { return impl_->dropped.load(); }

}  // namespace aura
