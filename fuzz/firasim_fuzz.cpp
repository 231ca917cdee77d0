// The FIRASim datagram decoders (net::DecodeEnvironment, net::DecodeTeamPacket) on the same
// bytes, as the match host (vision) and `soty-play serve` (team packets) receive them. A
// decoded message must be valid (finite, within kMaxCoordinate) and survive a round trip:
// encoding it and decoding again gives the same message.
// soty-modules: net
#include <cmath>
#include <cstdlib>

#include "fuzz_util.hpp"
#include "soty/net/firasim.hpp"

namespace {

void RequireValue(double v) {
  if (!std::isfinite(v) || std::abs(v) > soty::net::kMaxCoordinate) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return soty::fuzz::Run(data, size, [](std::span<const std::uint8_t> bytes) {
    std::string why;
    if (const auto env = soty::net::DecodeEnvironment(bytes, &why)) {
      if (!env->has_frame) std::abort();
      for (const auto* team : {&env->yellow, &env->blue})
        for (const soty::net::RobotState& r : *team) {
          RequireValue(r.x);
          RequireValue(r.y);
        }
      RequireValue(env->ball.x);
      RequireValue(env->ball.y);
      const auto again = soty::net::DecodeEnvironment(soty::net::EncodeEnvironment(*env));
      if (!again || !(*again == *env)) std::abort();
    } else if (why.empty()) {
      std::abort();  // a refusal always says why
    }
    why.clear();
    if (const auto packet = soty::net::DecodeTeamPacket(bytes, &why)) {
      for (const soty::net::WheelCommand& c : packet->commands) {
        RequireValue(c.wheel_left);
        RequireValue(c.wheel_right);
      }
      const auto again = soty::net::DecodeTeamPacket(soty::net::EncodeTeamPacket(*packet));
      if (!again || !(*again == *packet)) std::abort();
    } else if (why.empty()) {
      std::abort();
    }
  });
}
