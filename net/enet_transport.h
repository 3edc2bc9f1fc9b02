// rhp::net — the lockstep's transport across sites: ENet over UDP, with the
// room's security in front of it. Before ENet sees a datagram, the intercept
// hook runs the room-code handshake (room_crypto.h) and drops everything from
// addresses that have not completed one, so a flood of fake connects never
// allocates a peer (admission.h rate-limits the handshakes themselves). Every
// message after the handshake is sealed: encrypted, authenticated, replay-checked.
// One thread owns each EnetTransport, as ENet requires.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "net/room_crypto.h"
#include "net/transport.h"
#include "rhp/core/expected.h"

namespace rhp::net {

struct EnetListenConfig {
  std::uint16_t port = 0;  // 0: any free port (see EnetTransport::port)
  RoomKey room;
  std::size_t max_peers = 80;  // seats plus joins in flight
};

struct EnetConnectConfig {
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;
  RoomKey room;
  std::int64_t timeout_ms = 10'000;  // handshake and connect; then a disconnected event
};

class EnetTransport final : public Transport {
 public:
  static Expected<std::unique_ptr<EnetTransport>> listen(const EnetListenConfig& config);
  static Expected<std::unique_ptr<EnetTransport>> connect(const EnetConnectConfig& config);
  ~EnetTransport() override;
  EnetTransport(const EnetTransport&) = delete;
  EnetTransport& operator=(const EnetTransport&) = delete;

  std::uint16_t port() const;
  // ENet peers allocated (connecting or connected): what a flood must not fill.
  std::size_t enet_peers_in_use() const;

  bool send(PeerId peer, Channel channel, std::span<const std::uint8_t> bytes) override;
  void service(int timeout_ms) override;
  bool poll(TransportEvent& out) override;
  void disconnect(PeerId peer) override;
  LinkStats link(PeerId peer) const override;
  TransportCounters counters() const override;

  struct Impl;

 private:
  explicit EnetTransport(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Parses "HOST:PORT" (IPv4 or a name).
Expected<std::pair<std::string, std::uint16_t>> parse_host_port(const std::string& text);

}  // namespace rhp::net
