// The browser viewer's HTTP and WebSocket side, with Beast's own client:
// the page, the token, frames to every viewer, one steering, and bad input
// closing only the viewer that sent it.
#include "displayserver/BrowserViewer.h"

#include <gtest/gtest.h>

#include <utility>  // before Asio (Boost 1.74)

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <condition_variable>
#include <mutex>
#include <thread>

#include "support/CompositingSupport.h"

namespace aura {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using namespace std::chrono_literals;

constexpr const char* kToken = "s3cret-viewer-token";

// A viewer on an ephemeral port that records its input and its log.
struct Viewer {
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<InputEvent> input;
  std::vector<std::string> log;
  BrowserViewer viewer;

  explicit Viewer(std::chrono::milliseconds timeout = 2000ms, bool steering = true)
      : viewer(options(timeout, steering),
               [this](std::vector<InputEvent> events) {
                 std::lock_guard lock(mutex);
                 input.insert(input.end(), events.begin(), events.end());
                 changed.notify_all();
               },
               [this](const std::string& line) {
                 std::lock_guard lock(mutex);
                 log.push_back(line);
                 changed.notify_all();
               }) {}

  static BrowserViewerOptions options(std::chrono::milliseconds timeout, bool steering) {
    BrowserViewerOptions o;
    o.token = kToken;
    o.timeout = timeout;
    o.steering = steering;
    return o;
  }
  bool waitForLog(const std::string& text) {
    std::unique_lock lock(mutex);
    return changed.wait_for(lock, 3s, [&] {
      for (const auto& line : log)
        if (line.find(text) != std::string::npos) return true;
      return false;
    });
  }
  std::size_t inputCount() {
    std::lock_guard lock(mutex);
    return input.size();
  }
  std::string allLog() {
    std::lock_guard lock(mutex);
    std::string all;
    for (const auto& line : log) all += line + "\n";
    return all;
  }
};

// A blocking WebSocket client; every read has a deadline.
struct Client {
  asio::io_context io;
  websocket::stream<beast::tcp_stream> ws{io};
  beast::flat_buffer buffer;

