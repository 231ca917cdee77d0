// Loopback UDP only (127.0.0.1): send and receive, oversized datagrams seen, address parsing.
#include "soty/net/udp.hpp"

#include <gtest/gtest.h>

namespace soty::net {
namespace {

TEST(Udp, ParsesEndpoints) {
  std::string why;
  const auto e = ParseEndpoint("224.0.0.1:10002", &why);
  ASSERT_TRUE(e) << why;
  EXPECT_EQ(e->host, "224.0.0.1");
  EXPECT_EQ(e->port, 10002);
  EXPECT_TRUE(e->IsMulticast());
  EXPECT_FALSE(ParseEndpoint("127.0.0.1:20011")->IsMulticast());
  EXPECT_FALSE(ParseEndpoint("localhost:1", &why));
  EXPECT_FALSE(ParseEndpoint("127.0.0.1", &why));
  EXPECT_FALSE(ParseEndpoint("127.0.0.1:0", &why));
  EXPECT_FALSE(ParseEndpoint("127.0.0.1:70000", &why));
  EXPECT_FALSE(ParseEndpoint("127.0.0.1:12x", &why));
  EXPECT_NE(why.find("port"), std::string::npos);
}

TEST(Udp, LoopbackSendReceiveAndOversized) {
  UdpSocket rx = UdpSocket::Listen({"127.0.0.1", 0});
  const Endpoint to{"127.0.0.1", rx.local_port()};
  ASSERT_NE(to.port, 0);
  UdpSocket tx;
  const std::vector<std::uint8_t> small = {1, 2, 3};
  ASSERT_TRUE(tx.SendTo(to, small));
  std::vector<std::uint8_t> buf(16);
  auto d = rx.Receive(buf, std::chrono::milliseconds(2000));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->size, 3u);
  EXPECT_FALSE(d->oversized());
  EXPECT_EQ(buf[2], 3);
  const std::vector<std::uint8_t> big(100, 7);
  ASSERT_TRUE(tx.SendTo(to, big));
  d = rx.Receive(buf, std::chrono::milliseconds(2000));
  ASSERT_TRUE(d);
  EXPECT_TRUE(d->oversized());
  EXPECT_EQ(d->wire_size, 100u);
  EXPECT_EQ(d->size, 16u);
  // Nothing more: a timeout.
  EXPECT_FALSE(rx.Receive(buf, std::chrono::milliseconds(20)));
}

}  // namespace
}  // namespace soty::net
