// Helpers for the volume-file tests: building small files (raw, gzip,
// NIfTI headers) and reading texels back.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <zlib.h>

#include "aura/Error.h"
#include "aura/Texture.h"

namespace aura::test {

template <typename T>
inline std::string encode(const std::vector<T>& values, bool bigEndian) {
  std::string out(values.size() * sizeof(T), '\0');
  for (std::size_t i = 0; i < values.size(); ++i) {
    char b[sizeof(T)];
    std::memcpy(b, &values[i], sizeof(T));
    if (bigEndian != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
    std::memcpy(&out[i * sizeof(T)], b, sizeof(T));
  }
  return out;
}

inline std::string writeFile(const std::string& dir, const std::string& name, const std::string& content) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

inline std::string deflateBytes(const std::string& data, int windowBits) {
  z_stream zs{};
  EXPECT_EQ(deflateInit2(&zs, 6, Z_DEFLATED, windowBits, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&zs, uLong(data.size())) + 32, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = uInt(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = uInt(out.size());
  EXPECT_EQ(deflate(&zs, Z_FINISH), Z_STREAM_END);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}
inline std::string gzipBytes(const std::string& data) { return deflateBytes(data, 15 + 16); }
inline std::string zlibBytes(const std::string& data) { return deflateBytes(data, 15); }

struct NiftiHeader {
  std::vector<std::int16_t> dim{3, 2, 3, 4};  // dim[0], then the sizes
  std::int16_t datatype = 4;
  std::int16_t bitpix = 16;
  glm::vec3 pixdim{1.0f};
  float voxOffset = 352.0f;
  float slope = 0.0f, inter = 0.0f;
  std::int32_t sizeofHdr = 348;
  std::string magic{"n+1\0", 4};
  bool bigEndian = false;
  float qfac = 0.0f;  // pixdim[0]
  std::int16_t qformCode = 0, sformCode = 0;
  glm::vec3 quatern{0.0f}, qoffset{0.0f};  // quatern_b, _c, _d; qoffset_x, _y, _z
  glm::mat3x4 srow{0.0f};                  // srow_x, srow_y, srow_z
};

// A NIfTI-1 header (348 bytes) plus the 4-byte empty extension field.
inline std::string niftiBytes(const NiftiHeader& h, const std::string& data) {
  std::string out(352, '\0');
  const auto put = [&](std::size_t at, auto v) {
    const std::string b = encode(std::vector{v}, h.bigEndian);
    std::memcpy(&out[at], b.data(), b.size());
  };
  put(0, h.sizeofHdr);
  for (std::size_t i = 0; i < h.dim.size(); ++i) put(40 + 2 * i, h.dim[i]);
  put(70, h.datatype);
  put(72, h.bitpix);
  put(76, h.qfac);
  for (int i = 0; i < 3; ++i) put(80 + 4 * std::size_t(i), h.pixdim[i]);
  put(252, h.qformCode);
  put(254, h.sformCode);
  for (int i = 0; i < 3; ++i) {
    put(256 + 4 * std::size_t(i), h.quatern[i]);
    put(268 + 4 * std::size_t(i), h.qoffset[i]);
    for (int j = 0; j < 4; ++j) put(280 + 16 * std::size_t(i) + 4 * std::size_t(j), h.srow[i][j]);
  }
  put(108, h.voxOffset);
  put(112, h.slope);
  put(116, h.inter);
  std::memcpy(&out[344], h.magic.data(), 4);
  return out + data;
}

inline std::vector<std::uint16_t> texels16(const Texture& t) {
  std::vector<std::uint16_t> v(t.Data().size() / 2);
  std::memcpy(v.data(), t.Data().data(), t.Data().size());
  return v;
}

inline std::vector<float> texelsFloat(const Texture& t) {
  std::vector<float> v(t.Data().size() / 4);
  std::memcpy(v.data(), t.Data().data(), t.Data().size());
  return v;
}

inline std::vector<int> texels8(const Texture& t) {
  std::vector<int> v;
  for (std::byte b : t.Data()) v.push_back(std::to_integer<int>(b));
  return v;
}

inline std::uint64_t texelSum(const Texture& t) {
  if (t.GetFormat() == Texture::Format::R8) {
    const auto v = texels8(t);
    return std::accumulate(v.begin(), v.end(), std::uint64_t(0));
  }
  const auto v = texels16(t);
  return std::accumulate(v.begin(), v.end(), std::uint64_t(0));
}

// The FileError message of f(), or a marker saying there was none.
inline std::string fileError(const std::function<void()>& f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  }
  return "(no FileError)";
}

}  // namespace aura::test
