#include "bridge/wire/socket.h"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <poll.h>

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

TEST(SocketTest, EverySocketIsCloseOnExec) {
  // A child process (hexfsw, started by hexsim) must not inherit the Ground Station's
  // sockets: a listener, its accepted connection, a TCP client and both UDP ends.
  std::vector<std::unique_ptr<PacketLink>> links;
  links.push_back(ListenLink("tcp://127.0.0.1:0"));
  ASSERT_GE(links[0]->fd(), 0);
  EXPECT_NE(::fcntl(links[0]->fd(), F_GETFD) & FD_CLOEXEC, 0) << "the listening socket";
  links.push_back(ConnectLink(links[0]->local_url()));
  ASSERT_TRUE(links[1]->WaitConnected(2000));
  ASSERT_TRUE(links[0]->WaitConnected(2000));
  links.push_back(ListenLink("udp://127.0.0.1:0"));
  links.push_back(ConnectLink(links[2]->local_url()));
  for (size_t i = 0; i < links.size(); ++i) {
    ASSERT_GE(links[i]->fd(), 0) << "link " << i;
    EXPECT_NE(::fcntl(links[i]->fd(), F_GETFD) & FD_CLOEXEC, 0) << "link " << i;
  }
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


// ---- Authenticated peers (keyed channels) ----

gs::SigningKey KeyOf(uint8_t fill) {
  gs::SigningKey key;
  key.fill(fill);
  return key;
}

Packet Pose(uint32_t seq, double north_m) {
  gs::PoseMsg m;
  m.stamp_gs_us = seq;
  m.p_ned_m = {north_m, 0.0, -1.0};
  return Packet{seq, m};
}

// Drains `server` at its time `t_s` until `count` packets arrived or about 2 s of wall
// time passed (Service at `t_s` each time).
std::vector<Packet> ReceiveAt(PacketChannel& server, double t_s, size_t count) {
  std::vector<Packet> got;
  for (int i = 0; i < 200 && got.size() < count; ++i) {
    server.SetTime(t_s);
    server.Service(t_s);
    server.link().WaitReadable(10);
    server.Drain(&got);
  }
  return got;
}

// Polls `server` at time `t_s` for about `ms` of wall time, collecting what arrives.
std::vector<Packet> PollFor(PacketChannel& server, double t_s, int ms) {
  std::vector<Packet> got;
  for (int i = 0; i < ms / 10; ++i) {
    server.SetTime(t_s);
    server.Service(t_s);
    ::poll(nullptr, 0, 10);
    server.Drain(&got);
  }
  return got;
}

std::unique_ptr<PacketChannel> KeyedClient(const std::string& url, const gs::SigningKey& key,
                                           uint8_t link_id) {
  auto client = std::make_unique<PacketChannel>(ConnectLink(url));
  client->UseKey(key, link_id);
  EXPECT_TRUE(client->link().WaitConnected(2000));
  return client;
}

// GIVEN a keyed listener whose Ground Station has authenticated WHEN a second process
// connects and sends unsigned, wrongly signed and replayed poses THEN the first keeps
// the link, every bad packet is counted by reason, the newcomer is dropped at its first
// bad packet, and the peer's next pose still arrives.
TEST(AuthenticatedPeerTest, AnAuthenticatedPeerIsNotDisplacedByNewcomers) {
  PacketChannel server(ListenLink("tcp://127.0.0.1:0"));
  server.UseKey(KeyOf(1), 0);
  const std::string url = server.link().local_url();
  auto gs = KeyedClient(url, KeyOf(1), 1);
  gs->SetTime(1.0);
  ASSERT_TRUE(gs->Send(Pose(1, 0.5)));
  ASSERT_EQ(ReceiveAt(server, 1.0, 1).size(), 1U);
  EXPECT_EQ(server.link().stats().peer_replacements, 1U);  // the first one, from newcomer

  // A captured signed pose for the replay.
  std::vector<uint8_t> captured = gs::Encode(Pose(2, 0.5));
  gs::Signer same_link(KeyOf(1), 1);
  same_link.Sign(&captured, 1'000'000);  // the same timestamp as the accepted one

  PacketChannel unsigned_attacker(ConnectLink(url));
  ASSERT_TRUE(unsigned_attacker.link().WaitConnected(2000));
  ASSERT_TRUE(unsigned_attacker.Send(Pose(9, 3.0)));
  EXPECT_TRUE(PollFor(server, 1.1, 100).empty());
  auto wrong_key = KeyedClient(url, KeyOf(2), 1);
  wrong_key->SetTime(5.0);
  ASSERT_TRUE(wrong_key->Send(Pose(9, 3.0)));
  EXPECT_TRUE(PollFor(server, 1.2, 100).empty());
  PacketChannel replayer(ConnectLink(url));
  ASSERT_TRUE(replayer.link().WaitConnected(2000));
  ASSERT_TRUE(replayer.SendBytes(captured.data(), captured.size()));
  EXPECT_TRUE(PollFor(server, 1.3, 100).empty());

  const gs::DecoderStats& stats = server.decoder_stats();
  EXPECT_EQ(stats.count(gs::DecodeStatus::kUnsigned), 1U);
  EXPECT_EQ(stats.count(gs::DecodeStatus::kBadMac), 1U);
  EXPECT_EQ(stats.count(gs::DecodeStatus::kReplayed), 1U);
  EXPECT_EQ(server.link().stats().newcomers_dropped, 3U);
  EXPECT_EQ(server.link().stats().peer_replacements, 1U);
  // The Ground Station still has the link.
  gs->SetTime(1.5);
  ASSERT_TRUE(gs->Send(Pose(3, 0.6)));
  const std::vector<Packet> after = ReceiveAt(server, 1.5, 1);
  ASSERT_EQ(after.size(), 1U);
  EXPECT_EQ(std::get<gs::PoseMsg>(after[0].body).p_ned_m[0], 0.6);
}

// GIVEN an authenticated peer WHEN a restarted Ground Station (same key, a newer clock)
// connects and sends a valid pose THEN it replaces the old peer.
TEST(AuthenticatedPeerTest, ANewcomerWithAValidPacketReplacesThePeer) {
  PacketChannel server(ListenLink("tcp://127.0.0.1:0"));
  server.UseKey(KeyOf(1), 0);
  const std::string url = server.link().local_url();
  auto old_gs = KeyedClient(url, KeyOf(1), 1);
  old_gs->SetTime(1.0);
  ASSERT_TRUE(old_gs->Send(Pose(1, 0.5)));
  ASSERT_EQ(ReceiveAt(server, 1.0, 1).size(), 1U);
  auto new_gs = KeyedClient(url, KeyOf(1), 1);
  new_gs->SetTime(2.0);
  ASSERT_TRUE(new_gs->Send(Pose(1, 0.7)));
  const std::vector<Packet> got = ReceiveAt(server, 2.0, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(std::get<gs::PoseMsg>(got[0].body).p_ned_m[0], 0.7);
  EXPECT_EQ(server.link().stats().peer_replacements, 2U);
  // Replies now go to the new one.
  server.SetTime(2.1);
  ASSERT_TRUE(server.Send(Request(5, 42)));
  new_gs->SetTime(2.1);
  EXPECT_EQ(ReceiveCount(*new_gs, 1).size(), 1U);
}

// GIVEN a keyed listener WHEN connections arrive faster than max_accepts_per_s and stay
// silent THEN those over the cap are closed at once, at most max_pending are held, and
// the held ones are dropped after pending_timeout_s of the listener's clock.
TEST(AuthenticatedPeerTest, ConnectionRateAndSilentNewcomersAreCapped) {
  PacketChannel server(ListenLink("tcp://127.0.0.1:0"));
  gs::LinkGuardParams guard;
  guard.listen.max_pending = 3;
  guard.listen.accept_burst = 5;
  guard.listen.max_accepts_per_s = 5;
  guard.listen.pending_timeout_s = 2.0;
  server.UseKey(KeyOf(1), 0, guard);
  const std::string url = server.link().local_url();
  std::vector<std::unique_ptr<PacketLink>> clients;
  for (int i = 0; i < 12; ++i) {
    clients.push_back(ConnectLink(url));
    ASSERT_TRUE(clients.back()->WaitConnected(2000));
  }
  PollFor(server, 0.0, 200);
  std::vector<uint64_t> held;
  server.link().Candidates(&held);
  EXPECT_EQ(held.size(), 3U);
  EXPECT_EQ(server.link().stats().connects, 5U);              // the burst
  EXPECT_EQ(server.link().stats().connections_refused, 7U);   // the rest, closed at once
  EXPECT_EQ(server.link().stats().newcomers_dropped, 2U);     // displaced by newer ones
  PollFor(server, 2.5, 30);
  server.link().Candidates(&held);
  EXPECT_TRUE(held.empty());
  EXPECT_EQ(server.link().stats().newcomers_dropped, 5U);
}

// GIVEN a keyed listener WHEN one connection floods it THEN one Drain call reads at
// most max_bytes_per_drain bytes, and packets beyond the rate cap are dropped unchecked.
TEST(AuthenticatedPeerTest, AFloodCostsBoundedWorkPerDrain) {
  PacketChannel server(ListenLink("tcp://127.0.0.1:0"));
  gs::LinkGuardParams guard;
  guard.max_packets_burst = 50;
  guard.max_packets_per_s = 100;
  server.UseKey(KeyOf(1), 0, guard);
  auto gs = KeyedClient(server.link().local_url(), KeyOf(1), 1);
  gs->SetTime(1.0);
  ASSERT_TRUE(gs->Send(Pose(1, 0.0)));
  ASSERT_EQ(ReceiveAt(server, 1.0, 1).size(), 1U);
  uint32_t sent = 0;
  for (; sent < 2000; ++sent) {
    gs->SetTime(1.0 + 1e-4 * sent);
    if (!gs->Send(Pose(2 + sent, 0.0))) break;
  }
  ASSERT_GT(sent, 1000U);
  ::poll(nullptr, 0, 100);
  const uint64_t before = server.link().stats().bytes_received;
  std::vector<Packet> got;
  server.SetTime(1.0);
  server.Drain(&got);
  EXPECT_LE(server.link().stats().bytes_received - before, guard.max_bytes_per_drain);
  EXPECT_GT(server.link().stats().bytes_received - before, 0U);
  // Drain it all at the same instant: the bucket (49 left) lets 49 through.
  for (int i = 0; i < 100; ++i) server.Drain(&got);
  EXPECT_EQ(got.size(), 49U);
  EXPECT_EQ(server.decoder_stats().count(gs::DecodeStatus::kRateLimited), sent - 49);
}

// GIVEN a keyed UDP listener answering its authenticated Ground Station WHEN another
// socket sends it (unsigned) datagrams THEN the replies still go to the Ground Station.
TEST(AuthenticatedPeerTest, UdpRepliesGoToTheLastAuthenticatedSender) {
  PacketChannel server(ListenLink("udp://127.0.0.1:0"));
  server.UseKey(KeyOf(1), 0);
  const std::string url = server.link().local_url();
  auto gs = KeyedClient(url, KeyOf(1), 1);
  gs->SetTime(1.0);
  ASSERT_TRUE(gs->Send(Pose(1, 0.0)));
  ASSERT_EQ(ReceiveAt(server, 1.0, 1).size(), 1U);
  PacketChannel attacker(ConnectLink(url));
  ASSERT_TRUE(attacker.Send(Pose(2, 3.0)));
  EXPECT_TRUE(PollFor(server, 1.1, 50).empty());
  EXPECT_EQ(server.decoder_stats().count(gs::DecodeStatus::kUnsigned), 1U);
  server.SetTime(1.2);
  ASSERT_TRUE(server.Send(Request(7, 1)));
  EXPECT_EQ(ReceiveCount(*gs, 1).size(), 1U);
  std::vector<Packet> none;
  ::poll(nullptr, 0, 50);
  attacker.Drain(&none);
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace hexsim::wire
