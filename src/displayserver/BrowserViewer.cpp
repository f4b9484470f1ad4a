#include "displayserver/BrowserViewer.h"

#include "core/net/Asio.h"  // first: the include order Boost 1.74 needs

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <atomic>
#include <deque>
#include <optional>
#include <thread>

#include "core/base/Bytes.h"
#include "core/net/Handshake.h"
#include "displayserver/HeldButtons.h"
#include "displayserver/JpegFrame.h"
#include "displayserver/ViewerInput.h"
#include "displayserver/ViewerPage.h"

namespace aura {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Bytes = std::shared_ptr<const std::vector<std::uint8_t>>;

constexpr std::size_t kMaxViewerMessage = 1024;  // an input line or the token
constexpr std::size_t kMaxRequestBytes = 8192;   // an HTTP request's header
constexpr std::size_t kMaxConnections = 32;      // viewers and requests at once
constexpr std::size_t kMaxQueuedTexts = 4;       // role messages not yet written

// The viewer's token against the session's, in time that says nothing of
// where they differ: each keys the same HMAC, and the digests are compared
// in constant time.
bool sameToken(const std::string& expected, const std::string& given) {
  const net::Nonce none{};
  const auto prove = [&](const std::string& token) {
    return net::ProveToken(token, net::Side::Accepting, net::Role::Display, net::Role::Display, none, none);
  };
  return net::DigestsEqual(prove(expected), prove(given));
}

}  // namespace

class ViewerSocket;

struct BrowserViewer::Impl {
  Impl(BrowserViewerOptions o, InputSink i, Log l) : options(std::move(o)), input(std::move(i)), log(std::move(l)) {
    address = net::OpenAcceptor(acceptor, options.address, options.port);
  }

  void accept();
  void join(const std::shared_ptr<ViewerSocket>& viewer);
  void leave(const ViewerSocket* viewer);
  bool steers(const ViewerSocket* viewer) const;
  void steer(const InputEvent& e);  // the steering viewer's event, for the master
  void releaseHeld();               // a release of each button the steerer holds


  BrowserViewerOptions options;
  InputSink input;
  Log log;
  asio::io_context io;
  tcp::acceptor acceptor{io};
  std::string address;
  std::atomic<std::size_t> connections{0};  // sockets open, authenticated or not
  // Io thread only: the authenticated viewers, oldest (the one steering) first.
  std::vector<std::shared_ptr<ViewerSocket>> viewers;
  HeldButtons held;  // io thread: the steerer's
  std::atomic<std::size_t> viewerCount{0};
  Bytes latest;  // the newest frame message, for a viewer that joins while others watch
  std::thread thread;
};

namespace {

// Counts a socket in Impl::connections for as long as it lives.
struct Counted {
  explicit Counted(std::atomic<std::size_t>& c) : count(c) { ++count; }
  ~Counted() { --count; }
  Counted(const Counted&) = delete;
  Counted& operator=(const Counted&) = delete;
  std::atomic<std::size_t>& count;
};

}  // namespace

// One viewer's WebSocket: the token first, then input lines; frames and role
// texts go out one write at a time, the newest frame replacing an unsent one.
class ViewerSocket : public std::enable_shared_from_this<ViewerSocket> {
 public:
  ViewerSocket(tcp::socket socket, BrowserViewer::Impl& impl, std::string peer)
      : ws_(std::move(socket)), impl_(impl), peer_(std::move(peer)), counted_(impl.connections),
        tokenTimer_(impl.io) {}

