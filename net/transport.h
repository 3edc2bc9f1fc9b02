// rhp::net — how lockstep messages travel between the host and the sites. One
// small interface with three implementations: ENet over UDP
// (enet_transport.h), an in-process loopback (loopback.h) and a
// fault-injecting conditioner that wraps either (conditioner.h). The lockstep
// host and client (lockstep.h) see only this interface, so `rhp play` with
// bots runs the same path as a game across sites.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace rhp::net {

using PeerId = std::uint32_t;

// Channels are planned so a snapshot transfer never stalls turn traffic: each
// reliable channel is its own ordered queue.
enum class Channel : std::uint8_t {
  control = 0,     // reliable, ordered: join, inputs, turn bundles, checksums
  snapshot = 1,    // reliable, ordered, a queue of its own: state transfers
  unreliable = 2,  // may be lost, duplicated or reordered: pings, pongs
  voice = 3,       // unreliable too, on its own so voice never queues with turn traffic
};
inline constexpr std::size_t kChannelCount = 4;
constexpr bool is_reliable(Channel c) { return c == Channel::control || c == Channel::snapshot; }

// The largest message any transport carries (a 64-participant snapshot fits).
inline constexpr std::size_t kMaxMessageBytes = std::size_t{1} << 20;

struct TransportEvent {
  enum class Kind : std::uint8_t { connected, disconnected, message };
  Kind kind = Kind::message;
  PeerId peer = 0;
  Channel channel = Channel::control;
  std::vector<std::uint8_t> bytes;  // the message (Kind::message only)
};

// What crossed one link, counted on the wire (headers included where the
// transport has them).
struct LinkStats {
  std::uint64_t bytes_sent = 0;
  std::uint64_t bytes_received = 0;
};

// Traffic a transport refused before it reached the session.
struct TransportCounters {
  std::uint64_t datagrams_dropped = 0;   // from addresses without a handshake, bad seals, replays
  std::uint64_t handshakes_refused = 0;  // wrong room code, malformed, rate-limited
  std::uint64_t messages_refused = 0;    // send() of an oversized message or to an unknown peer
  std::uint64_t wire_bytes_sent = 0;     // every datagram, protocol headers and handshakes included
  std::uint64_t wire_bytes_received = 0;
};

class Transport {
 public:
  virtual ~Transport() = default;
  // Queues `bytes` for `peer` on `channel`. False (and counted) for a message
  // over kMaxMessageBytes or a peer that is not connected; nothing is sent.
  virtual bool send(PeerId peer, Channel channel, std::span<const std::uint8_t> bytes) = 0;
  // Sends what is queued and takes in what arrived, waiting at most
  // `timeout_ms` for traffic (0: do not wait).
  virtual void service(int timeout_ms) = 0;
  // The next event taken in by service(), if any.
  virtual bool poll(TransportEvent& out) = 0;
  // Drops a peer; its disconnected event follows.
  virtual void disconnect(PeerId peer) = 0;
  virtual LinkStats link(PeerId peer) const = 0;
  virtual TransportCounters counters() const = 0;
};

// Microseconds on a monotonic clock. The lockstep and the conditioner take one
// so tests can run them on a virtual clock; real sessions use steady_clock_us.
using Clock = std::function<std::int64_t()>;
std::int64_t steady_clock_us();

}  // namespace rhp::net
