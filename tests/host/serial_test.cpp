// The serial frame: CRC-8 check value, framing, resynchronisation, and the bytes read back
// through a pseudo-terminal (posix_openpt) exactly as a robot's UART would see them.
#include "soty/host/serial.hpp"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <string>

#include "soty/core/error.hpp"

namespace soty::host {
namespace {

TEST(SerialFrame, Crc8CheckValueAndLayout) {
  const std::string check = "123456789";
  EXPECT_EQ(Crc8(std::span(reinterpret_cast<const std::uint8_t*>(check.data()), check.size())),
            0xF4);  // CRC-8 (poly 0x07) check value
  const SerialFrame f = EncodeSerialFrame(3, {0x80, 0x7F, 0x52});
  EXPECT_EQ(f[0], kSerialSync);
  EXPECT_EQ(f[1], 3);
  EXPECT_EQ(f[2], 0x80);
  EXPECT_EQ(f[3], 0x7F);
  EXPECT_EQ(f[4], 0x52);
  EXPECT_EQ(f[5], Crc8(std::span(f.data() + 1, 4)));
  EXPECT_EQ(f[5], 0xE9);  // the example in docs/formats.md
}

TEST(SerialFrame, ParserFindsFramesInNoiseAndDropsCorruptOnes) {
  SerialFrameParser p;
  std::vector<std::uint8_t> stream = {0x00, kSerialSync, 0x13};  // noise, a false sync
  const SerialFrame a = EncodeSerialFrame(1, {kSerialSync, kSerialSync, 0x01});
  SerialFrame bad = EncodeSerialFrame(2, {10, 20, 30});
  bad[3] ^= 0x10;  // one bit flipped on the line
  const SerialFrame c = EncodeSerialFrame(0, {0xFF, 0x00, 0x70});
  stream.insert(stream.end(), a.begin(), a.end());
  stream.insert(stream.end(), bad.begin(), bad.end());
  stream.insert(stream.end(), c.begin(), c.end());
  std::vector<ReceivedFrame> got;
  for (std::uint8_t b : stream)
    if (auto f = p.Push(b)) got.push_back(*f);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], (ReceivedFrame{1, {kSerialSync, kSerialSync, 0x01}}));
  EXPECT_EQ(got[1], (ReceivedFrame{0, {0xFF, 0x00, 0x70}}));
  EXPECT_GE(p.bad_frames(), 1);
}

TEST(SerialPort, FramesReadBackThroughAPseudoTerminal) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  const std::string slave = ptsname(master);
  {
    SerialPort port(slave, 115200);
    termios t{};
    ASSERT_EQ(tcgetattr(port.fd(), &t), 0);
    EXPECT_EQ(t.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
    EXPECT_EQ(t.c_cflag & PARENB, 0u);
    EXPECT_EQ(t.c_cflag & CSTOPB, 0u);
    EXPECT_EQ(cfgetospeed(&t), static_cast<speed_t>(B115200));
    EXPECT_EQ(t.c_oflag & OPOST, 0u);  // raw: 0x0A is not turned into CR LF
    std::vector<std::uint8_t> sent;
    for (int i = 0; i < 50; ++i) {
      const SerialFrame f = EncodeSerialFrame(
          static_cast<std::uint8_t>(i % 3),
          {static_cast<std::uint8_t>(i), 0x0A, static_cast<std::uint8_t>(0x0D + i)});
      ASSERT_TRUE(port.Write(f));
      sent.insert(sent.end(), f.begin(), f.end());
    }
    std::vector<std::uint8_t> got;
    while (got.size() < sent.size()) {
      pollfd pf{master, POLLIN, 0};
      ASSERT_GT(poll(&pf, 1, 2000), 0) << "timed out after " << got.size() << " bytes";
      std::uint8_t buf[512];
      const ssize_t n = read(master, buf, sizeof buf);
      ASSERT_GT(n, 0);
      got.insert(got.end(), buf, buf + n);
    }
    EXPECT_EQ(got, sent);
    SerialFrameParser parser;
    int frames = 0;
    for (std::uint8_t b : got)
      if (parser.Push(b)) ++frames;
    EXPECT_EQ(frames, 50);
  }
  close(master);
}

TEST(SerialPort, RefusesBadBaudAndMissingDevice) {
  EXPECT_THROW(SerialPort("/dev/null", 12345), UsageError);
  EXPECT_THROW(SerialPort("/nonexistent/tty", 115200), DataError);
  EXPECT_THROW(SerialPort("/dev/null", 115200), DataError);  // not a terminal
}

}  // namespace
}  // namespace soty::host