  void Start(http::request<http::empty_body> request) {
    ws_.read_message_max(kMaxViewerMessage);
    auto timeouts = websocket::stream_base::timeout::suggested(beast::role_type::server);
    timeouts.handshake_timeout = impl_.options.timeout;
    ws_.set_option(timeouts);
    beast::get_lowest_layer(ws_).expires_never();  // the WebSocket's own timeouts apply
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return self->impl_.log("viewer " + self->peer_ + ": WebSocket handshake: " + ec.message());
      self->armTokenTimer();
      self->read();
    });
  }

  void SendText(const std::string& text) {
    texts_.push_back(std::make_shared<const std::string>(text));
    if (texts_.size() > kMaxQueuedTexts) texts_.pop_front();
    flush();
  }
  void SendFrame(Bytes frame) {
    frame_ = std::move(frame);
    flush();
  }

 private:
  void armTokenTimer() {
    tokenTimer_.expires_after(impl_.options.timeout);
    tokenTimer_.async_wait([self = shared_from_this()](beast::error_code ec) {
      if (ec || self->authenticated_ || self->closing_) return;
      self->reject("no token within " + std::to_string(self->impl_.options.timeout.count()) + " ms");
    });
  }

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onRead(ec); });
  }

  void onRead(beast::error_code ec) {
    if (ec) {
      if (ec == websocket::error::message_too_big)
        impl_.log("viewer " + peer_ + ": message over " + std::to_string(kMaxViewerMessage) + " bytes; closed");
      return gone();
    }
    const std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    if (!authenticated_) {
      if (!sameToken(impl_.options.token, text)) return reject("wrong token");
      authenticated_ = true;
      tokenTimer_.cancel();
      impl_.join(shared_from_this());
    } else {
      if (!ws_.got_text()) return reject("a binary message (input is text lines)");
      try {
        InputEvent e = ParseViewerInput(text);
        e.time = InputClock();
        if (impl_.steers(this)) impl_.steer(e);
      } catch (const DecodeError& e) {
        return reject(e.what());
      }
    }
    read();
  }

  void reject(const std::string& reason) {
    impl_.log("viewer " + peer_ + ": " + reason + "; closing it");
    closing_ = true;
    tokenTimer_.cancel();
    gone();
    ws_.async_close(websocket::close_code::policy_error, [self = shared_from_this()](beast::error_code) {});
  }

  void gone() {
    if (authenticated_) impl_.leave(this);
    authenticated_ = false;
  }

  void flush() {
    if (writing_ || closing_ || !ws_.is_open()) return;
    auto done = [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->writing_ = false;
      if (ec) return self->gone();
      self->flush();
    };
    if (!texts_.empty()) {
      auto text = std::move(texts_.front());
      texts_.pop_front();
      writing_ = true;
      ws_.text(true);
      ws_.async_write(asio::buffer(*text), [text, done](beast::error_code ec, std::size_t n) { done(ec, n); });
    } else if (frame_) {
      Bytes frame = std::move(frame_);
      frame_.reset();
      writing_ = true;
      ws_.binary(true);
      ws_.async_write(asio::buffer(*frame), [frame, done](beast::error_code ec, std::size_t n) { done(ec, n); });
    }
  }

  websocket::stream<beast::tcp_stream> ws_;
  BrowserViewer::Impl& impl_;
  std::string peer_;
  Counted counted_;
  asio::steady_timer tokenTimer_;
  beast::flat_buffer buffer_;
  bool authenticated_ = false, closing_ = false, writing_ = false;
  std::deque<std::shared_ptr<const std::string>> texts_;
  Bytes frame_;
};

namespace {

// One HTTP request: the page, or the upgrade to a viewer's WebSocket.
class Request : public std::enable_shared_from_this<Request> {
 public:
  Request(tcp::socket socket, BrowserViewer::Impl& impl, std::string peer)
      : stream_(std::move(socket)), impl_(impl), peer_(std::move(peer)), counted_(impl.connections) {}

  void Start() {
    parser_.header_limit(kMaxRequestBytes);
    parser_.body_limit(0);
    stream_.expires_after(impl_.options.timeout);
    http::async_read(stream_, buffer_, parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onRead(ec); });
  }

 private:
  void onRead(beast::error_code ec) {
    if (ec) return impl_.log("viewer " + peer_ + ": bad HTTP request (" + ec.message() + "); closed");
    http::request<http::empty_body> request = parser_.release();
    if (websocket::is_upgrade(request) && request.target() == "/ws") {
      auto viewer = std::make_shared<ViewerSocket>(stream_.release_socket(), impl_, peer_);
      return viewer->Start(std::move(request));
    }
    auto response = std::make_shared<http::response<http::string_body>>();
    response->version(request.version());
    response->set(http::field::server, "aura-display");
    response->set(http::field::cache_control, "no-store");
    response->keep_alive(false);
    if (request.method() != http::verb::get) {
      response->result(http::status::method_not_allowed);
    } else if (request.target() == "/" || request.target() == "/index.html") {
      response->result(http::status::ok);
      response->set(http::field::content_type, "text/html; charset=utf-8");
      response->body() = std::string(ViewerPage());
    } else {
      response->result(http::status::not_found);
      response->set(http::field::content_type, "text/plain");
      response->body() = "not found\n";
    }
    response->prepare_payload();
    http::async_write(stream_, *response, [self = shared_from_this(), response](beast::error_code, std::size_t) {
      beast::error_code ignored;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    });
  }

