// Tests of net/conditioner.h: the fault model's text form, the injector's
// decisions, and the conditioned transport on a virtual clock over a fake inner
// transport that records what it is asked to send and when.
#include "net/conditioner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace rhp::net {
namespace {

// --- parse_fault_model / to_string -----------------------------------------

TEST(ParseFaultModel, ReadsEveryKey) {
  const auto m = parse_fault_model("latency=250,jitter=100,loss=25%,dup=25%,reorder=2%");
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(*m, (FaultModel{250, 100, 250, 250, 20}));
}

TEST(ParseFaultModel, ReadsDecimalsSuffixesSpacesAndAnyOrder) {
  const auto m = parse_fault_model(" reorder=0.5% , loss=2.5%,latency=10ms,duplicate=100%");
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(*m, (FaultModel{10, 0, 25, 1000, 5}));
}

TEST(ParseFaultModel, EmptyAndNoneAreClean) {
  for (const char* text : {"", "none", "  "}) {
    const auto m = parse_fault_model(text);
    ASSERT_TRUE(m.ok()) << text;
    EXPECT_TRUE(is_clean(*m)) << text;
  }
}

TEST(ParseFaultModel, RejectsBadInputNamingIt) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"latency", "fault model: 'latency' is not key=value (in \"latency\")"},
      {"latency=1,", "fault model: '' is not key=value (in \"latency=1,\")"},
      {"speed=3", "fault model: unknown key 'speed' (the keys are latency, jitter, loss, dup and reorder)"},
      {"latency=abc", "fault model: latency='abc' is not a whole number of milliseconds (e.g. latency=250)"},
      {"latency=-5", "fault model: latency='-5' is not a whole number of milliseconds (e.g. latency=250)"},
      {"jitter=", "fault model: jitter='' is not a whole number of milliseconds (e.g. jitter=250)"},
      {"jitter=70000", "fault model: jitter=70000 is over the limit of 60000 ms"},
      {"loss=25", "fault model: loss='25' needs a percent sign (e.g. loss=2.5%)"},
      {"dup=2.55%", "fault model: dup='2.55%' is not a percentage with at most one decimal (e.g. dup=2.5%)"},
      {"dup=2.%", "fault model: dup='2.%' is not a percentage with at most one decimal (e.g. dup=2.5%)"},
      {"loss=%", "fault model: loss='%' is not a percentage with at most one decimal (e.g. loss=2.5%)"},
      {"reorder=101%", "fault model: reorder=101% is over 100%"},
      {"loss=1%,loss=2%", "fault model: 'loss' is given twice"},
  };
  for (const Case& c : cases) {
    const auto m = parse_fault_model(c.text);
    ASSERT_FALSE(m.ok()) << c.text;
    EXPECT_EQ(m.error().message, c.message) << c.text;
  }
}

TEST(FaultModelToString, IsCanonicalAndReadsBack) {
  const FaultModel m{250, 100, 25, 250, 5};
  EXPECT_EQ(to_string(m), "latency=250,jitter=100,loss=2.5%,dup=25%,reorder=0.5%");
  const auto back = parse_fault_model(to_string(m));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, m);
  EXPECT_EQ(to_string(FaultModel{}), "latency=0,jitter=0,loss=0%,dup=0%,reorder=0%");
}

// --- FaultInjector -----------------------------------------------------------

bool same(const Delivery& a, const Delivery& b) {
  return a.copies == b.copies && a.reordered == b.reordered && a.at_us == b.at_us;
}

TEST(FaultInjector, SameSeedGivesSameDecisions) {
  const FaultModel m{20, 30, 100, 100, 100};
  FaultInjector a(m, 42);
  FaultInjector b(m, 42);
  FaultInjector other(m, 43);
  int differences = 0;
  for (int i = 0; i < 1000; ++i) {
    const Delivery da = a.decide(i * 1000);
    EXPECT_TRUE(same(da, b.decide(i * 1000))) << i;
    if (!same(da, other.decide(i * 1000))) ++differences;
  }
  EXPECT_GT(differences, 500);
}

TEST(FaultInjector, LossRateIsWithinFiveSigmaOver10000Draws) {
  FaultInjector f(FaultModel{0, 0, 250, 0, 0}, 7);
  int lost = 0;
  for (int i = 0; i < 10000; ++i) lost += f.decide(0).copies == 0 ? 1 : 0;
  // Binomial: mean 2500, sigma sqrt(10000 * 0.25 * 0.75) ≈ 43.
  EXPECT_GE(lost, 2500 - 217);
  EXPECT_LE(lost, 2500 + 217);
}

