#pragma once
// UDP sockets for the match host: ADDR:PORT endpoints, unicast and multicast, non-blocking
// receive with a timeout, datagrams longer than a limit detected (not silently cut). RAII:
// the socket closes with the object. Throws UsageError for a bad address, Error for a socket
// call that fails (naming the call, the address and errno's text).
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace soty::net {

struct Endpoint {
  std::string host = "127.0.0.1";  ///< dotted IPv4 address
  std::uint16_t port = 0;
  bool IsMulticast() const;      ///< 224.0.0.0/4
  std::string ToString() const;  ///< "ADDR:PORT"
  bool operator==(const Endpoint&) const = default;
};

/// Parses "ADDR:PORT" (dotted IPv4, port 1-65535). nullopt and *why on failure.
std::optional<Endpoint> ParseEndpoint(std::string_view text, std::string* why = nullptr);

/// One received datagram.
struct Datagram {
  std::size_t size = 0;       ///< bytes in `data` (at most the socket's limit)
  std::size_t wire_size = 0;  ///< the datagram's real length; > size means it was oversized
  std::chrono::steady_clock::time_point received;  ///< taken right after the receive call
  bool oversized() const { return wire_size > size; }
};

class UdpSocket {
 public:
  /// An unbound socket for sending only.
  UdpSocket();
  /// Bound to `local` for receiving: a unicast address binds that address; a multicast group
  /// binds the port (SO_REUSEADDR, so several programs on one machine can listen) and joins
  /// the group on `interface_address` (default any).
  static UdpSocket Listen(const Endpoint& local, const std::string& interface_address = "0.0.0.0");
  ~UdpSocket();
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// Sends one datagram; multicast goes out with TTL 1 and loopback on. Returns false (and
  /// counts nothing) when the kernel refuses it right now (buffer full, no route): a real-time
  /// sender drops rather than blocks.
  bool SendTo(const Endpoint& to, std::span<const std::uint8_t> bytes);
  /// Waits up to `timeout` for a datagram and copies at most buffer.size() bytes of it.
  /// nullopt on timeout or when interrupted by a signal (the caller checks its stop flag).
  std::optional<Datagram> Receive(std::span<std::uint8_t> buffer,
                                  std::chrono::microseconds timeout);
  std::uint16_t local_port() const;  ///< the bound port (0 if unbound)
  int fd() const { return fd_; }

 private:
  explicit UdpSocket(int fd) : fd_(fd) {}
  int fd_ = -1;
};

/// Binds a receiving socket for option `flag`; a bind that fails (port in use, address not on
/// this machine) throws UsageError naming the flag and the address.
UdpSocket ListenFor(const std::string& flag, const Endpoint& at);

}  // namespace soty::net
