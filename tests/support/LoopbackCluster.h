// A cluster session inside the test process, for the cluster processors'
// unit tests: an ARS (ArsService) on its own thread and n slaves'
// ClusterSessions joined on loopback, each on a thread of its own until the
// tree is wired. The test, or a transmit processor, is the master: rank 0's
// join waits for its connection, so Session() is usable once the master has
// connected.
#pragma once

#include <algorithm>
#include <chrono>
#include <iterator>
#include <future>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "aura/Config.h"
#include "core/cluster/ArsClient.h"
#include "core/cluster/ArsService.h"
#include "core/cluster/ClusterSession.h"
#include "core/cluster/ConnectAs.h"
#include "core/net/Connection.h"

namespace aura::test {

// A config for every party of a loopback session: services on 127.0.0.1,
// a fixed token, waits short enough for a failing test to end soon.
inline Config LoopbackConfig() {
  Config config;
  config.file = "test.cfg";
  config.server.bind = "127.0.0.1";
  config.server.token = "loopback-test";
  config.server.timeoutMs = 3000;
  config.display.width = 8;
  config.display.height = 4;
  // The tests compare composites themselves: no background under them.
  std::fill(std::begin(config.renderer.background), std::end(config.renderer.background), 0.0f);
  return config;
}

class LoopbackCluster {
 public:
  // Starts the ARS for `slaves` slaves and their joins, slave i asking for rank i.
  LoopbackCluster(unsigned slaves, Config config) : config_(std::move(config)) {
    ars_ = std::make_unique<ArsService>(config_, slaves, std::uint16_t(0));
    config_.server.ars = *SplitHostPort(ars_->Address());
    arsThread_ = std::thread([this] { ars_->Run(); });
    for (unsigned i = 0; i < slaves; ++i)
      joins_.push_back(std::async(std::launch::async, [this, i] { return ClusterSession::Join(config_, int(i)); }));
    sessions_.resize(slaves);
  }
  ~LoopbackCluster() {
    for (auto& join : joins_)
      if (join.valid()) join.wait();
    sessions_.clear();  // closes every link before the ARS goes
    ars_->Stop();
    arsThread_.join();
  }
  LoopbackCluster(const LoopbackCluster&) = delete;
  LoopbackCluster& operator=(const LoopbackCluster&) = delete;

  // The config with Server.ars pointing at this cluster's ARS.
  const Config& GetConfig() const { return config_; }

  // Connects to rank 0 as the master does (the ARS names the access point).
  std::unique_ptr<net::Connection> ConnectMaster() const {
    const ArsAccessPoint ap = ArsClient::QueryAccessPoint(config_);
    return ConnectAs(config_, ap.endpoint, net::Role::Master, "master");
  }

  // Slave `rank`'s session, once its join is done (rethrows its error).
  ClusterSession& Session(unsigned rank) {
    if (!sessions_.at(rank)) sessions_[rank] = joins_.at(rank).get();
    return *sessions_[rank];
  }

 private:
  Config config_;
  std::unique_ptr<ArsService> ars_;
  std::thread arsThread_;
  std::vector<std::future<std::unique_ptr<ClusterSession>>> joins_;
  std::vector<std::unique_ptr<ClusterSession>> sessions_;
};

}  // namespace aura::test
