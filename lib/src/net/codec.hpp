#pragma once
// The net module's one way to turn datagrams into protobuf messages and back (private).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "soty/net/firasim.hpp"  // kMaxDatagram

namespace soty::net::detail {

/// Parses with protobuf, which never crashes on any input; the length limit comes first.
/// Fills *why (if not null) and returns false for an oversized or malformed datagram.
template <typename Message>
bool Parse(std::span<const std::uint8_t> bytes, Message* m, std::string* why) {
  auto fail = [why](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (bytes.size() > kMaxDatagram)
    return fail("datagram of " + std::to_string(bytes.size()) + " bytes, longer than " +
                std::to_string(kMaxDatagram));
  if (!m->ParseFromArray(bytes.data(), static_cast<int>(bytes.size())))
    return fail("not a valid " + m->GetTypeName() + " message");
  return true;
}

template <typename Message>
std::vector<std::uint8_t> Serialize(const Message& m) {
  std::vector<std::uint8_t> out(m.ByteSizeLong());
  m.SerializeToArray(out.data(), static_cast<int>(out.size()));
  return out;
}

}  // namespace soty::net::detail