  beast::tcp_stream stream_;
  BrowserViewer::Impl& impl_;
  std::string peer_;
  Counted counted_;
  beast::flat_buffer buffer_{kMaxRequestBytes};
  http::request_parser<http::empty_body> parser_;
};

std::string describe(const tcp::socket& socket) {
  beast::error_code ec;
  const tcp::endpoint peer = socket.remote_endpoint(ec);
  return ec ? std::string("(unknown)") : peer.address().to_string() + ":" + std::to_string(peer.port());
}

}  // namespace

void BrowserViewer::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted) return;
    if (!ec) {
      const std::string peer = describe(socket);
      if (connections.load() >= kMaxConnections)
        log("viewer " + peer + ": " + std::to_string(kMaxConnections) + " connections open already; refused");
      else
        std::make_shared<Request>(std::move(socket), *this, peer)->Start();
    }
    accept();
  });
}

void BrowserViewer::Impl::join(const std::shared_ptr<ViewerSocket>& viewer) {
  viewers.push_back(viewer);
  viewerCount = viewers.size();
  viewer->SendText(options.steering && viewers.size() == 1 ? "steer" : "watch");
  if (latest) viewer->SendFrame(latest);
}

void BrowserViewer::Impl::leave(const ViewerSocket* viewer) {
  const auto it = std::find_if(viewers.begin(), viewers.end(), [&](const auto& v) { return v.get() == viewer; });
  if (it == viewers.end()) return;
  const bool steered = steers(viewer);
  viewers.erase(it);
  viewerCount = viewers.size();
  if (!steered) return;
  // A drag must not outlive its viewer: the trackball would stay in it.
  releaseHeld();
  if (!viewers.empty()) viewers.front()->SendText("steer");
}

bool BrowserViewer::Impl::steers(const ViewerSocket* viewer) const {
  return options.steering && !viewers.empty() && viewers.front().get() == viewer;
}

void BrowserViewer::Impl::steer(const InputEvent& e) {
  held.Track(e);
  input({e});
}

void BrowserViewer::Impl::releaseHeld() {
  std::vector<InputEvent> releases = held.Release();
  if (!releases.empty()) input(std::move(releases));
}

BrowserViewer::BrowserViewer(BrowserViewerOptions options, InputSink input, Log log)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(input), std::move(log))) {
  impl_->accept();
  impl_->thread = std::thread([impl = impl_.get()] { impl->io.run(); });
}

BrowserViewer::~BrowserViewer() {
  impl_->io.stop();
  impl_->thread.join();
}

std::uint16_t BrowserViewer::Port() const { return impl_->acceptor.local_endpoint().port(); }

std::string BrowserViewer::Url() const { return "http://" + impl_->address + "/"; }

std::size_t BrowserViewer::Viewers() const { return impl_->viewerCount.load(); }

void BrowserViewer::Publish(std::uint64_t frame, const Image& image) {
  if (impl_->viewerCount.load() == 0) return;  // no one to encode for: a joining viewer gets the next frame
  const std::vector<std::uint8_t> jpeg = EncodeJpeg(image, impl_->options.jpegQuality);
  auto message = std::make_shared<std::vector<std::uint8_t>>(9 + jpeg.size());
  for (int i = 0; i < 8; ++i) (*message)[std::size_t(i)] = std::uint8_t(frame >> (8 * i));  // little-endian
  (*message)[8] = 0;  // JPEG
  std::copy(jpeg.begin(), jpeg.end(), message->begin() + 9);
  asio::post(impl_->io, [impl = impl_.get(), message = Bytes(std::move(message))] {
    impl->latest = message;
    for (const auto& viewer : impl->viewers) viewer->SendFrame(message);
  });
}

}  // namespace aura
