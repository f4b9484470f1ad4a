// Master chain: sends the scene to the cluster's access point (rank 0).
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <vector>

#include "aura/sdk/Processor.h"
#include "core/cluster/SceneCodec.h"
#include "core/net/Message.h"
#include "core/perf/RecentSamples.h"

namespace aura {

class PerformanceMonitor;
namespace net {
class Connection;
}

// Asks the ARS for the access point, then per frame sends the scene delta
// (the full scene on the first frame) with the frame's input events. At
// most Server framesInFlight frames are unacknowledged: beyond that it
// waits (Server timeoutMs) for the FrameDone that comes back up the
// forwarding tree once every slave is done (and, with Server display, for
// the display's FrameDone once it has shown the frame). Input the display
// sends (DisplayInput) goes into the next frame's events, through the
// Environment, to the reactors; the display then learns which frame applies
// it (FrameInput) to measure the latency. With verify="on" every slave
// reports its replica's hash and a replica that differs from the master is
// an error. Its performance scopes: "transmit" (encode and send, from the
// viewport) and, nested, "wait_ack". docs/processors/transmit.md.
class TransmitProcessor : public Processor {
 public:
  TransmitProcessor();
  ~TransmitProcessor() override;

 private:
  void doConfigure(ProcessorParams& params, Environment& environment) override;
  void doProcess(Frame& frame) override;
  void doFinish() override;
  void awaitAck();
  net::Message receiveFromDisplay();  // the next FrameDone; input on the way is queued
  void takeDisplayInput(const net::Message& m);

  struct InFlight {
    std::uint64_t frame;
    std::uint64_t hash;
    std::chrono::steady_clock::time_point sent;
  };

  std::unique_ptr<net::Connection> connection_;
  std::unique_ptr<net::Connection> display_;  // with Server display: its FrameDone paces too
  PerformanceMonitor* performance_ = nullptr;  // null: off
  SceneEncoder encoder_;
  bool verify_ = false;
  unsigned framesInFlight_ = 2;
  unsigned worldSize_ = 0;
  std::deque<InFlight> inFlight_;
  Environment* environment_ = nullptr;
  std::vector<double> inputTimes_;  // of the display's events queued for the next frame
  std::deque<net::Message> pendingDisplay_;  // display messages read while polling for input
  // For the summary: bytes of frame 0's update and of the newest others, and frame 0's timings.
  bool sentAny_ = false;
  std::size_t initialBytes_ = 0;
  RecentSamples<std::size_t> deltaBytes_;
  std::size_t initialTextureBytes_ = 0;
  double initialSendMs_ = 0, initialAckMs_ = 0;
  std::uint64_t acked_ = 0;
};

}  // namespace aura
