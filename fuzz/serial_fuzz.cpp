// The serial frame parser (host::SerialFrameParser), byte by byte as a robot's UART (or the
// radio bridge) delivers them. Every frame it returns must be one EncodeSerialFrame makes
// from its id and command (sync byte, CRC-8 right), and its counters must add up: no byte is
// in two frames.
// soty-modules: link
// soty-sources: host/serial.cpp
#include <cstdlib>

#include "fuzz_util.hpp"
#include "soty/host/serial.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return soty::fuzz::Run(data, size, [](std::span<const std::uint8_t> bytes) {
    soty::host::SerialFrameParser parser;
    long long frames = 0;
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      const auto f = parser.Push(bytes[i]);
      if (!f) continue;
      ++frames;
      if (i + 1 < soty::host::kSerialFrameSize) std::abort();
      const soty::host::SerialFrame e = soty::host::EncodeSerialFrame(f->robot_id, f->packet);
      for (int j = 0; j < soty::host::kSerialFrameSize; ++j)
        if (bytes[i + 1 - soty::host::kSerialFrameSize + j] != e[j]) std::abort();
    }
    const long long used = frames * soty::host::kSerialFrameSize + parser.skipped_bytes();
    if (used > static_cast<long long>(bytes.size()) || parser.bad_frames() < 0) std::abort();
  });
}
