#include "soty/host/serial.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "soty/core/error.hpp"

namespace soty::host {

std::uint8_t Crc8(std::span<const std::uint8_t> bytes) {
  std::uint8_t crc = 0;
  for (std::uint8_t b : bytes) {
    crc ^= b;
    for (int i = 0; i < 8; ++i)
      crc = static_cast<std::uint8_t>((crc & 0x80) ? (crc << 1) ^ 0x07 : crc << 1);
  }
  return crc;
}

SerialFrame EncodeSerialFrame(std::uint8_t robot_id, const link::Packet& packet) {
  SerialFrame f{kSerialSync, robot_id, packet[0], packet[1], packet[2], 0};
  f[5] = Crc8(std::span<const std::uint8_t>(f.data() + 1, 4));
  return f;
}

std::optional<ReceivedFrame> SerialFrameParser::Push(std::uint8_t byte) {
  if (size_ == 0 && byte != kSerialSync) {
    ++skipped_bytes_;
    return std::nullopt;
  }
  buffer_[static_cast<std::size_t>(size_++)] = byte;
  if (size_ < kSerialFrameSize) return std::nullopt;
  if (Crc8(std::span<const std::uint8_t>(buffer_.data() + 1, 4)) == buffer_[5]) {
    size_ = 0;
    return ReceivedFrame{buffer_[1], {buffer_[2], buffer_[3], buffer_[4]}};
  }
  // Corrupted or a false sync: drop the sync byte and rescan the rest for the next one.
  ++bad_frames_;
  const std::array<std::uint8_t, kSerialFrameSize> rest = buffer_;
  size_ = 0;
  ++skipped_bytes_;
  std::optional<ReceivedFrame> out;
  for (int i = 1; i < kSerialFrameSize; ++i) {
    if (auto f = Push(rest[static_cast<std::size_t>(i)])) out = f;
  }
  return out;
}

namespace {

speed_t BaudConstant(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    default:
      return B0;
  }
}

}  // namespace

bool IsSupportedBaud(int baud) {
  return BaudConstant(baud) != B0;
}

SerialPort::SerialPort(const std::string& device, int baud) {
  const speed_t speed = BaudConstant(baud);
  if (speed == B0) throw UsageError("`baud` " + std::to_string(baud) + " is not supported");
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw DataError(device, "", std::string("cannot open: ") + std::strerror(errno));
  termios t{};
  if (::tcgetattr(fd_, &t) != 0) {
    const std::string e = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    throw DataError(device, "", "not a serial device: " + e);
  }
  ::cfmakeraw(&t);  // no echo, no line editing, no output processing, 8 bits
  t.c_cflag &= ~static_cast<tcflag_t>(PARENB | CSTOPB | CSIZE | CRTSCTS);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed);
  ::cfsetospeed(&t, speed);
  if (::tcsetattr(fd_, TCSANOW, &t) != 0) {
    const std::string e = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    throw DataError(device, "", "cannot configure 8N1 at " + std::to_string(baud) + ": " + e);
  }
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);  // no tcdrain: with nobody reading it could wait forever
}

bool SerialPort::Write(std::span<const std::uint8_t> bytes) {
  int queued = 0;
  // Refuse a frame that would only partly fit, so the stream never holds a cut frame.
  if (::ioctl(fd_, TIOCOUTQ, &queued) == 0 && queued > 4096) {
    ++dropped_;
    return false;
  }
  const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
  if (n != static_cast<ssize_t>(bytes.size())) {
    ++dropped_;
    return false;
  }
  return true;
}

}  // namespace soty::host
