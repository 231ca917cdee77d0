// The 3-byte robot command decoder (link::Decode) on both field presets. A decoded command
// must encode back to a packet that decodes to the same command (the reserved bit aside).
// soty-modules: link
#include <cstdlib>

#include "fuzz_util.hpp"
#include "soty/link/command.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size != 3) return -1;  // not a packet: keep it out of the corpus
  return soty::fuzz::Run(data, size, [](std::span<const std::uint8_t> bytes) {
    const soty::link::Packet p = {bytes[0], bytes[1], bytes[2]};
    for (const char* name : {"mirosot96", "vss3v3"}) {
      const soty::FieldGeometry field = *soty::FieldGeometry::FromName(name);
      const soty::link::RobotCommand c = soty::link::Decode(field, p);
      if (!(soty::link::Decode(field, soty::link::Encode(field, c)) == c)) std::abort();
    }
  });
}
