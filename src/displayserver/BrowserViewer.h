// The browser viewer (aura-display --http PORT): an HTTP server on Boost.Beast
// that serves one page at "/" and a WebSocket at "/ws". docs/interactive.md.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "aura/Event.h"
#include "aura/Image.h"

namespace aura {

struct BrowserViewerOptions {
  std::string address = "127.0.0.1";  // Server.bind
  std::uint16_t port = 0;              // 0: an ephemeral port
  std::string token;                   // the session token, the first WebSocket message
  std::chrono::milliseconds timeout{5000};  // for the token, a request, a frame's write
  int jpegQuality = 85;
  bool steering = true;  // false: every viewer watches (the display's window steers)
};

// A viewer's WebSocket must send the session token as its first message
// (never in a URL); until then it gets nothing. Then it gets each published
// frame (a binary message: u64 frame number little-endian, u8 format 0 JPEG,
// the image; a slow viewer skips frames, never queues them) and text
// messages "steer" or "watch": the oldest viewer steers, and only its input
// lines (ViewerInput.h) become input events, stamped with InputClock() on
// arrival; when it leaves, each button it holds gets a release. A wrong token, a line that does not parse, a message over 1 KiB
// or a silent first message close that viewer only, with a log line that
// names its address, never the token.
class BrowserViewer {
 public:
  using InputSink = std::function<void(std::vector<InputEvent>)>;  // called on the viewer's thread
  using Log = std::function<void(const std::string&)>;

  BrowserViewer(BrowserViewerOptions options, InputSink input, Log log);  // NetError if it cannot listen
  ~BrowserViewer();  // closes every viewer and joins the thread
  BrowserViewer(const BrowserViewer&) = delete;
  BrowserViewer& operator=(const BrowserViewer&) = delete;

  std::uint16_t Port() const;
  std::string Url() const;  // "http://ADDRESS:PORT/"
  // Encodes the frame once and sends it to every viewer (nothing without
  // one). Any thread.
  void Publish(std::uint64_t frame, const Image& image);
  std::size_t Viewers() const;  // authenticated and open

  struct Impl;  // BrowserViewer.cpp: shared with its socket classes

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace aura
