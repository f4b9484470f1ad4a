// TLS for every Aura link (<Server tls="on">, docs/security.md): the
// certificate and key this process presents, and the CA it checks its peers
// against. Loaded once per endpoint and shared by its connections. This
// header names only the standard library, so that config/ can check the
// files when it reads them.
#pragma once

#include <memory>
#include <string>

#include "core/net/Message.h"

namespace boost::asio::ssl {
class context;
}

namespace aura::net {

// The refusal a TLS endpoint sends, in plain Aura framing, to a peer that
// connected without TLS.
inline constexpr const char* kTlsRequired =
    "TLS required: this side has Server.tls=\"on\" and the peer connected without TLS";

struct TlsFiles {
  std::string certificate;  // PEM: this side's certificate (chain)
  std::string key;          // PEM: its private key
  std::string ca;           // PEM: the CA peers' certificates must be signed by
};

// A file that cannot be used: `attribute` is the setting that names it
// ("Server.key"), what() says why ("/etc/aura/key.pem: does not match
// Server.certificate").
class TlsFileError : public NetError {
 public:
  TlsFileError(std::string attribute, const std::string& what) : NetError(what), attribute(std::move(attribute)) {}
  std::string attribute;
};

// TLS 1.2 or later; both sides present their certificate and verify the
// peer's against `ca` (the chain only: peers are addressed by IP, so no
// host name is checked; the CA is the cluster's own).
class TlsContext {
 public:
  // TlsFileError if a file is unreadable, not PEM, or the key does not
  // match the certificate.
  static std::shared_ptr<const TlsContext> Load(const TlsFiles& files);
  ~TlsContext();
  TlsContext(const TlsContext&) = delete;
  TlsContext& operator=(const TlsContext&) = delete;

  boost::asio::ssl::context& Native() const;  // for Stream.h

 private:
  TlsContext();
  std::unique_ptr<boost::asio::ssl::context> context_;
};
using TlsPtr = std::shared_ptr<const TlsContext>;  // null: plain TCP

}  // namespace aura::net
