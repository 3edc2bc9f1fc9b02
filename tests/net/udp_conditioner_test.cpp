// Tests of net/udp_conditioner.h over real UDP sockets on 127.0.0.1: a client
// socket talks to the proxy, an echo socket stands behind it as the target.
// Timing is only ever bounded from below.
#include "net/udp_conditioner.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace rhp::net {
namespace {

// A bound UDP socket on 127.0.0.1 for the test's side of the link.
class TestSocket {
 public:
  TestSocket() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a = loopback(0);
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0) << std::strerror(errno);
    socklen_t size = sizeof(a);
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &size);
    port_ = ntohs(a.sin_port);
  }
  ~TestSocket() { ::close(fd_); }
  TestSocket(const TestSocket&) = delete;
  TestSocket& operator=(const TestSocket&) = delete;

  static sockaddr_in loopback(std::uint16_t port) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return a;
  }

  std::uint16_t port() const { return port_; }

  void send_to(std::uint16_t port, const std::string& text) const {
    const sockaddr_in a = loopback(port);
    ASSERT_EQ(::sendto(fd_, text.data(), text.size(), 0, reinterpret_cast<const sockaddr*>(&a), sizeof(a)),
              static_cast<ssize_t>(text.size()));
  }

  struct Received {
    std::string text;
    sockaddr_in from{};
  };
  // The next datagram within `wait_ms`, if one comes.
  std::optional<Received> receive(int wait_ms) const {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, wait_ms) <= 0) return std::nullopt;
    Received r;
    std::vector<char> buffer(65536);
    socklen_t size = sizeof(r.from);
    const ssize_t n =
        ::recvfrom(fd_, buffer.data(), buffer.size(), 0, reinterpret_cast<sockaddr*>(&r.from), &size);
    if (n < 0) return std::nullopt;
    r.text.assign(buffer.data(), static_cast<std::size_t>(n));
    return r;
  }

  // Sends every datagram that arrives within `wait_ms` back where it came from.
  int echo(int wait_ms) const {
    int echoed = 0;
    while (const auto r = receive(wait_ms)) {
      ::sendto(fd_, r->text.data(), r->text.size(), 0, reinterpret_cast<const sockaddr*>(&r->from),
               sizeof(r->from));
      ++echoed;
    }
    return echoed;
  }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

// The proxy counts a datagram just after sending it, so a test that has seen
// the datagram waits (bounded) for the count before reading the stats.
template <typename Condition>
bool eventually(Condition condition) {
  for (int i = 0; i < 100 && !condition(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return condition();
}

std::unique_ptr<UdpConditioner> start_in_front_of(const TestSocket& target, const FaultModel& up,
                                                  const FaultModel& down) {
  UdpConditionerConfig config;
  config.target_host = "127.0.0.1";
  config.target_port = target.port();
  config.up = up;
  config.down = down;
  auto proxy = UdpConditioner::start(config);
  EXPECT_TRUE(proxy.ok()) << proxy.error().message;
  return proxy.ok() ? std::move(proxy).value() : nullptr;
}

TEST(UdpConditioner, ForwardsDatagramsBothWaysUnchanged) {
  TestSocket target;
  TestSocket client;
  auto proxy = start_in_front_of(target, FaultModel{}, FaultModel{});
  ASSERT_NE(proxy, nullptr);
  EXPECT_NE(proxy->port(), 0);
  const std::string payloads[] = {"hello", std::string(1200, 'x'), std::string("\0\1\2", 3)};
  for (const std::string& p : payloads) {
    client.send_to(proxy->port(), p);
    const auto at_target = target.receive(1000);
    ASSERT_TRUE(at_target.has_value());
    EXPECT_EQ(at_target->text, p);
    target.send_to(ntohs(at_target->from.sin_port), "re:" + p);
    const auto back = client.receive(1000);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->text, "re:" + p);
    EXPECT_EQ(ntohs(back->from.sin_port), proxy->port());
  }
  EXPECT_TRUE(eventually([&] { return proxy->stats().down.datagrams_out == 3u; }));
  const UdpConditionerStats s = proxy->stats();
  EXPECT_EQ(s.up.datagrams_in, 3u);
  EXPECT_EQ(s.up.datagrams_out, 3u);
  EXPECT_EQ(s.down.datagrams_in, 3u);
  EXPECT_EQ(s.down.datagrams_out, 3u);
  EXPECT_EQ(s.clients, 1u);
}

TEST(UdpConditioner, TotalLossDeliversNothing) {
  TestSocket target;
  TestSocket client;
  auto proxy = start_in_front_of(target, FaultModel{0, 0, 1000, 0, 0}, FaultModel{});
  ASSERT_NE(proxy, nullptr);
  for (int i = 0; i < 20; ++i) client.send_to(proxy->port(), "lost " + std::to_string(i));
  EXPECT_FALSE(target.receive(200).has_value());
  EXPECT_TRUE(eventually([&] { return proxy->stats().up.lost == 20u; }));
  EXPECT_EQ(proxy->stats().up.datagrams_out, 0u);
}

TEST(UdpConditioner, LatencyEachWayMakesTheRoundTripAtLeastTwice) {
  TestSocket target;
  TestSocket client;
  auto proxy = start_in_front_of(target, FaultModel{50, 0, 0, 0, 0}, FaultModel{50, 0, 0, 0, 0});
  ASSERT_NE(proxy, nullptr);
  const auto sent_at = std::chrono::steady_clock::now();
  client.send_to(proxy->port(), "ping");
  std::thread echo([&] { target.echo(500); });
  const auto back = client.receive(1500);
  const auto round_trip = std::chrono::steady_clock::now() - sent_at;
  echo.join();
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->text, "ping");
  EXPECT_GE(round_trip, std::chrono::milliseconds(100));
}

