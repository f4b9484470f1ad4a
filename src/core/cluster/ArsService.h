// The Aura Rendering Service (ARS): gives each slave of a session its rank,
// sends every slave the session table once all have registered, and tells
// the master where the access point (rank 0) listens. docs/ars.md.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace aura {

struct Config;

// Serves one session of `expect` slaves on Server.bind and `port` (default:
// the port of Server.ars; 0: an ephemeral one). Slaves and the master (and
// the display) may connect; a refused or malformed peer is logged on stderr
// ("aura-ars: ...") and closed, the others are not affected.
class ArsService {
 public:
  ArsService(const Config& config, unsigned expect, std::optional<std::uint16_t> port = std::nullopt);
  ~ArsService();
  ArsService(const ArsService&) = delete;
  ArsService& operator=(const ArsService&) = delete;

  std::uint16_t Port() const;
  std::string Address() const;  // "127.0.0.1:PORT"
  // SIGINT and SIGTERM log "aura-ars: stopping (SIGTERM)" and end Run().
  // Call before Run(), on the thread that runs it.
  void StopOnSignals();
  void Run();   // serves on the calling thread until Stop() or a signal
  void Stop();  // thread-safe

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aura