  explicit Client(std::uint16_t port, const std::string& token = kToken) {
    beast::get_lowest_layer(ws).expires_after(3s);
    beast::get_lowest_layer(ws).connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
    ws.handshake("127.0.0.1", "/ws");
    if (!token.empty()) Send(token);
  }
  void Send(const std::string& text) {
    ws.text(true);
    ws.write(asio::buffer(text));
  }
  // The next message, or the error that ended the connection.
  std::pair<std::string, beast::error_code> Read() {
    beast::get_lowest_layer(ws).expires_after(3s);
    buffer.consume(buffer.size());
    beast::error_code ec;
    ws.read(buffer, ec);
    return {beast::buffers_to_string(buffer.data()), ec};
  }
  // The close code, once the server has closed this viewer.
  int ClosedWith() {
    for (int i = 0; i < 8; ++i) {
      const auto [text, ec] = Read();
      if (ec == websocket::error::closed) return int(ws.reason().code);
      if (ec) return -1;
    }
    return -2;
  }
};

std::string get(std::uint16_t port, const std::string& target) {
  asio::io_context io;
  beast::tcp_stream stream(io);
  stream.expires_after(3s);
  stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  http::request<http::empty_body> request(http::verb::get, target, 11);
  request.set(http::field::host, "127.0.0.1");
  http::write(stream, request);
  beast::flat_buffer buffer;
  http::response<http::string_body> response;
  http::read(stream, buffer, response);
  return std::to_string(response.result_int()) + " " + response.body();
}

TEST(BrowserViewer, servesThePageAndNothingElse) {
  Viewer v;
  const std::string page = get(v.viewer.Port(), "/");
  EXPECT_EQ(page.rfind("200 <!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("new WebSocket(\"ws://\" + location.host + \"/ws\")"), std::string::npos);
  EXPECT_EQ(get(v.viewer.Port(), "/secret"), "404 not found\n");
  EXPECT_EQ(v.viewer.Url(), "http://127.0.0.1:" + std::to_string(v.viewer.Port()) + "/");
}

TEST(BrowserViewer, framesReachEveryViewerAndTheOldestSteers) {
  Viewer v;
  Client first(v.viewer.Port());
  EXPECT_EQ(first.Read().first, "steer");
  Client second(v.viewer.Port());
  EXPECT_EQ(second.Read().first, "watch");

  v.viewer.Publish(7, test::Solid(8, 6, {255, 0, 0, 255}));
  for (Client* c : {&first, &second}) {
    const std::string frame = c->Read().first;
    ASSERT_GT(frame.size(), 11u);
    EXPECT_EQ(std::uint8_t(frame[0]), 7);  // u64 little-endian frame number
    EXPECT_EQ(frame.substr(1, 7), std::string(7, '\0'));
    EXPECT_EQ(frame[8], 0);  // JPEG
    EXPECT_EQ(frame.substr(9, 2), "\xFF\xD8");
  }

  // Only the steering viewer's input counts, stamped on arrival.
  const double before = InputClock();
  second.Send("move 1 2");
  first.Send("down 0 10.5 20 1");
  ASSERT_TRUE([&] {
    for (int i = 0; i < 300 && v.inputCount() == 0; ++i) std::this_thread::sleep_for(10ms);
    return v.inputCount() == 1;
  }());
  {
    std::lock_guard lock(v.mutex);
    EXPECT_EQ(v.input[0].kind, InputEvent::Kind::MouseButton);
    EXPECT_EQ(v.input[0].x, 10.5);
    EXPECT_EQ(v.input[0].mods, 1);
    EXPECT_GE(v.input[0].time, before);
  }
  // When the steering viewer leaves, the button it held is released where
  // its pointer was, and the next one steers.
  first.Send("move 30 25");
  first.ws.close(websocket::close_code::normal);
  EXPECT_EQ(second.Read().first, "steer");
  for (int i = 0; i < 300 && v.inputCount() < 3; ++i) std::this_thread::sleep_for(10ms);
  {
    std::lock_guard lock(v.mutex);
    ASSERT_EQ(v.input.size(), 3u);
    EXPECT_EQ(v.input[2].kind, InputEvent::Kind::MouseButton);
    EXPECT_EQ(v.input[2].key, 0);
    EXPECT_EQ(v.input[2].action, 0);
    EXPECT_EQ(v.input[2].x, 30);
    EXPECT_EQ(v.input[2].y, 25);
    EXPECT_GE(v.input[2].time, v.input[1].time);
  }
  // A viewer that let go of its buttons gets no release when it leaves.
  second.Send("down 1 5 5 0");
  second.Send("up 1 6 6 0");
  second.Send("wheel 1");
  for (int i = 0; i < 300 && v.inputCount() < 6; ++i) std::this_thread::sleep_for(10ms);
  second.ws.close(websocket::close_code::normal);
  Client third(v.viewer.Port());
  EXPECT_EQ(third.Read().first, "steer");  // the second has left
  EXPECT_EQ(v.inputCount(), 6u);
}

TEST(BrowserViewer, withoutSteeringEveryViewerWatches) {
  Viewer v(2000ms, false);  // the display's window steers
  Client first(v.viewer.Port());
  EXPECT_EQ(first.Read().first, "watch");
  Client second(v.viewer.Port());
  EXPECT_EQ(second.Read().first, "watch");
  first.Send("down 0 1 2 0");
  first.Send("move 5 5");
  first.Send("jump");  // closes it once the lines before are read
  ASSERT_TRUE(v.waitForLog("unknown verb")) << v.allLog();
  Client third(v.viewer.Port());  // joins after the first's leaving, on the viewer's one thread
  EXPECT_EQ(third.Read().first, "watch");
  EXPECT_EQ(v.inputCount(), 0u);  // no input, and no release for a button a watcher held
}

TEST(BrowserViewer, aWrongTokenIsClosedAndNotLogged) {
  Viewer v;
  Client good(v.viewer.Port());
  EXPECT_EQ(good.Read().first, "steer");
  Client bad(v.viewer.Port(), "guess");
  EXPECT_EQ(bad.ClosedWith(), int(websocket::close_code::policy_error));
  ASSERT_TRUE(v.waitForLog("wrong token; closing it"));
  EXPECT_EQ(v.allLog().find("guess"), std::string::npos);
  EXPECT_EQ(v.allLog().find(kToken), std::string::npos);
  // The session goes on: the good viewer still gets frames.
  v.viewer.Publish(1, test::Solid(4, 4, {0, 0, 255, 255}));
  EXPECT_EQ(std::uint8_t(good.Read().first[0]), 1);
  EXPECT_EQ(v.viewer.Viewers(), 1u);
}

TEST(BrowserViewer, garbageInputClosesOnlyItsViewer) {
  Viewer v;
  Client steering(v.viewer.Port());
  EXPECT_EQ(steering.Read().first, "steer");
  steering.Send("jump 1 2");
  EXPECT_EQ(steering.ClosedWith(), int(websocket::close_code::policy_error));
  ASSERT_TRUE(v.waitForLog("viewer input: unknown verb"));
  for (const char* bad : {"move 1", "move nan 2", "move 1e9 2", "down 0 1 2 3 4", "move 1  2", "key 65 7 0"}) {
    Client c(v.viewer.Port());
    EXPECT_EQ(c.Read().first, "steer");
    c.Send(bad);
    EXPECT_EQ(c.ClosedWith(), int(websocket::close_code::policy_error)) << bad;
  }
  EXPECT_EQ(v.inputCount(), 0u);
  Client after(v.viewer.Port());
  EXPECT_EQ(after.Read().first, "steer");
}

TEST(BrowserViewer, anOversizedMessageClosesItsViewer) {
  Viewer v;
  Client watcher(v.viewer.Port());
  EXPECT_EQ(watcher.Read().first, "steer");
  Client big(v.viewer.Port());
  EXPECT_EQ(big.Read().first, "watch");
  // The server fails the connection at the frame's header: the rest of the
  // write may meet a closed socket, and the close frame may be lost with it.
  beast::error_code ec;
  big.ws.text(true);
  big.ws.write(asio::buffer(std::string(5000, 'm')), ec);
  const int code = big.ClosedWith();
  EXPECT_TRUE(code == int(websocket::close_code::too_big) || code == -1) << code;
  ASSERT_TRUE(v.waitForLog("message over 1024 bytes; closed"));
  v.viewer.Publish(2, test::Solid(4, 4, {0, 255, 0, 255}));
  EXPECT_EQ(std::uint8_t(watcher.Read().first[0]), 2);
}

TEST(BrowserViewer, aSilentViewerAndRawGarbageAreClosed) {
  Viewer v(200ms);
  Client silent(v.viewer.Port(), "");
  EXPECT_EQ(silent.ClosedWith(), int(websocket::close_code::policy_error));
  ASSERT_TRUE(v.waitForLog("no token within 200 ms; closing it"));

  asio::io_context io;
  tcp::socket raw(io);
  raw.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), v.viewer.Port()));
  asio::write(raw, asio::buffer(std::string("\x16\x03\x01 not http at all\r\n\r\n")));
  ASSERT_TRUE(v.waitForLog("bad HTTP request"));
  EXPECT_EQ(get(v.viewer.Port(), "/").substr(0, 3), "200");
}

}  // namespace
}  // namespace aura
