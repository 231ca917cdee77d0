#include "io/chunk_encoder.hpp"

#include <cstring>

#include "soty/core/check.hpp"

namespace soty::io {

void ShuffleBytes(std::span<const std::uint8_t> raw, std::size_t element_size,
                  std::span<std::uint8_t> out) {
  const std::size_t n = raw.size() / element_size;
  SOTY_CHECK(out.size() >= n * element_size, "shuffle output too small");
  if (element_size == 1) {
    std::memcpy(out.data(), raw.data(), n);
    return;
  }
  const std::uint8_t* in = raw.data();
  if (element_size == 8) {  // doubles: one pass, eight planes
    std::uint8_t* p = out.data();
    for (std::size_t i = 0; i < n; ++i, in += 8) {
      for (std::size_t b = 0; b < 8; ++b) p[b * n + i] = in[b];
    }
    in = raw.data();
  } else {
    for (std::size_t b = 0; b < element_size; ++b) {
      std::uint8_t* plane = out.data() + b * n;
      for (std::size_t i = 0; i < n; ++i) plane[i] = in[i * element_size + b];
    }
  }
  // HDF5 leaves the bytes past the last whole element where they are.
  std::memcpy(out.data() + n * element_size, in + n * element_size, raw.size() - n * element_size);
}

ChunkEncoder::ChunkEncoder(int level) : level_(level) {
  SOTY_CHECK(level >= 0 && level <= 9, "deflate level must be in [0, 9]");
  if (level_ > 0) {
    SOTY_CHECK(deflateInit(&z_, level_) == Z_OK, "zlib: deflateInit failed");
    z_ready_ = true;
  }
}

ChunkEncoder::~ChunkEncoder() {
  if (z_ready_) deflateEnd(&z_);
}

ChunkEncoder::Encoded ChunkEncoder::Encode(std::span<const std::uint8_t> raw,
                                           std::size_t element_size) {
  if (level_ == 0) return {raw, 0};
  shuffled_.resize(raw.size());
  ShuffleBytes(raw, element_size, shuffled_);
  // As HDF5's deflate filter: the zlib stream whatever its size (larger than its input for
  // bytes deflate cannot shorten).
  out_.resize(deflateBound(&z_, static_cast<uLong>(shuffled_.size())));
  SOTY_CHECK(deflateReset(&z_) == Z_OK, "zlib: deflateReset failed");
  z_.next_in = shuffled_.data();
  z_.avail_in = static_cast<uInt>(shuffled_.size());
  z_.next_out = out_.data();
  z_.avail_out = static_cast<uInt>(out_.size());
  SOTY_CHECK(deflate(&z_, Z_FINISH) == Z_STREAM_END, "zlib: deflate failed");
  return {std::span<const std::uint8_t>(out_.data(), z_.total_out), 0};
}

}  // namespace soty::io