TEST(UdpConditioner, DuplicatesEveryDatagramAtFullDuplication) {
  TestSocket target;
  TestSocket client;
  auto proxy = start_in_front_of(target, FaultModel{0, 0, 0, 1000, 0}, FaultModel{});
  ASSERT_NE(proxy, nullptr);
  client.send_to(proxy->port(), "twice");
  const auto first = target.receive(1000);
  const auto second = target.receive(1000);
  ASSERT_TRUE(first.has_value());
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(first->text, "twice");
  EXPECT_EQ(second->text, "twice");
  EXPECT_EQ(proxy->stats().up.duplicated, 1u);
}

TEST(UdpConditioner, GivesEachClientItsOwnUpstreamAddress) {
  TestSocket target;
  TestSocket alice;
  TestSocket bob;
  auto proxy = start_in_front_of(target, FaultModel{}, FaultModel{});
  ASSERT_NE(proxy, nullptr);
  alice.send_to(proxy->port(), "alice");
  const auto from_alice = target.receive(1000);
  bob.send_to(proxy->port(), "bob");
  const auto from_bob = target.receive(1000);
  alice.send_to(proxy->port(), "alice again");
  const auto alice_again = target.receive(1000);
  ASSERT_TRUE(from_alice && from_bob && alice_again);
  EXPECT_EQ(from_alice->text, "alice");
  EXPECT_EQ(from_bob->text, "bob");
  EXPECT_NE(from_alice->from.sin_port, from_bob->from.sin_port);
  EXPECT_EQ(alice_again->from.sin_port, from_alice->from.sin_port);
  // Replies go back to the right client.
  target.send_to(ntohs(from_bob->from.sin_port), "to bob");
  const auto at_bob = bob.receive(1000);
  ASSERT_TRUE(at_bob.has_value());
  EXPECT_EQ(at_bob->text, "to bob");
  EXPECT_FALSE(alice.receive(50).has_value());
  EXPECT_EQ(proxy->stats().clients, 2u);
}

TEST(UdpConditioner, RefusesClientsOverTheLimit) {
  TestSocket target;
  TestSocket first;
  TestSocket second;
  UdpConditionerConfig config;
  config.target_host = "127.0.0.1";
  config.target_port = target.port();
  config.max_clients = 1;
  auto proxy = UdpConditioner::start(config);
  ASSERT_TRUE(proxy.ok()) << proxy.error().message;
  first.send_to((*proxy)->port(), "in");
  ASSERT_TRUE(target.receive(1000).has_value());
  second.send_to((*proxy)->port(), "out");
  EXPECT_FALSE(target.receive(200).has_value());
  EXPECT_TRUE(eventually([&] { return (*proxy)->stats().clients_refused == 1u; }));
  EXPECT_EQ((*proxy)->stats().clients, 1u);
}

TEST(UdpConditioner, NewFaultsTakeEffectOnTheNextDatagram) {
  TestSocket target;
  TestSocket client;
  auto proxy = start_in_front_of(target, FaultModel{0, 0, 1000, 0, 0}, FaultModel{});
  ASSERT_NE(proxy, nullptr);
  client.send_to(proxy->port(), "lost");
  EXPECT_TRUE(eventually([&] { return proxy->stats().up.lost == 1u; }));
  proxy->set_faults(FaultModel{}, FaultModel{});
  EXPECT_TRUE(eventually([&] {
    client.send_to(proxy->port(), "through");
    return target.receive(20).has_value();
  }));
}

TEST(UdpConditioner, IdleClientsExpire) {
  TestSocket target;
  TestSocket client;
  UdpConditionerConfig config;
  config.target_host = "127.0.0.1";
  config.target_port = target.port();
  config.client_idle_timeout_ms = 50;
  auto proxy = UdpConditioner::start(config);
  ASSERT_TRUE(proxy.ok()) << proxy.error().message;
  client.send_to((*proxy)->port(), "hello");
  ASSERT_TRUE(target.receive(1000).has_value());
  EXPECT_TRUE(eventually([&] { return (*proxy)->stats().clients == 0u; }));
  // A client that comes back gets a new upstream socket and is forwarded again.
  client.send_to((*proxy)->port(), "back");
  const auto back = target.receive(1000);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->text, "back");
}

TEST(UdpConditioner, BindingAUsedPortFailsWithAMessage) {
  TestSocket taken;
  UdpConditionerConfig config;
  config.listen_port = taken.port();
  config.target_host = "127.0.0.1";
  config.target_port = 9;
  const auto proxy = UdpConditioner::start(config);
  ASSERT_FALSE(proxy.ok());
  EXPECT_EQ(proxy.error().message, "UdpConditioner: cannot bind the listen socket to 127.0.0.1:" +
                                       std::to_string(taken.port()) + ": " + std::strerror(EADDRINUSE));
}

TEST(UdpConditioner, RejectsABadConfigWithAMessage) {
  UdpConditionerConfig config;
  EXPECT_EQ(UdpConditioner::start(config).error().message, "UdpConditioner: no target host given");
  config.target_host = "127.0.0.1";
  EXPECT_EQ(UdpConditioner::start(config).error().message, "UdpConditioner: the target port must not be 0");
  config.target_port = 9;
  config.listen_host = "";
  EXPECT_EQ(UdpConditioner::start(config).error().message, "UdpConditioner: no listen host given");
  config.listen_host = "127.0.0.1";
  config.queue_capacity = 0;
  EXPECT_EQ(UdpConditioner::start(config).error().message,
            "UdpConditioner: queue_capacity must be at least 1");
}

}  // namespace
}  // namespace rhp::net
