// Little-endian binary writing and bounds-checked reading, shared by the
// message codec and the scene serialization, and the unchecked LoadAt and
// StoreAt for code that has checked the bounds itself.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace aura {

static_assert(std::endian::native == std::endian::little,
              "Aura's wire format is little-endian; add byte swapping for this host");

// Malformed bytes: what() says what was being read and what was wrong.
class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The value stored at p in the host's (little-endian) byte order, at any
// alignment; the caller has checked that sizeof(T) bytes are there.
template <class T>
  requires std::is_trivially_copyable_v<T>
T LoadAt(const std::byte* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <class T>
  requires std::is_trivially_copyable_v<T>
void StoreAt(std::byte* p, T v) {
  std::memcpy(p, &v, sizeof v);
}

class ByteWriter {
 public:
  template <class T>
    requires std::is_arithmetic_v<T> || std::is_enum_v<T>
  void Put(T v) {
    const auto* p = reinterpret_cast<const std::byte*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof v);
  }
  void PutBytes(std::span<const std::byte> b) { bytes_.insert(bytes_.end(), b.begin(), b.end()); }
  void PutString(const std::string& s) {
    Put(std::uint32_t(s.size()));
    PutBytes(std::as_bytes(std::span(s.data(), s.size())));
  }
  template <class T>
  void PutArray(const T* values, std::size_t n) {  // raw arithmetic array, no count
    PutBytes(std::as_bytes(std::span(values, n)));
  }
  void Reserve(std::size_t n) { bytes_.reserve(n); }
  std::vector<std::byte>& Bytes() { return bytes_; }
  std::vector<std::byte> Take() { return std::move(bytes_); }
  std::size_t Size() const { return bytes_.size(); }

 private:
  std::vector<std::byte> bytes_;
};

class ByteReader {
 public:
  ByteReader(std::span<const std::byte> bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}

  template <class T>
    requires std::is_arithmetic_v<T> || std::is_enum_v<T>
  T Get(const char* field) {
    return LoadAt<T>(need(sizeof(T), field));
  }
  std::span<const std::byte> GetBytes(std::size_t n, const char* field) {
    const std::byte* p = need(n, field);
    return {p, n};
  }
  std::string GetString(const char* field, std::size_t maxLength = 1u << 20) {
    const auto n = Get<std::uint32_t>(field);
    if (n > maxLength) Fail(std::string(field) + ": length " + std::to_string(n) + " exceeds " + std::to_string(maxLength));
    const auto b = GetBytes(n, field);
    return std::string(reinterpret_cast<const char*>(b.data()), b.size());
  }
  template <class T>
  void GetArray(T* out, std::size_t n, const char* field) {
    const std::byte* p = need(n * sizeof(T), field);
    if (n > 0) std::memcpy(out, p, n * sizeof(T));  // an empty array's out and p may be null
  }
  std::size_t Remaining() const { return bytes_.size() - pos_; }
  void ExpectEnd() const {
    if (Remaining() != 0) Fail(std::to_string(Remaining()) + " unexpected bytes at the end");
  }
  [[noreturn]] void Fail(const std::string& why) const { throw DecodeError(what_ + ": " + why); }

 private:
  const std::byte* need(std::size_t n, const char* field) {
    if (n > Remaining())
      Fail(std::string(field) + ": truncated (need " + std::to_string(n) + " bytes, " +
           std::to_string(Remaining()) + " left)");
    const std::byte* p = bytes_.data() + pos_;
    pos_ += n;
    return p;
  }

  std::span<const std::byte> bytes_;
  std::string what_;
  std::size_t pos_ = 0;
};

}  // namespace aura
