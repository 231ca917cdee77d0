#pragma once
// A chunk of a game log through HDF5's shuffle and deflate filters, done here instead of in
// HDF5's filter pipeline, for HDF5's direct chunk write (h5::Object::WriteChunk). The bytes
// are those HDF5's filters would store: the byte shuffle of H5Z_FILTER_SHUFFLE, then one
// zlib stream at the dataset's level with zlib's defaults (windowBits 15, memLevel 8), as
// H5Z_FILTER_DEFLATE makes with compress2. What differs is the cost: one z_stream reset per
// chunk instead of compress2's allocation and table clearing, which was a third of the
// compression time of `soty-record sim` (docs/speed.md). Any HDF5 reader decodes the chunks.
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace soty::io {

class ChunkEncoder {
 public:
  /// level: gzip level 1-9 (with the shuffle filter before it, as the dataset declares);
  /// 0: no filters, the bytes go as they are.
  explicit ChunkEncoder(int level);
  ~ChunkEncoder();
  ChunkEncoder(const ChunkEncoder&) = delete;
  ChunkEncoder& operator=(const ChunkEncoder&) = delete;

  struct Encoded {
    std::span<const std::uint8_t> bytes;  ///< valid until the next Encode
    /// HDF5's filter mask (bit i set: filter i skipped); 0, every filter ran.
    std::uint32_t filter_mask = 0;
  };
  /// `raw` holds whole elements of `element_size` bytes (a chunk, padded to its full shape).
  Encoded Encode(std::span<const std::uint8_t> raw, std::size_t element_size);

 private:
  int level_;
  z_stream z_{};
  bool z_ready_ = false;
  std::vector<std::uint8_t> shuffled_, out_;
};

/// HDF5's byte shuffle: byte b of element i goes to b * n + i (n = raw.size() / element_size).
void ShuffleBytes(std::span<const std::uint8_t> raw, std::size_t element_size,
                  std::span<std::uint8_t> out);

}  // namespace soty::io
