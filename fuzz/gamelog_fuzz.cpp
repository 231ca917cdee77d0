// The game log reader (io::ReadGameLog) on an HDF5 file image: every input must read or be
// refused with a soty::Error.
// soty-modules: io
#include "fuzz_util.hpp"
#include "soty/io/gamelog.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return soty::fuzz::Run(data, size, [](std::span<const std::uint8_t> bytes) {
    const soty::io::GameLog log = soty::io::ReadGameLogImage(bytes, "GAME.h5");
    soty::io::RequireFrames(log, "GAME.h5");
    // Every robot of every frame is addressable as the readers promise.
    double sum = 0.0;
    for (std::int64_t i = 0; i < log.num_frames(); ++i)
      for (int k = 0; k < log.header.num_robots(); ++k) sum += log.robot(i, k).heading;
    (void)sum;
  });
}
