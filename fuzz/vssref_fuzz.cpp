// The VSSReferee datagram decoders (net::DecodeRefereeCommand, net::DecodePlacement) on the
// same bytes, as the match host receives referee commands and `--referee-out` peers receive
// placements. A decoded message must survive a round trip (encode, decode: the same message).
// soty-modules: net
#include <cstdlib>

#include "fuzz_util.hpp"
#include "soty/net/vssref.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return soty::fuzz::Run(data, size, [](std::span<const std::uint8_t> bytes) {
    std::string why;
    if (const auto c = soty::net::DecodeRefereeCommand(bytes, &why)) {
      if (c->quadrant < 0 || c->quadrant > 4) std::abort();
      const auto again = soty::net::DecodeRefereeCommand(soty::net::EncodeRefereeCommand(*c));
      if (!again || !(*again == *c)) std::abort();
    } else if (why.empty()) {
      std::abort();  // a refusal always says why
    }
    why.clear();
    if (const auto p = soty::net::DecodePlacement(bytes, &why)) {
      const auto again = soty::net::DecodePlacement(soty::net::EncodePlacement(*p));
      if (!again || !(*again == *p)) std::abort();
    } else if (why.empty()) {
      std::abort();
    }
  });
}
