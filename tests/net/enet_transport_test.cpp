#include "net/enet_transport.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <thread>

namespace rhp::net {
namespace {

RoomKey key(const char* code) { return derive_room_key(code).value(); }

// Services both ends until `done` or about `ms` of wall time.
template <typename Done>
bool pump(Transport& a, Transport* b, Done done, int ms = 3000) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (std::chrono::steady_clock::now() < until) {
    a.service(1);
    if (b != nullptr) b->service(1);
    if (done()) return true;
  }
  return false;
}

struct Collected {
  std::vector<TransportEvent> events;
  void take(Transport& t) {
    TransportEvent ev;
    while (t.poll(ev)) events.push_back(ev);
  }
  bool has(TransportEvent::Kind kind) const {
    for (const auto& e : events)
      if (e.kind == kind) return true;
    return false;
  }
};

void send_udp(std::uint16_t port, std::span<const std::uint8_t> bytes, int times = 1) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  for (int i = 0; i < times; ++i)
    sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  close(fd);
}

TEST(EnetTransport, SitesWithTheRoomCodeConnectAndExchangeSealedMessages) {
  const RoomKey room = key("blue-fish-42");
  auto host = EnetTransport::listen({0, room, 8});
  ASSERT_TRUE(host.ok()) << host.error().message;
  auto site = EnetTransport::connect({"127.0.0.1", host.value()->port(), room, 5000});
  ASSERT_TRUE(site.ok()) << site.error().message;
  Collected h, s;
  ASSERT_TRUE(pump(*host.value(), site.value().get(), [&] {
    h.take(*host.value());
    s.take(*site.value());
    return h.has(TransportEvent::Kind::connected) && s.has(TransportEvent::Kind::connected);
  }));
  const PeerId peer = h.events.back().peer;
  const std::vector<std::uint8_t> big(200'000, 7);
  const std::uint8_t hello[] = {1, 2, 3};
  ASSERT_TRUE(site.value()->send(0, Channel::control, hello));
  ASSERT_TRUE(site.value()->send(0, Channel::snapshot, big));
  ASSERT_TRUE(host.value()->send(peer, Channel::unreliable, hello));
  h.events.clear();
  s.events.clear();
  ASSERT_TRUE(pump(*host.value(), site.value().get(), [&] {
    h.take(*host.value());
    s.take(*site.value());
    return h.events.size() == 2 && s.events.size() == 1;
  }));
  EXPECT_EQ(h.events[0].bytes, std::vector<std::uint8_t>(hello, hello + 3));
  EXPECT_EQ(h.events[0].channel, Channel::control);
  EXPECT_EQ(h.events[1].bytes, big);
  EXPECT_EQ(h.events[1].channel, Channel::snapshot);
  EXPECT_EQ(s.events[0].channel, Channel::unreliable);
  EXPECT_GT(site.value()->link(0).bytes_sent, 200'000u);
  EXPECT_FALSE(host.value()->send(peer, Channel::control, std::vector<std::uint8_t>(kMaxMessageBytes + 1)));
}

TEST(EnetTransport, AWrongRoomCodeGetsNoSessionAndNoPeer) {
  auto host = EnetTransport::listen({0, key("right-code"), 8});
  ASSERT_TRUE(host.ok());
  auto site = EnetTransport::connect({"127.0.0.1", host.value()->port(), key("wrong-code"), 1500});
  ASSERT_TRUE(site.ok());
  Collected h, s;
  std::size_t most_peers = 0;
  pump(
      *host.value(), site.value().get(),
      [&] {
        h.take(*host.value());
        s.take(*site.value());
        most_peers = std::max(most_peers, host.value()->enet_peers_in_use());
        return s.has(TransportEvent::Kind::disconnected);
      },
      4000);
  EXPECT_TRUE(s.has(TransportEvent::Kind::disconnected));
  EXPECT_FALSE(s.has(TransportEvent::Kind::connected));
  EXPECT_FALSE(h.has(TransportEvent::Kind::connected));
  EXPECT_EQ(most_peers, 0u);
  // The site refuses the host's challenge: its MAC is under another key.
  EXPECT_GE(site.value()->counters().handshakes_refused, 1u);
}

TEST(EnetTransport, GarbageAndFakeConnectsNeverReachENet) {
  const RoomKey room = key("code");
  auto host = EnetTransport::listen({0, room, 8});
  ASSERT_TRUE(host.ok());
  const std::uint16_t port = host.value()->port();
  // Garbage, and ENet-looking connect headers, from an address with no handshake.
  const std::vector<std::uint8_t> garbage(48, 0xab);
  send_udp(port, garbage, 50);
  // A flood of knocks from one address: rate-limited after the first few.
  ClientHandshake hs(room);
  send_udp(port, hs.knock(), 1);  // each send_udp uses a new socket: a new address
  const std::vector<std::uint8_t> knock = ClientHandshake(room).knock();
  {
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    for (int i = 0; i < 100; ++i)
      sendto(fd, knock.data(), knock.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    close(fd);
  }
  pump(
      *host.value(), nullptr, [] { return false; }, 300);
  const TransportCounters c = host.value()->counters();
  EXPECT_EQ(c.datagrams_dropped, 50u);
  EXPECT_GE(c.handshakes_refused, 90u);  // all but a burst of the flood
  EXPECT_EQ(host.value()->enet_peers_in_use(), 0u);
  // A real site still gets in.
  auto site = EnetTransport::connect({"127.0.0.1", port, room, 5000});
  ASSERT_TRUE(site.ok());
  Collected s;
  EXPECT_TRUE(pump(*host.value(), site.value().get(), [&] {
    s.take(*site.value());
    return s.has(TransportEvent::Kind::connected);
  }));
}

TEST(EnetTransport, NamesWhatIsWrongWithAnAddress) {
  EXPECT_EQ(parse_host_port("localhost").error().message, "'localhost' is not HOST:PORT");
  EXPECT_EQ(parse_host_port("h:99999").error().message, "'99999' is not a port (1-65535)");
  EXPECT_EQ(parse_host_port("10.0.0.1:7000").value().second, 7000);
  auto busy = EnetTransport::listen({0, key("a"), 2});
  ASSERT_TRUE(busy.ok());
  auto again = EnetTransport::listen({busy.value()->port(), key("a"), 2});
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error().message,
            "ENet: cannot listen on UDP port " + std::to_string(busy.value()->port()) + " (in use?)");
}

}  // namespace
}  // namespace rhp::net
