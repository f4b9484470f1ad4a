// The display server (thesis 4.1.7): the light process at the end of the
// sort-last pipeline. No scene graph: it takes one DisplayTiles message per
// rank and frame, assembles each frame once every rank has delivered,
// writes it as a PNG and acknowledges it to the master with a FrameDone.
// docs/displayserver.md.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aura/Event.h"
#include "core/perf/PerformanceMonitor.h"

namespace aura {

struct Config;

struct DisplayServerOptions {
  std::uint16_t port = 0;      // 0: an ephemeral port
  std::string output;          // frame file pattern; "" for Display output
  std::uint32_t expect = 0;    // world size every piece must announce; 0: any
  // The browser viewer's port (BrowserViewer.h) on Server.bind; 0 an
  // ephemeral one; none: no viewer. With a viewer or a window, frames are
  // written as PNGs only where `output` asks.
  std::optional<std::uint16_t> http;
};

// Listens on Server.bind; slaves (the ranks) and one master may connect with
// the session token. Display mode="window" shows the frames in a window
// (WindowViewer.h), made here, which steers: closing it ends the session.
// Then, as with GL compositing, Run() must run on the constructing thread.
// SortLast mode="stencil" or compose="gl" give it its own GL context
// (Renderer context; glfw becomes osmesa), created here: then Run() must run
// on the constructing thread (EGL binds a context to one thread).
// A piece that is malformed or does not fit its frame closes that session
// with a log line on stderr ("aura-display: ..."); the others go on.
class DisplayServer {
 public:
  DisplayServer(const Config& config, DisplayServerOptions options);
  ~DisplayServer();
  DisplayServer(const DisplayServer&) = delete;
  DisplayServer& operator=(const DisplayServer&) = delete;

  std::uint16_t Port() const;
  std::string Address() const;  // "127.0.0.1:PORT"
  std::string ViewerUrl() const;  // "http://127.0.0.1:PORT/"; "" without a viewer
  // SIGINT and SIGTERM log "aura-display: stopping (SIGTERM)" and end Run().
  // Call before Run(), on the thread that runs it.
  void StopOnSignals();
  // Serves on the calling thread until Stop(), a signal, or the master's
  // leaving (Bye or close) or the window's closing, once no frame is in
  // flight and no peer is connected any more (or Server timeoutMs later).
  void Run();
  void Stop();  // thread-safe

  // Sends input taken at the display to the master (DisplayInput), for its
  // reactors; each event's time is its InputClock(). Nothing while no master
  // is connected. Thread-safe.
  void SendInput(std::vector<InputEvent> events);
  // Input-to-display latency of the events sent with SendInput, as the
  // master's FrameInput names the frames that apply them (<Performance
  // enabled="on">; otherwise no samples).
  PerformanceMonitor::Latency InputLatency() const;

  std::uint64_t FramesPresented() const;  // since construction
  std::uint64_t FramesDropped() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aura
