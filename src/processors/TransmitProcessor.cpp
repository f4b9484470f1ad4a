#include "processors/TransmitProcessor.h"

#include <algorithm>
#include <optional>
#include <iostream>
#include <set>

#include "aura/Environment.h"
#include "aura/sdk/Frame.h"
#include "core/cluster/FramePackets.h"
#include "core/perf/PerformanceMonitor.h"
#include "core/cluster/ArsClient.h"
#include "core/cluster/ClusterSession.h"
#include "core/cluster/ConnectAs.h"
#include "core/net/Connection.h"

namespace aura {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// The access point is rank 0, whose hello names no rank (it listens before
// the ARS gives it one): errors on its connection say which slave it is.
template <class F>
auto onRankZero(F&& f) {
  try {
    return f();
  } catch (const net::NetError& e) {
    throw net::NetError(std::string("slave 0: ") + e.what());
  }
}

}  // namespace

TransmitProcessor::TransmitProcessor() = default;
TransmitProcessor::~TransmitProcessor() = default;

void TransmitProcessor::doConfigure(ProcessorParams& params, Environment& environment) {
  verify_ = params.Bool("verify", false);
  const Config& config = environment.GetConfig();
  framesInFlight_ = config.server.framesInFlight;
  const ArsAccessPoint ap = ArsClient::QueryAccessPoint(config);
  worldSize_ = ap.worldSize;
  environment_ = &environment;
  connection_ = ConnectAs(config, ap.endpoint, net::Role::Master, "master");
  // Longer than the slaves' waits, so that their reports come first (ClusterSession.h).
  connection_->SetTimeout(std::chrono::milliseconds(config.server.timeoutMs) + kReportMargin);
  // Heard while we wait, so rank 0 and the display tell a frozen master from
  // a slow frame (and we a frozen rank 0 or display), docs/protocol.md.
  connection_->StartHeartbeat(std::chrono::milliseconds(config.server.timeoutMs));
  // With a display server, a frame is done when the display has shown it.
  if (config.server.display) {
    display_ = ConnectAs(config, *config.server.display, net::Role::Master, "master");
    display_->StartHeartbeat(std::chrono::milliseconds(config.server.timeoutMs));
  }
  if (environment.Performance().Enabled()) {
    performance_ = &environment.Performance();
    connection_->SetMonitor(performance_);
    if (display_) display_->SetMonitor(performance_);
  }
}

void TransmitProcessor::doProcess(Frame& frame) {
  SceneUpdateStats stats;
  FrameUpdate update;
  update.verify = verify_;
  const Config::Display& display = frame.environment.GetConfig().display;
  update.size = {display.width, display.height};  // the session's frame size
  update.events = frame.events;
  update.scene = encoder_.Encode(frame.scene, &stats);
  const net::Message message = PackFrameUpdate(update, frame.number);
  const auto start = Clock::now();
  // The display's events queued before this frame's PollEvents are in its
  // events: the display learns so before any rank can deliver the frame.
  if (display_ && !inputTimes_.empty()) {
    display_->Send(PackFrameInput(inputTimes_, frame.number));
    inputTimes_.clear();
  }
  // The display has the composited frame: it writes the screenshot.
  if (display_ && frame.screenshot) {
    display_->Send(net::Message{net::MessageType::Screenshot, frame.number, {}});
    frame.screenshot = false;
  }
  onRankZero([&] { connection_->Send(message); });
  if (!sentAny_) {
    sentAny_ = true;
    initialBytes_ = message.payload.size();
    initialSendMs_ = msSince(start);
    initialTextureBytes_ = stats.textureBytes;
  } else {
    deltaBytes_.Add(message.payload.size());
  }
  // Input that has come meanwhile, for the next frame, even while frames in
  // flight leave no ack to wait for.
  while (display_ && pendingDisplay_.empty()) {
    std::optional<net::Message> m = display_->Poll(std::chrono::milliseconds(0));
    if (!m) break;
    if (m->type == net::MessageType::DisplayInput)
      takeDisplayInput(*m);
    else
      pendingDisplay_.push_back(std::move(*m));
  }
  inFlight_.push_back({frame.number, verify_ ? SceneHash(frame.scene) : 0, start});
  const PerfScope scope(performance_, "wait_ack");
  while (inFlight_.size() >= framesInFlight_) awaitAck();
}

