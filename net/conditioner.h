// rhp::net — the fault-injecting network conditioner: one fault model (latency,
// jitter, loss, duplication, reordering) with two users, a Transport that wraps
// another (in-process, on a virtual clock for tests) and a UDP proxy for real
// processes (udp_conditioner.h). Both draw their decisions from a FaultInjector.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "net/transport.h"
#include "rhp/core/expected.h"
#include "rhp/core/random.h"

namespace rhp::net {

// Bounds of a fault model, so a typo cannot queue a message for a day.
inline constexpr int kMaxFaultDelayMs = 60'000;
inline constexpr int kPerMille = 1000;

struct FaultModel {
  int latency_ms = 0;           // one-way delay added to every copy
  int jitter_ms = 0;            // plus a uniform draw in [0, jitter_ms]
  int loss_per_mille = 0;       // chance a datagram is lost
  int duplicate_per_mille = 0;  // chance a delivered datagram arrives twice
  int reorder_per_mille = 0;    // chance a datagram is held back so later ones overtake it
  friend bool operator==(const FaultModel&, const FaultModel&) = default;
};

// True for the model that changes nothing.
bool is_clean(const FaultModel& model);

// Parses "latency=250,jitter=100,loss=25%,dup=25%,reorder=2%": comma-separated
// key=value pairs in any order, each key at most once, missing keys zero.
// latency and jitter are whole milliseconds (an "ms" suffix is allowed), at most
// kMaxFaultDelayMs; loss, dup and reorder are percentages with at most one
// decimal ("2.5%" is 25 per mille). "" and "none" are the clean model. A bad
// key or value is an error naming it.
rhp::Expected<FaultModel> parse_fault_model(std::string_view text);

// The canonical form parse_fault_model reads back to the same model, e.g.
// "latency=250,jitter=100,loss=2.5%,dup=0%,reorder=0%".
std::string to_string(const FaultModel& model);

// What happens to one datagram on a lossy link.
struct Delivery {
  int copies = 0;                       // 0 lost, 1 delivered, 2 duplicated
  std::array<std::int64_t, 2> at_us{};  // delivery time of each copy (copies of them valid)
  bool reordered = false;               // held back so a later datagram can overtake it
};

// What happens to one message on a reliable channel: it always arrives, each
// loss costing one retransmission.
struct ReliableDelivery {
  std::int64_t at_us = 0;
  int retransmissions = 0;
};

// The decisions of a fault model, deterministic from a seed: the same seed and
// the same sequence of calls give the same deliveries. Not thread-safe; each
// direction of a link owns one.
class FaultInjector {
 public:
  // A reliable message is resent at most this many times; the next try gets
  // through (ENet would time the peer out long before, and a conditioner that
  // never delivers tests nothing).
  static constexpr int kMaxRetransmissions = 8;
  // A reordered datagram is held back by an extra uniform draw in
  // [kMinReorderHoldUs, kMinReorderHoldUs + max(latency + jitter, kReorderSpanMs)],
  // long enough for datagrams sent soon after it to overtake it even on a
  // link without latency.
  static constexpr std::int64_t kMinReorderHoldUs = 1'000;
  static constexpr int kReorderSpanMs = 20;

  FaultInjector(const FaultModel& model, std::uint64_t seed, std::uint64_t stream = 0xda3e39cb94b95bdbULL);

  // A datagram sent at now_us: how many copies arrive, and when. Each copy is
  // delayed by latency plus its own jitter draw (uniform in microseconds over
  // [0, jitter]), so duplicates need not arrive together.
  Delivery decide(std::int64_t now_us);
  // A reliable message sent at now_us: each loss adds one retransmission
  // timeout of 2 × latency plus a jitter draw (what ENet waits before
  // resending, roughly a round trip), then the final copy's one-way delay.
  ReliableDelivery decide_reliable(std::int64_t now_us);

  const FaultModel& model() const { return model_; }
  // Takes effect from the next decision; the generator keeps its state.
  void set_model(const FaultModel& model) { model_ = model; }

 private:
  bool chance(int per_mille);
  std::int64_t jitter_us();
  std::int64_t one_way_us();

