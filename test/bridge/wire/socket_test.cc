#include "bridge/wire/socket.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "bridge/wire/gs_stream.h"

namespace hexsim::wire {
namespace {

using gs::Packet;
using gs::PacketChannel;

std::string ErrorOf(const std::string& url) {
  try {
    ParseLinkUrl(url);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

Packet Request(uint32_t seq, int64_t t1_us) {
  Packet p;
  p.sequence = seq;
  p.body = gs::TimeSyncRequestMsg{t1_us};
  return p;
}

// Drains `channel` until `count` packets arrived or about 2 s passed.
std::vector<Packet> ReceiveCount(PacketChannel& channel, size_t count) {
  std::vector<Packet> got;
  for (int i = 0; i < 200 && got.size() < count; ++i) {
    channel.link().WaitReadable(10);
    channel.Drain(&got);
  }
  return got;
}

TEST(LinkUrlTest, ParsesTcpAndUdp) {
  LinkUrl u = ParseLinkUrl("tcp://127.0.0.1:5005");
  EXPECT_EQ(u.protocol, LinkProtocol::kTcp);
  EXPECT_EQ(u.host, "127.0.0.1");
  EXPECT_EQ(u.port, 5005);
  EXPECT_EQ(u.ToString(), "tcp://127.0.0.1:5005");
  u = ParseLinkUrl("udp://0.0.0.0:0");
  EXPECT_EQ(u.protocol, LinkProtocol::kUdp);
  EXPECT_EQ(u.port, 0);
  EXPECT_EQ(ParseLinkUrl("tcp://localhost:65535").host, "127.0.0.1");
}

TEST(LinkUrlTest, ErrorsQuoteTheTextAndThePart) {
  EXPECT_NE(ErrorOf("127.0.0.1:5005").find("'127.0.0.1:5005'"), std::string::npos);
  EXPECT_NE(ErrorOf("http://1.2.3.4:80").find("scheme 'http'"), std::string::npos);
  EXPECT_NE(ErrorOf("tcp://1.2.3.4").find("missing ':PORT'"), std::string::npos);
  EXPECT_NE(ErrorOf("tcp://:5").find("missing host"), std::string::npos);
  EXPECT_NE(ErrorOf("tcp://ground:5").find("host 'ground'"), std::string::npos);
  EXPECT_NE(ErrorOf("tcp://1.2.3.4:70000").find("port '70000'"), std::string::npos);
  EXPECT_NE(ErrorOf("tcp://1.2.3.4:12x").find("port '12x'"), std::string::npos);
  EXPECT_NE(ErrorOf("udp://1.2.3.4:").find("port ''"), std::string::npos);
  EXPECT_THROW(ConnectLink("tcp://127.0.0.1:0"), std::invalid_argument);
}

TEST(SocketTest, PortInUseNamesTheUrl) {
  auto first = ListenLink("tcp://127.0.0.1:0");
  const std::string url = first->local_url();
  try {
    ListenLink(url);
    FAIL() << "second listen on " << url << " succeeded";
  } catch (const SocketError& e) {
    EXPECT_NE(std::string(e.what()).find(url), std::string::npos);
  }
}

TEST(SocketTest, TcpListenConnectAndExchangePackets) {
  PacketChannel server(ListenLink("tcp://127.0.0.1:0"));
  const std::string url = server.link().local_url();
  EXPECT_NE(ParseLinkUrl(url).port, 0);
  PacketChannel client(ConnectLink(url));
  ASSERT_TRUE(client.link().WaitConnected(2000));
  ASSERT_TRUE(server.link().WaitConnected(2000));
  for (uint32_t i = 1; i <= 50; ++i) ASSERT_TRUE(client.Send(Request(i, 1000 * i)));
  std::vector<Packet> got = ReceiveCount(server, 50);
  ASSERT_EQ(got.size(), 50U);
  for (uint32_t i = 1; i <= 50; ++i) {
    EXPECT_EQ(got[i - 1].sequence, i);
    EXPECT_EQ(std::get<gs::TimeSyncRequestMsg>(got[i - 1].body).t1_vehicle_us, 1000 * i);
  }
  // And back the other way.
  ASSERT_TRUE(server.Send(Request(99, 5)));
  got = ReceiveCount(client, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].sequence, 99U);
  EXPECT_EQ(server.decoder_stats().total_rejected(), 0U);
}

TEST(SocketTest, ReadySaysWhenThereIsSomethingToReceiveOrAccept) {
  PacketChannel server(ListenLink("tcp://127.0.0.1:0"));
  EXPECT_FALSE(server.link().Ready());  // nobody has connected
  auto client = std::make_unique<PacketChannel>(ConnectLink(server.link().local_url()));
  ASSERT_TRUE(client->link().WaitConnected(2000));
  // A pending connection is something to do.
  for (int i = 0; i < 100 && !server.link().Ready(); ++i) server.link().WaitReadable(10);
  EXPECT_TRUE(server.link().Ready());
  ASSERT_TRUE(server.link().WaitConnected(2000));
  EXPECT_FALSE(server.link().Ready());
  EXPECT_FALSE(client->link().Ready());
  ASSERT_TRUE(client->Send(Request(1, 10)));
  for (int i = 0; i < 100 && !server.link().Ready(); ++i) server.link().WaitReadable(10);
  EXPECT_TRUE(server.link().Ready());
  EXPECT_EQ(ReceiveCount(server, 1).size(), 1u);
  EXPECT_FALSE(server.link().Ready());
  // A peer that went away is something to notice.
  client.reset();
  for (int i = 0; i < 100 && !server.link().Ready(); ++i) server.link().WaitReadable(10);
  EXPECT_TRUE(server.link().Ready());
}

TEST(SocketTest, AClientIsReadyWhileItHasAConnectionToMakeOrData) {
  auto server = std::make_unique<PacketChannel>(ListenLink("tcp://127.0.0.1:0"));
  PacketChannel client(ConnectLink(server->link().local_url()));
  ASSERT_TRUE(client.link().WaitConnected(2000));
  ASSERT_TRUE(server->link().WaitConnected(2000));
  EXPECT_FALSE(client.link().Ready());
  ASSERT_TRUE(server->Send(Request(1, 10)));
  for (int i = 0; i < 100 && !client.link().Ready(); ++i) client.link().WaitReadable(10);
  EXPECT_TRUE(client.link().Ready());
  EXPECT_EQ(ReceiveCount(client, 1).size(), 1u);
  EXPECT_FALSE(client.link().Ready());
  // The server goes away: the client notices on its next drain and is ready to retry.
  server.reset();
  for (int i = 0; i < 100 && client.link().connected(); ++i) {
    client.link().WaitReadable(10);
    std::vector<Packet> got;
    client.Drain(&got);
  }
  EXPECT_FALSE(client.link().connected());
  EXPECT_TRUE(client.link().Ready());
}

TEST(SocketTest, UdpReadyOnlyWithADatagramWaiting) {
  PacketChannel server(ListenLink("udp://127.0.0.1:0"));
  PacketChannel client(ConnectLink(server.link().local_url()));
  EXPECT_FALSE(server.link().Ready());
  ASSERT_TRUE(client.Send(Request(1, 10)));
  for (int i = 0; i < 100 && !server.link().Ready(); ++i) server.link().WaitReadable(10);
  EXPECT_TRUE(server.link().Ready());
  EXPECT_EQ(ReceiveCount(server, 1).size(), 1u);
  EXPECT_FALSE(server.link().Ready());
}

TEST(SocketTest, ConnectBeforeListenRetriesOnService) {
  // Find a free port, close it, then connect to it with nobody listening.
  std::string url;
  { url = ListenLink("tcp://127.0.0.1:0")->local_url(); }
  auto client = ConnectLink(url, ConnectParams{0.5});
  client->Service(0.0);
  EXPECT_FALSE(client->connected());
  const uint64_t attempts = client->stats().connect_attempts;
  client->Service(0.1);  // too soon: no new attempt
  EXPECT_EQ(client->stats().connect_attempts, attempts);
  auto server = ListenLink(url);
  client->Service(0.7);
  EXPECT_GT(client->stats().connect_attempts, attempts);
  EXPECT_TRUE(client->WaitConnected(2000, 0.7));
}

// GIVEN a connected link WHEN the listening side goes away (flight software
// restarted) THEN the connecting side notices, retries, and reconnects to the new
// listener on the same port; packets flow again and a half-sent packet is counted.
TEST(SocketTest, TcpReconnectsAfterTheListenerDrops) {
  auto server = std::make_unique<PacketChannel>(ListenLink("tcp://127.0.0.1:0"));
  const std::string url = server->link().local_url();
  PacketChannel client(ConnectLink(url, ConnectParams{0.2}));
  ASSERT_TRUE(client.link().WaitConnected(2000));
  ASSERT_TRUE(server->link().WaitConnected(2000));
  ASSERT_TRUE(client.Send(Request(1, 1)));
  ASSERT_EQ(ReceiveCount(*server, 1).size(), 1U);

  // Server sends half a packet, then dies.
  const std::vector<uint8_t> half = gs::Encode(Request(2, 2));
  ASSERT_TRUE(server->SendBytes(half.data(), 10));
  server.reset();
  std::vector<Packet> got;
  for (int i = 0; i < 100 && client.link().connected(); ++i) {
    client.link().WaitReadable(10);
    client.Drain(&got);
  }
  EXPECT_FALSE(client.link().connected());
  EXPECT_TRUE(got.empty());
  EXPECT_EQ(client.decoder_stats().count(gs::DecodeStatus::kTruncated), 1U);
  EXPECT_EQ(client.link().stats().disconnects, 1U);

  server = std::make_unique<PacketChannel>(ListenLink(url));
  ASSERT_TRUE(client.link().WaitConnected(3000, 10.0));
  ASSERT_TRUE(server->link().WaitConnected(2000));
  EXPECT_EQ(client.link().stats().connects, 2U);
  ASSERT_TRUE(client.Send(Request(3, 3)));
  ASSERT_TRUE(server->Send(Request(4, 4)));
  got = ReceiveCount(*server, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].sequence, 3U);
  got = ReceiveCount(client, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].sequence, 4U);
}

TEST(SocketTest, ListenerTakesTheNewestConnection) {
  PacketChannel server(ListenLink("tcp://127.0.0.1:0"));
  const std::string url = server.link().local_url();
  PacketChannel old_client(ConnectLink(url));
  ASSERT_TRUE(old_client.link().WaitConnected(2000));
  ASSERT_TRUE(server.link().WaitConnected(2000));
  PacketChannel new_client(ConnectLink(url));
  ASSERT_TRUE(new_client.link().WaitConnected(2000));
  ASSERT_TRUE(new_client.Send(Request(7, 7)));
  std::vector<Packet> got = ReceiveCount(server, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].sequence, 7U);
  EXPECT_EQ(server.link().stats().connects, 2U);
  EXPECT_EQ(server.link().stats().disconnects, 1U);
}

