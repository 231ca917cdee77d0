#pragma once
// The radio link to robots that run the firmware on board (the paper's vision-based scheme):
// the 3-byte command (soty/link/command.hpp) framed for a byte stream, a serial port (termios,
// 8N1, raw) and a stream parser for the robot side and for tests. The frame (docs/formats.md,
// "Serial frame"), 6 bytes:
//   byte 0     kSerialSync (0xA5)
//   byte 1     robot id (0..255)
//   bytes 2-4  the 3-byte command, as link::Encode gives it
//   byte 5     CRC-8 (polynomial 0x07, initial value 0, no reflection, no final XOR) of bytes 1-4
// The paper gives no framing; a real link needs one to find the start of a command and to
// drop a corrupted one. The same frames go over UDP to a radio bridge (one frame a datagram).
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "soty/link/command.hpp"

namespace soty::host {

inline constexpr std::uint8_t kSerialSync = 0xA5;
inline constexpr int kSerialFrameSize = 6;
using SerialFrame = std::array<std::uint8_t, kSerialFrameSize>;

/// CRC-8, polynomial x^8 + x^2 + x + 1 (0x07), initial 0: CRC-8 of "123456789" is 0xF4.
std::uint8_t Crc8(std::span<const std::uint8_t> bytes);
SerialFrame EncodeSerialFrame(std::uint8_t robot_id, const link::Packet& packet);

struct ReceivedFrame {
  std::uint8_t robot_id = 0;
  link::Packet packet{};
  bool operator==(const ReceivedFrame&) const = default;
};

/// Finds frames in a byte stream: resynchronises on the sync byte, drops frames whose CRC
/// does not match (counted) and the bytes before a sync byte (counted).
class SerialFrameParser {
 public:
  /// Feeds one byte; returns a frame when this byte completes a valid one.
  std::optional<ReceivedFrame> Push(std::uint8_t byte);
  long long bad_frames() const { return bad_frames_; }        ///< CRC mismatches
  long long skipped_bytes() const { return skipped_bytes_; }  ///< bytes outside any frame

 private:
  std::array<std::uint8_t, kSerialFrameSize> buffer_{};
  int size_ = 0;
  long long bad_frames_ = 0;
  long long skipped_bytes_ = 0;
};

/// True for the rates SerialPort accepts: 9600, 19200, 38400, 57600, 115200, 230400, 460800,
/// 921600 (bits per second).
bool IsSupportedBaud(int baud);

/// A serial device opened raw, 8 data bits, no parity, 1 stop bit, no flow control, at `baud`
/// both ways; writes never block (a frame the driver cannot take now is dropped and counted).
class SerialPort {
 public:
  /// Throws UsageError for an unsupported baud, DataError (naming the device) if it cannot be
  /// opened or configured.
  SerialPort(const std::string& device, int baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  /// Writes all bytes or none (returns false when the driver's buffer is full).
  bool Write(std::span<const std::uint8_t> bytes);
  long long dropped() const { return dropped_; }  ///< writes refused so far
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
  long long dropped_ = 0;
};

}  // namespace soty::host
