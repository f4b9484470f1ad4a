// SessionImpl's timers (ServerSession.h): the read and write limits, and
// on heartbeat sessions the limit on silence and the beat.
#include "core/net/ServerSession.h"

#include <algorithm>
#include <string>

namespace aura::net {
namespace {

namespace asio = boost::asio;
using Ms = std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

}  // namespace

void SessionImpl::arm(asio::steady_timer& timer, std::uint64_t& generation, Ms after, std::string why) {
  // The generation tells a stale expiry (one already queued when the timer
  // was re-armed) from the current one.
  const std::uint64_t g = ++generation;
  timer.expires_after(after);
  timer.async_wait([self = shared_from_this(), &generation, g, why = std::move(why)](const boost::system::error_code& ec) {
    self->guard([&] {
      if (ec || g != generation || self->closed_.load()) return;
      if (self->closing_.load())
        self->closeNow(self->closeReason_);  // the linger or the last write ran out: nothing to report
      else
        self->fail(why);
    });
  });
}

void SessionImpl::disarm(asio::steady_timer& timer, std::uint64_t& generation) {
  ++generation;
  timer.cancel();
}

Ms SessionImpl::sinceMessage(Ms limit) const {
  return std::max(Ms(0), limit - std::chrono::duration_cast<Ms>(Clock::now() - lastMessage_));
}

void SessionImpl::armSilence() {
  const std::uint64_t g = ++silenceGeneration_;
  silenceTimer_.expires_after(server_.options.timeout);
  silenceTimer_.async_wait([self = shared_from_this(), g](const boost::system::error_code& ec) {
    self->guard([&] {
      if (ec || g != self->silenceGeneration_ || self->closed_.load() || self->closing_.load()) return;
      // Bytes this thread was too busy to read yet are no silence.
      boost::system::error_code e;
      if (self->stream_.Socket().available(e) > 0) return self->armSilence();
      self->fail("silent for " + ms(self->server_.options.timeout));
    });
  });
}

void SessionImpl::beat() {
  const Ms every = server_.options.timeout;
  beatTimer_.expires_after(std::max(Ms(1), every / 8));
  beatTimer_.async_wait([self = shared_from_this(), every](const boost::system::error_code& ec) {
    self->guard([&] {
      if (ec || self->closed_.load() || self->closing_.load()) return;
      if (!self->writing_ && Clock::now() - self->lastSend_ >= every / 4)
        self->enqueue(Message{MessageType::Heartbeat, 0, {}}, false);
      self->beat();
    });
  });
}

}  // namespace aura::net