void TransmitProcessor::awaitAck() {
  const InFlight expected = inFlight_.front();
  const net::Message m = onRankZero([&] { return connection_->Receive(); });  // a slave's Error arrives as a NetError
  if (m.type != net::MessageType::FrameDone || m.frame != expected.frame)
    throw net::NetError(connection_->Describe() + ": expected FrameDone of frame " + std::to_string(expected.frame) +
                        ", got " + net::TypeName(m.type) + " of frame " + std::to_string(m.frame));
  if (acked_ == 0) initialAckMs_ = msSince(expected.sent);
  std::set<std::uint32_t> ranks;
  for (const ReplicaReport& r : UnpackFrameDone(m)) {
    if (r.rank >= worldSize_ || !ranks.insert(r.rank).second)
      throw net::NetError("frame " + std::to_string(expected.frame) + ": bad or duplicate report of rank " +
                          std::to_string(r.rank));
    if (verify_ && r.sceneHash != expected.hash)
      throw net::NetError("frame " + std::to_string(expected.frame) + ": the replica of slave " +
                          std::to_string(r.rank) + " differs from the master's scene");
  }
  if (ranks.size() != worldSize_)
    throw net::NetError("frame " + std::to_string(expected.frame) + ": " + std::to_string(ranks.size()) + " of " +
                        std::to_string(worldSize_) + " slaves reported");
  if (display_) {
    const net::Message shown = receiveFromDisplay();
    if (shown.type != net::MessageType::FrameDone || shown.frame != expected.frame)
      throw net::NetError(display_->Describe() + ": expected FrameDone of frame " + std::to_string(expected.frame) +
                          ", got " + net::TypeName(shown.type) + " of frame " + std::to_string(shown.frame));
  }
  ++acked_;
  inFlight_.pop_front();
}

net::Message TransmitProcessor::receiveFromDisplay() {
  if (!pendingDisplay_.empty()) {
    net::Message m = std::move(pendingDisplay_.front());
    pendingDisplay_.pop_front();
    return m;
  }
  for (;;) {
    net::Message m = display_->Receive();
    if (m.type != net::MessageType::DisplayInput) return m;
    takeDisplayInput(m);
  }
}

void TransmitProcessor::takeDisplayInput(const net::Message& m) {
  std::vector<InputEvent> events;
  try {
    events = UnpackDisplayInput(m);
  } catch (const DecodeError& e) {
    throw net::NetError(display_->Describe() + ": " + e.what());
  }
  // Input beyond what one frame can carry back is dropped: a display that
  // floods the master must not grow its queue without bound.
  const std::size_t room = kMaxFrameInputTimes - std::min<std::size_t>(inputTimes_.size(), kMaxFrameInputTimes);
  if (events.size() > room) events.resize(room);
  for (const InputEvent& e : events) inputTimes_.push_back(e.time);
  environment_->QueueInput(events);
}

void TransmitProcessor::doFinish() {
  while (!inFlight_.empty()) awaitAck();
  connection_->Close();
  if (display_) display_->Close();
  if (!sentAny_) return;
  std::vector<std::size_t> deltas = deltaBytes_.Values();
  std::sort(deltas.begin(), deltas.end());
  std::cout << "transmit: " << worldSize_ << " slaves; initial scene " << initialBytes_ << " bytes ("
            << initialTextureBytes_ << " of texture), sent in " << initialSendMs_ << " ms, done on every slave after "
            << initialAckMs_ << " ms";
  if (!deltas.empty())
    std::cout << "; per-frame delta: median " << deltas[deltas.size() / 2] << " bytes, max " << deltaBytes_.Max()
              << " bytes over " << deltaBytes_.Count() << " frames";
  if (verify_) std::cout << "; " << acked_ << " frames verified: every replica equals the master";
  std::cout << "\n";
}

}  // namespace aura