TEST(SocketTest, SendWithoutPeerIsRefusedNotFatal) {
  auto server = ListenLink("tcp://127.0.0.1:0");
  const uint8_t byte = 1;
  EXPECT_FALSE(server->Send(&byte, 1));
  EXPECT_EQ(server->stats().send_failures, 1U);
  auto udp = ListenLink("udp://127.0.0.1:0");
  EXPECT_FALSE(udp->connected());
  EXPECT_FALSE(udp->Send(&byte, 1));
}

TEST(SocketTest, UdpRoundTrip) {
  PacketChannel server(ListenLink("udp://127.0.0.1:0"));
  const std::string url = server.link().local_url();
  EXPECT_TRUE(server.link().is_datagram());
  PacketChannel client(ConnectLink(url));
  ASSERT_TRUE(client.link().connected());
  for (uint32_t i = 1; i <= 20; ++i) ASSERT_TRUE(client.Send(Request(i, i)));
  std::vector<Packet> got = ReceiveCount(server, 20);
  ASSERT_EQ(got.size(), 20U);
  EXPECT_EQ(got[19].sequence, 20U);
  ASSERT_TRUE(server.link().connected());  // knows its peer now
  Packet reply;
  reply.sequence = 20;
  reply.body = gs::TimeSyncReplyMsg{20, 1000, 1001};
  ASSERT_TRUE(server.Send(reply));
  got = ReceiveCount(client, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(std::get<gs::TimeSyncReplyMsg>(got[0].body).t3_gs_us, 1001);
  // A corrupt datagram is rejected and counted, the next one accepted.
  std::vector<uint8_t> bad = gs::Encode(Request(21, 21));
  bad[15] ^= 1;
  ASSERT_TRUE(client.link().Send(bad.data(), bad.size()));
  ASSERT_TRUE(client.Send(Request(22, 22)));
  got = ReceiveCount(server, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].sequence, 22U);
  EXPECT_EQ(server.decoder_stats().count(gs::DecodeStatus::kBadCrc), 1U);
}

}  // namespace
}  // namespace hexsim::wire