  FaultModel model_;
  rhp::Pcg32 random_;
};

// What the conditioner itself did to the traffic it was given.
struct ConditionerStats {
  std::uint64_t lost = 0;                // unreliable copies the model dropped
  std::uint64_t duplicated = 0;          // unreliable extra copies sent
  std::uint64_t reordered = 0;           // unreliable messages held back
  std::uint64_t retransmissions = 0;     // reliable losses turned into delays
  std::uint64_t queue_dropped = 0;       // unreliable messages over the queue capacity
  std::uint64_t queue_refused = 0;       // reliable sends refused over the queue capacity
  std::uint64_t disconnect_dropped = 0;  // queued messages of a peer that went away
};

// A Transport that conditions what it sends, wrapping another transport (put
// one on each end for symmetric faults). Messages wait in a bounded queue and
// are handed to inner->send when due, from send() or service(). Each channel
// keeps the semantics ENet gives it over a lossy network:
// - reliable channels lose nothing and never duplicate (a loss becomes a
//   retransmission delay) and keep order per (peer, channel): a message waits
//   behind a delayed earlier one (head-of-line blocking);
// - Channel::unreliable really loses, duplicates and reorders.
// Over the queue capacity an unreliable message is dropped (and counted), as a
// full router would; a reliable one is refused — send() returns false and
// counts it in messages_refused — because dropping it would break the channel's
// promise and queueing it would make the queue unbounded; the caller learns at
// once, as it does for an unknown peer.
class ConditionedTransport final : public Transport {
 public:
  static constexpr std::size_t kDefaultQueueCapacity = 4096;

  // Takes ownership of `inner` (not null). `clock` gives the time in µs (a
  // virtual one in tests).
  ConditionedTransport(std::unique_ptr<Transport> inner, const FaultModel& model, std::uint64_t seed,
                       Clock clock, std::size_t queue_capacity = kDefaultQueueCapacity);

  bool send(PeerId peer, Channel channel, std::span<const std::uint8_t> bytes) override;
  // Hands due messages to the inner transport, then services it, waiting no
  // longer than until the next queued message is due.
  void service(int timeout_ms) override;
  // Forwards the inner transport's events; a peer's disconnected event drops
  // what is still queued for it.
  bool poll(TransportEvent& out) override;
  // Drops what is queued for `peer`, then disconnects it on the inner transport.
  void disconnect(PeerId peer) override;
  LinkStats link(PeerId peer) const override;
  // The inner transport's counters plus the conditioner's own drops (losses
  // and queue overflow in datagrams_dropped, refused reliable sends in
  // messages_refused).
  TransportCounters counters() const override;

  ConditionerStats stats() const { return stats_; }
  std::size_t queued() const { return queue_.size(); }
  const FaultModel& model() const { return injector_.model(); }
  void set_model(const FaultModel& model) { injector_.set_model(model); }
  Transport& inner() { return *inner_; }

 private:
  struct Pending {
    PeerId peer = 0;
    Channel channel = Channel::control;
    std::vector<std::uint8_t> bytes;
  };
  // Due time, then the order send() was called in, so equal times keep order.
  using QueueKey = std::pair<std::int64_t, std::uint64_t>;

  void flush_due(std::int64_t now_us);
  void drop_queued(PeerId peer);
  bool enqueue(std::int64_t due_us, PeerId peer, Channel channel, std::span<const std::uint8_t> bytes);

  std::unique_ptr<Transport> inner_;
  FaultInjector injector_;
  Clock clock_;
  std::size_t queue_capacity_;
  // An ordered map rather than a heap: a disconnect removes a peer's entries
  // from the middle. Allocation per message is acceptable in a test tool.
  std::map<QueueKey, Pending> queue_;
  std::uint64_t next_sequence_ = 0;
  // The latest due time queued per reliable (peer, channel): a later message
  // is never due before it.
  std::unordered_map<PeerId, std::array<std::int64_t, kChannelCount>> reliable_tail_us_;
  ConditionerStats stats_;
  std::uint64_t refused_oversized_ = 0;
};

}  // namespace rhp::net
