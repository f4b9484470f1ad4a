#include "core/net/TlsContext.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <openssl/err.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>

#include "core/net/Asio.h"

#include <boost/asio/ssl.hpp>

namespace aura::net {
namespace {

namespace ssl = boost::asio::ssl;

// OpenSSL's last failure, e.g. "no start line"; clears the queue.
struct Failure {
  unsigned long code = 0;
  std::string text() const {
    const char* reason = code ? ERR_reason_error_string(code) : nullptr;
    return reason ? reason : "unknown OpenSSL error";
  }
};
Failure lastFailure() {
  Failure f;
  for (unsigned long code = 0; (code = ERR_get_error()) != 0;) f.code = code;
  return f;
}
std::string lastError() { return lastFailure().text(); }

// A PEM file of certificates or a key: far below this.
constexpr std::uintmax_t kMaxPemBytes = 1 << 20;

// Readable as a file at all: the first problem a user makes, named plainly.
// Only a regular file of bounded size: OpenSSL would wait forever on a FIFO
// and read /dev/zero without end.
void readable(const std::string& attribute, const std::string& path) {
  if (path.empty()) throw TlsFileError(attribute, "empty path (Server tls=\"on\" needs it)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TlsFileError(attribute, path + ": cannot be read");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw TlsFileError(attribute, path + ": not a regular file");
  if (const auto size = std::filesystem::file_size(path, ec); ec || size > kMaxPemBytes)
    throw TlsFileError(attribute, path + ": over " + std::to_string(kMaxPemBytes) + " bytes, not a PEM file");
}

}  // namespace

TlsContext::TlsContext() : context_(std::make_unique<ssl::context>(ssl::context::tls)) {}
TlsContext::~TlsContext() = default;

ssl::context& TlsContext::Native() const { return *context_; }

std::shared_ptr<const TlsContext> TlsContext::Load(const TlsFiles& files) {
  readable("Server.certificate", files.certificate);
  readable("Server.key", files.key);
  readable("Server.ca", files.ca);
  std::shared_ptr<TlsContext> tls(new TlsContext());
  SSL_CTX* ctx = tls->context_->native_handle();
  ERR_clear_error();
  if (SSL_CTX_set_min_proto_version(ctx, TLS1_2_VERSION) != 1)
    throw NetError("TLS: cannot require TLS 1.2: " + lastError());
  SSL_CTX_set_options(ctx, SSL_OP_NO_COMPRESSION | SSL_OP_NO_RENEGOTIATION);
  if (SSL_CTX_use_certificate_chain_file(ctx, files.certificate.c_str()) != 1)
    throw TlsFileError("Server.certificate", files.certificate + ": not a PEM certificate (" + lastError() + ")");
  if (SSL_CTX_use_PrivateKey_file(ctx, files.key.c_str(), SSL_FILETYPE_PEM) != 1) {
    const Failure f = lastFailure();
    if (ERR_GET_REASON(f.code) == X509_R_KEY_VALUES_MISMATCH)
      throw TlsFileError("Server.key", files.key + ": does not match Server.certificate " + files.certificate);
    throw TlsFileError("Server.key", files.key + ": not a PEM private key (" + f.text() + ")");
  }
  if (SSL_CTX_check_private_key(ctx) != 1)
    throw TlsFileError("Server.key", files.key + ": does not match Server.certificate " + files.certificate);
  if (SSL_CTX_load_verify_locations(ctx, files.ca.c_str(), nullptr) != 1)
    throw TlsFileError("Server.ca", files.ca + ": not a PEM certificate (" + lastError() + ")");
  // Both directions: a peer without a certificate from our CA is refused.
  SSL_CTX_set_verify(ctx, SSL_VERIFY_PEER | SSL_VERIFY_FAIL_IF_NO_PEER_CERT, nullptr);
  return tls;
}

}  // namespace aura::net