TEST(FaultInjector, CertainAndImpossibleRatesAreExact) {
  FaultInjector all_lost(FaultModel{0, 0, 1000, 0, 0}, 1);
  FaultInjector all_doubled(FaultModel{0, 0, 0, 1000, 0}, 1);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(all_lost.decide(0).copies, 0);
    EXPECT_EQ(all_doubled.decide(0).copies, 2);
  }
}

TEST(FaultInjector, DelayIsLatencyPlusJitterWithinBounds) {
  FaultInjector f(FaultModel{250, 100, 0, 1000, 0}, 3);
  const std::int64_t now = 5'000'000;
  std::int64_t earliest = INT64_MAX;
  std::int64_t latest = 0;
  for (int i = 0; i < 2000; ++i) {
    const Delivery d = f.decide(now);
    ASSERT_EQ(d.copies, 2);
    for (std::int64_t at : d.at_us) {
      EXPECT_GE(at, now + 250'000);
      EXPECT_LE(at, now + 350'000);
      earliest = std::min(earliest, at);
      latest = std::max(latest, at);
    }
  }
  // The draws cover the jitter range, not one point of it.
  EXPECT_LT(earliest, now + 260'000);
  EXPECT_GT(latest, now + 340'000);
}

TEST(FaultInjector, NoJitterMeansExactLatency) {
  FaultInjector f(FaultModel{40, 0, 0, 0, 0}, 3);
  for (int i = 0; i < 10; ++i) {
    const Delivery d = f.decide(1000 * i);
    ASSERT_EQ(d.copies, 1);
    EXPECT_EQ(d.at_us[0], 1000 * i + 40'000);
    EXPECT_FALSE(d.reordered);
  }
}

TEST(FaultInjector, ReorderHoldsBackWithinTheDocumentedSpan) {
  FaultInjector f(FaultModel{0, 0, 0, 0, 1000}, 9);
  for (int i = 0; i < 1000; ++i) {
    const Delivery d = f.decide(0);
    ASSERT_TRUE(d.reordered);
    EXPECT_GE(d.at_us[0], FaultInjector::kMinReorderHoldUs);
    EXPECT_LE(d.at_us[0], FaultInjector::kMinReorderHoldUs + FaultInjector::kReorderSpanMs * 1000);
  }
}

TEST(FaultInjector, ReliableLossCostsWholeRetransmissions) {
  FaultInjector f(FaultModel{100, 0, 500, 0, 0}, 11);
  int retransmitted = 0;
  for (int i = 0; i < 1000; ++i) {
    const ReliableDelivery d = f.decide_reliable(0);
    ASSERT_LE(d.retransmissions, FaultInjector::kMaxRetransmissions);
    EXPECT_EQ(d.at_us, 100'000 + d.retransmissions * 200'000);
    retransmitted += d.retransmissions > 0 ? 1 : 0;
  }
  EXPECT_GT(retransmitted, 400);
  EXPECT_LT(retransmitted, 600);
}

TEST(FaultInjector, ReliableRetransmissionsAreBounded) {
  FaultInjector f(FaultModel{10, 0, 1000, 0, 0}, 1);
  const ReliableDelivery d = f.decide_reliable(0);
  EXPECT_EQ(d.retransmissions, FaultInjector::kMaxRetransmissions);
  EXPECT_EQ(d.at_us, 10'000 + FaultInjector::kMaxRetransmissions * 20'000);
}

// --- ConditionedTransport ------------------------------------------------------

struct Sent {
  std::int64_t at_us = 0;
  PeerId peer = 0;
  Channel channel = Channel::control;
  std::uint32_t sequence = 0;
};

// What the fake inner transport saw; the test keeps it, the conditioner owns the fake.
struct InnerLog {
  std::vector<Sent> sent;
  std::vector<int> service_timeouts;
  std::vector<PeerId> disconnected;
  std::deque<TransportEvent> events;  // handed out by poll()
};

std::vector<std::uint8_t> message(std::uint32_t sequence) {
  return {static_cast<std::uint8_t>(sequence), static_cast<std::uint8_t>(sequence >> 8),
          static_cast<std::uint8_t>(sequence >> 16), static_cast<std::uint8_t>(sequence >> 24)};
}

class RecordingTransport final : public Transport {
 public:
  RecordingTransport(InnerLog& log, const std::int64_t& now) : log_(log), now_(now) {}
  bool send(PeerId peer, Channel channel, std::span<const std::uint8_t> bytes) override {
    std::uint32_t sequence = 0;
    for (std::size_t i = 0; i < 4 && i < bytes.size(); ++i) sequence |= std::uint32_t{bytes[i]} << (8 * i);
    log_.sent.push_back({now_, peer, channel, sequence});
    return true;
  }
  void service(int timeout_ms) override { log_.service_timeouts.push_back(timeout_ms); }
  bool poll(TransportEvent& out) override {
    if (log_.events.empty()) return false;
    out = std::move(log_.events.front());
    log_.events.pop_front();
    return true;
  }
  void disconnect(PeerId peer) override { log_.disconnected.push_back(peer); }
  LinkStats link(PeerId peer) const override { return {peer * 10u, peer * 20u}; }
  TransportCounters counters() const override { return {1, 2, 3}; }

 private:
  InnerLog& log_;
  const std::int64_t& now_;
};

// A conditioned transport over a recording one, on a virtual clock.
struct Rig {
  explicit Rig(const FaultModel& model, std::size_t capacity = ConditionedTransport::kDefaultQueueCapacity)
      : transport(
            std::make_unique<RecordingTransport>(log, now), model, 1234, [this] { return now; }, capacity) {}
  bool send(PeerId peer, Channel channel, std::uint32_t sequence) {
    const auto bytes = message(sequence);
    return transport.send(peer, channel, bytes);
  }
  // Advances the virtual clock in 1 ms steps, servicing at each.
  void run_for_ms(int ms) {
    for (int i = 0; i < ms; ++i) {
      now += 1000;
      transport.service(0);
    }
  }
  std::int64_t now = 0;
  InnerLog log;
  ConditionedTransport transport;
};

TEST(ConditionedTransport, WithoutFaultsPassesThroughInOrderAtOnce) {
  Rig rig(FaultModel{});
  const Channel channels[] = {Channel::control, Channel::unreliable, Channel::snapshot, Channel::unreliable,
                              Channel::control};
  for (std::uint32_t i = 0; i < 5; ++i) EXPECT_TRUE(rig.send(7, channels[i], i));
  ASSERT_EQ(rig.log.sent.size(), 5u);  // before any service()
  for (std::uint32_t i = 0; i < 5; ++i) {
    EXPECT_EQ(rig.log.sent[i].sequence, i);
    EXPECT_EQ(rig.log.sent[i].channel, channels[i]);
    EXPECT_EQ(rig.log.sent[i].peer, 7u);
    EXPECT_EQ(rig.log.sent[i].at_us, 0);
  }
  EXPECT_EQ(rig.transport.queued(), 0u);
}

TEST(ConditionedTransport, LatencyDelaysByExactlyTheLatency) {
  Rig rig(FaultModel{30, 0, 0, 0, 0});
  rig.now = 1000;
  EXPECT_TRUE(rig.send(1, Channel::control, 1));
  EXPECT_TRUE(rig.send(1, Channel::unreliable, 2));
  EXPECT_TRUE(rig.log.sent.empty());
  rig.now = 1000 + 30'000 - 1;
  rig.transport.service(0);
  EXPECT_TRUE(rig.log.sent.empty());
  rig.now = 1000 + 30'000;
  rig.transport.service(0);
  ASSERT_EQ(rig.log.sent.size(), 2u);
  EXPECT_EQ(rig.log.sent[0].sequence, 1u);
  EXPECT_EQ(rig.log.sent[1].sequence, 2u);
  EXPECT_EQ(rig.log.sent[0].at_us, 31'000);
  EXPECT_EQ(rig.log.sent[1].at_us, 31'000);
}

TEST(ConditionedTransport, ServiceWaitsNoLongerThanTheNextDueMessage) {
  Rig rig(FaultModel{30, 0, 0, 0, 0});
  rig.send(1, Channel::control, 1);
  rig.transport.service(1000);
  rig.now = 29'500;
  rig.transport.service(1000);  // 0.5 ms left: rounds up to 1
  rig.transport.service(0);
  EXPECT_EQ(rig.log.service_timeouts, (std::vector<int>{30, 1, 0}));
  rig.now = 30'000;
  rig.transport.service(1000);  // delivered, nothing left: the caller's timeout
  EXPECT_EQ(rig.log.service_timeouts.back(), 1000);
}

TEST(ConditionedTransport, ReliableChannelsLoseNothingDuplicateNothingAndKeepOrder) {
  Rig rig(FaultModel{20, 15, 500, 500, 500});
  constexpr std::uint32_t kCount = 500;
  for (std::uint32_t i = 0; i < kCount; ++i) {
    EXPECT_TRUE(rig.send(1, Channel::control, i));
    EXPECT_TRUE(rig.send(1, Channel::snapshot, i));
    EXPECT_TRUE(rig.send(2, Channel::control, i));
    rig.run_for_ms(1);
  }
  rig.run_for_ms(10'000);
  EXPECT_EQ(rig.transport.queued(), 0u);
  std::map<std::pair<PeerId, Channel>, std::vector<std::uint32_t>> received;
  std::map<std::pair<PeerId, Channel>, std::int64_t> last_at;
  for (const Sent& s : rig.log.sent) {
    const std::pair key{s.peer, s.channel};
    received[key].push_back(s.sequence);
    EXPECT_GE(s.at_us, last_at[key]);
    last_at[key] = s.at_us;
  }
  std::vector<std::uint32_t> expected(kCount);
  for (std::uint32_t i = 0; i < kCount; ++i) expected[i] = i;
  ASSERT_EQ(received.size(), 3u);
  for (const auto& [key, sequences] : received) EXPECT_EQ(sequences, expected);
  // The losses happened, as retransmission delays.
  EXPECT_GT(rig.transport.stats().retransmissions, 1000u);
  EXPECT_EQ(rig.transport.stats().lost, 0u);
  EXPECT_EQ(rig.transport.stats().duplicated, 0u);
  EXPECT_EQ(rig.transport.counters().datagrams_dropped, 1u);  // the inner's own only
}

TEST(ConditionedTransport, ReliableMessageWaitsBehindARetransmittedOne) {
  // At 100% loss the first message costs the maximum of retransmissions; the
  // second, sent on a clean link, still cannot overtake it.
  Rig rig(FaultModel{10, 0, 1000, 0, 0});
  rig.send(1, Channel::control, 1);
  rig.transport.set_model(FaultModel{10, 0, 0, 0, 0});
  rig.send(1, Channel::control, 2);     // would be due at 10 ms, waits behind 1
  rig.send(1, Channel::unreliable, 3);  // another channel: not blocked
  rig.run_for_ms(11);
  ASSERT_EQ(rig.log.sent.size(), 1u);
  EXPECT_EQ(rig.log.sent[0].sequence, 3u);
  rig.run_for_ms(200);
  ASSERT_EQ(rig.log.sent.size(), 3u);
  const std::int64_t due = 10'000 + FaultInjector::kMaxRetransmissions * 20'000;
  EXPECT_EQ(rig.log.sent[1].sequence, 1u);
  EXPECT_EQ(rig.log.sent[1].at_us, due);
  EXPECT_EQ(rig.log.sent[2].sequence, 2u);
  EXPECT_EQ(rig.log.sent[2].at_us, due);
}

TEST(ConditionedTransport, UnreliableLosesDuplicatesAndReordersAtTheConfiguredRates) {
  Rig rig(FaultModel{5, 0, 200, 100, 100});
  constexpr std::uint32_t kCount = 10000;
  for (std::uint32_t i = 0; i < kCount; ++i) {
    EXPECT_TRUE(rig.send(1, Channel::unreliable, i));
    rig.run_for_ms(1);
  }
  rig.run_for_ms(1000);
  const ConditionerStats s = rig.transport.stats();
  // Each rate within about five sigma of its binomial mean.
  EXPECT_NEAR(static_cast<double>(s.lost), 2000.0, 200.0);
  EXPECT_NEAR(static_cast<double>(s.duplicated), 800.0, 150.0);
  EXPECT_NEAR(static_cast<double>(s.reordered), 800.0, 150.0);
  EXPECT_EQ(rig.log.sent.size(), kCount - s.lost + s.duplicated);
  std::uint32_t highest = 0;
  int overtaken = 0;
  std::vector<int> copies(kCount, 0);
  for (const Sent& sent : rig.log.sent) {
    if (sent.sequence < highest) ++overtaken;
    highest = std::max(highest, sent.sequence);
    ++copies[sent.sequence];
  }
  EXPECT_GT(overtaken, 400);
  EXPECT_EQ(std::count(copies.begin(), copies.end(), 2), static_cast<long>(s.duplicated));
  EXPECT_EQ(std::count(copies.begin(), copies.end(), 0), static_cast<long>(s.lost));
  EXPECT_EQ(rig.transport.counters().datagrams_dropped, 1u + s.lost);
}

TEST(ConditionedTransport, DisconnectDropsThatPeersQueue) {
  Rig rig(FaultModel{50, 0, 0, 0, 0});
  for (std::uint32_t i = 0; i < 3; ++i) rig.send(1, Channel::control, i);
  for (std::uint32_t i = 10; i < 12; ++i) rig.send(2, Channel::unreliable, i);
  rig.transport.disconnect(1);
  EXPECT_EQ(rig.log.disconnected, (std::vector<PeerId>{1}));
  EXPECT_EQ(rig.transport.stats().disconnect_dropped, 3u);
  rig.run_for_ms(100);
  ASSERT_EQ(rig.log.sent.size(), 2u);
  EXPECT_EQ(rig.log.sent[0].peer, 2u);
  EXPECT_EQ(rig.log.sent[1].peer, 2u);
}

TEST(ConditionedTransport, DisconnectedEventDropsThatPeersQueueAndIsForwarded) {
  Rig rig(FaultModel{50, 0, 0, 0, 0});
  rig.send(3, Channel::control, 1);
  rig.send(4, Channel::control, 2);
  TransportEvent gone;
  gone.kind = TransportEvent::Kind::disconnected;
  gone.peer = 3;
  rig.log.events.push_back(gone);
  TransportEvent out;
  ASSERT_TRUE(rig.transport.poll(out));
  EXPECT_EQ(out.kind, TransportEvent::Kind::disconnected);
  EXPECT_EQ(out.peer, 3u);
  EXPECT_FALSE(rig.transport.poll(out));
  rig.run_for_ms(100);
  ASSERT_EQ(rig.log.sent.size(), 1u);
  EXPECT_EQ(rig.log.sent[0].peer, 4u);
}

TEST(ConditionedTransport, FullQueueDropsUnreliableAndRefusesReliable) {
  Rig rig(FaultModel{10, 0, 0, 0, 0}, 4);
  for (std::uint32_t i = 0; i < 5; ++i) EXPECT_TRUE(rig.send(1, Channel::unreliable, i));
  EXPECT_FALSE(rig.send(1, Channel::control, 9));
  EXPECT_EQ(rig.transport.stats().queue_dropped, 1u);
  EXPECT_EQ(rig.transport.stats().queue_refused, 1u);
  const TransportCounters c = rig.transport.counters();
  EXPECT_EQ(c.datagrams_dropped, 1u + 1u);
  EXPECT_EQ(c.handshakes_refused, 2u);
  EXPECT_EQ(c.messages_refused, 3u + 1u);
  rig.run_for_ms(20);
  EXPECT_EQ(rig.log.sent.size(), 4u);
  // The refused reliable send left no gap in its channel's order.
  EXPECT_TRUE(rig.send(1, Channel::control, 10));
  rig.run_for_ms(20);
  ASSERT_EQ(rig.log.sent.size(), 5u);
  EXPECT_EQ(rig.log.sent[4].sequence, 10u);
}

TEST(ConditionedTransport, RefusesOversizedMessagesAtOnce) {
  Rig rig(FaultModel{});
  const std::vector<std::uint8_t> big(kMaxMessageBytes + 1, 0);
  EXPECT_FALSE(rig.transport.send(1, Channel::control, big));
  EXPECT_TRUE(rig.log.sent.empty());
  EXPECT_EQ(rig.transport.counters().messages_refused, 3u + 1u);
}

TEST(ConditionedTransport, ForwardsLinkStats) {
  Rig rig(FaultModel{});
  const LinkStats l = rig.transport.link(5);
  EXPECT_EQ(l.bytes_sent, 50u);
  EXPECT_EQ(l.bytes_received, 100u);
}

TEST(ConditionedTransportDeathTest, NeedsAnInnerTransport) {
  EXPECT_DEATH(ConditionedTransport(nullptr, FaultModel{}, 1, [] { return std::int64_t{0}; }),
               "needs an inner transport");
}

}  // namespace
}  // namespace rhp::net
