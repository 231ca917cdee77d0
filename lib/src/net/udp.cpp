#include "soty/net/udp.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>

#include "soty/core/error.hpp"

namespace soty::net {

namespace {

[[noreturn]] void Throw(const std::string& call, const std::string& what) {
  throw Error(call + " (" + what + "): " + std::strerror(errno));
}

sockaddr_in ToSockaddr(const Endpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(e.port);
  if (inet_pton(AF_INET, e.host.c_str(), &a.sin_addr) != 1)
    throw UsageError("not an IPv4 address: '" + e.host + "'");
  return a;
}

}  // namespace

bool Endpoint::IsMulticast() const {
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) != 1) return false;
  return (ntohl(a.s_addr) >> 28) == 0xE;
}

std::string Endpoint::ToString() const {
  return host + ":" + std::to_string(port);
}

std::optional<Endpoint> ParseEndpoint(std::string_view text, std::string* why) {
  auto fail = [&](const std::string& m) -> std::optional<Endpoint> {
    if (why) *why = "'" + std::string(text) + "': " + m;
    return std::nullopt;
  };
  const std::size_t colon = text.rfind(':');
  if (colon == std::string_view::npos) return fail("expected ADDR:PORT");
  Endpoint e;
  e.host = std::string(text.substr(0, colon));
  in_addr a{};
  if (inet_pton(AF_INET, e.host.c_str(), &a) != 1) return fail("not a dotted IPv4 address");
  const std::string_view port = text.substr(colon + 1);
  unsigned value = 0;
  const auto r = std::from_chars(port.data(), port.data() + port.size(), value);
  if (r.ec != std::errc() || r.ptr != port.data() + port.size() || value < 1 || value > 65535)
    return fail("port must be an integer in 1-65535");
  e.port = static_cast<std::uint16_t>(value);
  return e;
}

UdpSocket::UdpSocket() : fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
  if (fd_ < 0) Throw("socket", "UDP");
  const unsigned char ttl = 1, loop = 1;
  ::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  ::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop);
}

UdpSocket UdpSocket::Listen(const Endpoint& local, const std::string& interface_address) {
  UdpSocket s;
  const int one = 1;
  // Room for about a second of vision and whatever garbage comes with it while the reader is
  // descheduled (best effort: the kernel caps it at net.core.rmem_max).
  const int rcvbuf = 1 << 20;
  ::setsockopt(s.fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  if (local.IsMulticast()) {
    if (::setsockopt(s.fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0)
      Throw("setsockopt SO_REUSEADDR", local.ToString());
    sockaddr_in a = ToSockaddr({"0.0.0.0", local.port});
    if (::bind(s.fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
      Throw("bind", local.ToString());
    ip_mreq m{};
    m.imr_multiaddr = ToSockaddr(local).sin_addr;
    m.imr_interface = ToSockaddr({interface_address, 0}).sin_addr;
    if (::setsockopt(s.fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m) != 0)
      Throw("join multicast group", local.ToString() + " on " + interface_address);
  } else {
    sockaddr_in a = ToSockaddr(local);
    if (::bind(s.fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
      Throw("bind", local.ToString());
  }
  return s;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(other.fd_) {
  other.fd_ = -1;
}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

bool UdpSocket::SendTo(const Endpoint& to, std::span<const std::uint8_t> bytes) {
  const sockaddr_in a = ToSockaddr(to);
  const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT | MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&a), sizeof a);
  return n == static_cast<ssize_t>(bytes.size());
}

std::optional<Datagram> UdpSocket::Receive(std::span<std::uint8_t> buffer,
                                           std::chrono::microseconds timeout) {
  pollfd p{fd_, POLLIN, 0};
  const int ms = static_cast<int>((timeout.count() + 999) / 1000);
  const int r = ::poll(&p, 1, ms < 0 ? 0 : ms);
  if (r <= 0) return std::nullopt;  // timeout, or EINTR from a signal
  // MSG_TRUNC: the return value is the datagram's real length even when it was cut.
  const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT | MSG_TRUNC);
  const auto now = std::chrono::steady_clock::now();
  if (n < 0) return std::nullopt;
  Datagram d;
  d.wire_size = static_cast<std::size_t>(n);
  d.size = std::min(d.wire_size, buffer.size());
  d.received = now;
  return d;
}

std::uint16_t UdpSocket::local_port() const {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) return 0;
  return ntohs(a.sin_port);
}

UdpSocket ListenFor(const std::string& flag, const Endpoint& at) {
  try {
    return UdpSocket::Listen(at);
  } catch (const UsageError&) {
    throw;
  } catch (const Error& e) {
    // A port in use or an address not on this machine: the user's to fix, exit code 2.
    throw UsageError(flag + " " + at.ToString() + ": " + e.what());
  }
}

}  // namespace soty::net
