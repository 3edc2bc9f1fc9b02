#include "net/enet_transport.h"

#include <enet/enet.h>

#include <algorithm>
#include <deque>
#include <map>
#include <mutex>
#include <optional>

#include "net/admission.h"
#include "rhp/core/assert.h"
#include "rhp/core/log.h"

namespace rhp::net {

namespace {

constexpr std::int64_t kHandshakeResendMs = 250;
// A reliable message not acknowledged for this long means the peer is gone.
constexpr enet_uint32 kPeerTimeoutMs = 30'000;
constexpr enet_uint32 kRetransmitFloorMs = 200;

// ENet doubles a reliable command's retransmission timeout on every loss,
// without bound. At 25 % loss each way a round trip fails 44 % of the time, so
// a few losses in a row push the next retry tens of seconds out: the channel
// stalls behind it and ENet then drops the peer. Lockstep traffic wants steady
// retries instead, so each command in flight is capped at twice the current
// retransmission timeout. ENet has no call for it; its queues are public in enet.h.
void cap_retransmission(ENetPeer* peer) {
  const enet_uint32 cap =
      std::max<enet_uint32>(2 * (peer->roundTripTime + 4 * peer->roundTripTimeVariance), kRetransmitFloorMs);
  for (ENetListIterator it = enet_list_begin(&peer->sentReliableCommands);
       it != enet_list_end(&peer->sentReliableCommands); it = enet_list_next(it)) {
    auto* command = reinterpret_cast<ENetOutgoingCommand*>(it);
    if (command->roundTripTimeout > cap) command->roundTripTimeout = cap;
  }
  if (!enet_list_empty(&peer->sentReliableCommands)) {
    auto* first = reinterpret_cast<ENetOutgoingCommand*>(enet_list_begin(&peer->sentReliableCommands));
    const enet_uint32 due = first->sentTime + first->roundTripTimeout;
    if (static_cast<std::int32_t>(due - peer->nextTimeout) < 0) peer->nextTimeout = due;
  }
}

std::int64_t now_ms() { return steady_clock_us() / 1000; }

Address address_of(const ENetAddress& a) { return Address{a.host, a.port}; }

// Our PeerId rides in ENet's per-peer user pointer, offset by one so null means "none yet".
void tag_peer(ENetPeer* peer, PeerId id) {
  peer->data = reinterpret_cast<void*>(static_cast<std::uintptr_t>(id) + 1);
}
std::optional<PeerId> peer_id(const ENetPeer* peer) {
  if (peer->data == nullptr) return std::nullopt;
  return static_cast<PeerId>(reinterpret_cast<std::uintptr_t>(peer->data) - 1);
}

// ENet's intercept hook gets the ENetHost, not our transport: this registry
// maps one to the other (ENetHost has no user pointer in 1.3).
std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
std::map<ENetHost*, EnetTransport::Impl*>& registry() {
  static std::map<ENetHost*, EnetTransport::Impl*> r;
  return r;
}

Status init_enet() {
  static const int rc = [] {
    const int r = enet_initialize();
    if (r == 0) std::atexit(enet_deinitialize);
    return r;
  }();
  if (rc != 0) return fail("ENet: enet_initialize failed");
  return {};
}

}  // namespace

struct EnetTransport::Impl {
  struct Peer {
    ENetPeer* peer = nullptr;
    SealedChannel channel;
    LinkStats stats;
    Address address;
  };

  bool is_host = false;
  ENetHost* host = nullptr;
  RoomKey room;
  AdmissionGate gate;  // host only
  std::map<PeerId, Peer> peers;
  PeerId next_peer = 1;
  std::deque<TransportEvent> events;
  TransportCounters counters;
  std::vector<std::uint8_t> sealed;
  std::vector<std::uint8_t> plain;

  // Client only: the handshake with the host, then the ENet connection.
  ENetAddress server{};
  std::unique_ptr<ClientHandshake> handshake;
  std::vector<std::uint8_t> last_handshake_datagram;
  std::int64_t last_handshake_ms = 0;
  std::int64_t connect_deadline_ms = 0;
  ENetPeer* server_peer = nullptr;
  bool connect_sent = false;
  bool gave_up = false;

  ~Impl() {
    if (host == nullptr) return;
    for (auto& [id, p] : peers) enet_peer_reset(p.peer);
    if (server_peer != nullptr && peers.empty()) enet_peer_reset(server_peer);
    {
      std::lock_guard lock(registry_mutex());
      registry().erase(host);
    }
    enet_host_destroy(host);
  }

  void send_raw(const ENetAddress& to, std::span<const std::uint8_t> datagram) {
    ENetBuffer b;
    b.data = const_cast<std::uint8_t*>(datagram.data());
    b.dataLength = datagram.size();
    enet_socket_send(host->socket, &to, &b, 1);
    counters.wire_bytes_sent += datagram.size();
  }

  // 1: consumed here, 0: ENet processes it.
  int intercept() {
    const std::span<const std::uint8_t> data(host->receivedData, host->receivedDataLength);
    const Address from = address_of(host->receivedAddress);
    counters.wire_bytes_received += data.size();
    return is_host ? host_intercept(from, data) : client_intercept(from, data);
  }

  int host_intercept(Address from, std::span<const std::uint8_t> data) {
    const std::int64_t now = now_ms();
    const HandshakeKind kind = handshake_kind(data);
    if (gate.admitted(from) && kind != HandshakeKind::knock) {
      if (kind == HandshakeKind::proof) return 1;  // a resent proof after admission
      gate.note_traffic(from, now);
      return 0;
    }
    switch (kind) {
      case HandshakeKind::knock: {
        if (!gate.allow_knock(from, now)) {
          ++counters.handshakes_refused;
          return 1;
        }
        if (PendingHandshake* p = gate.pending(from, now);
            p != nullptr && std::equal(p->client_nonce.begin(), p->client_nonce.end(), data.begin() + 5)) {
          send_raw(host->receivedAddress, p->challenge);  // a resent knock: the same challenge
          return 1;
        }
        PendingHandshake pending;
        auto challenge = host_challenge(room, data, pending);
        if (!challenge.ok()) {
          ++counters.handshakes_refused;
          return 1;
        }
        gate.put_pending(from, pending, now);
        send_raw(host->receivedAddress, challenge.value());
        return 1;
      }
      case HandshakeKind::proof: {
        PendingHandshake* p = gate.pending(from, now);
        if (p == nullptr) {
          ++counters.handshakes_refused;
          return 1;
        }
        auto keys = host_finish(room, *p, data);
        if (!keys.ok()) {
          ++counters.handshakes_refused;
          log_warn("net", "enet: handshake from " + to_string(from) + " refused: " + keys.error().message);
          return 1;
        }
        gate.admit(from, keys.value(), now);
        return 1;
      }
      case HandshakeKind::challenge:
      case HandshakeKind::none:
        ++counters.datagrams_dropped;  // not admitted: ENet never sees it, no peer is allocated
        return 1;
    }
    return 1;
  }

  int client_intercept(Address from, std::span<const std::uint8_t> data) {
    if (from != address_of(server)) {
      ++counters.datagrams_dropped;
      return 1;
    }
    if (handshake_kind(data) == HandshakeKind::challenge) {
      auto proof = handshake->on_challenge(data);
      if (!proof.ok()) {
        if (counters.handshakes_refused++ == 0)
          log_warn("net", "enet: the host's challenge is refused: " + proof.error().message);
        return 1;
      }
      last_handshake_datagram = proof.value();
      send_raw(server, last_handshake_datagram);
      last_handshake_ms = now_ms();
      if (!connect_sent) {
        connect_sent = true;
        server_peer = enet_host_connect(host, &server, kChannelCount, 0);
      }
      return 1;
    }
    if (!handshake->complete()) {
      ++counters.datagrams_dropped;
      return 1;
    }
    return 0;
  }

  void client_tick() {
    if (is_host || !peers.empty() || gave_up) return;
    const std::int64_t now = now_ms();
    // Challenges that fail their MAC, again and again: the host has another room code.
    if (now > connect_deadline_ms || (!handshake->complete() && counters.handshakes_refused >= 3)) {
      gave_up = true;
      if (server_peer != nullptr) enet_peer_reset(server_peer);
      server_peer = nullptr;
      TransportEvent ev;
      ev.kind = TransportEvent::Kind::disconnected;
      ev.peer = 0;
      events.push_back(std::move(ev));
      log_warn("net", handshake->complete() ? "enet: the host did not accept the connection in time"
                      : counters.handshakes_refused
                          ? "enet: the host there has another room code (check --room)"
                          : "enet: no answer from a host at that address");
      return;
    }
    // Datagrams get lost: resend the knock (or the proof) until connected.
    if (now - last_handshake_ms >= kHandshakeResendMs) {
      if (last_handshake_datagram.empty()) last_handshake_datagram = handshake->knock();
      send_raw(server, last_handshake_datagram);
      last_handshake_ms = now;
    }
  }

  Peer* find(PeerId id) {
    auto it = peers.find(id);
    return it == peers.end() ? nullptr : &it->second;
  }

  void on_event(const ENetEvent& e) {
    switch (e.type) {
      case ENET_EVENT_TYPE_CONNECT: {
        const Address a = address_of(e.peer->address);
        const SessionKeys* keys = is_host ? gate.keys(a) : &handshake->keys();
        if (keys == nullptr) {  // cannot happen: ENet only saw datagrams of admitted addresses
          enet_peer_reset(e.peer);
          return;
        }
        const PeerId id = is_host ? next_peer++ : 0;
        // Only the time without an acknowledgement decides the peer is gone (see cap_retransmission).
        enet_peer_timeout(e.peer, 1u << 30, kPeerTimeoutMs, kPeerTimeoutMs);
        tag_peer(e.peer, id);
        peers.emplace(id, Peer{e.peer, SealedChannel(*keys), {}, a});
        TransportEvent ev;
        ev.kind = TransportEvent::Kind::connected;
        ev.peer = id;
        events.push_back(std::move(ev));
        return;
      }
      case ENET_EVENT_TYPE_DISCONNECT: {
        const std::optional<PeerId> tagged = peer_id(e.peer);
        if (!tagged) return;
        const PeerId id = *tagged;
        e.peer->data = nullptr;
        if (auto it = peers.find(id); it != peers.end()) {
          if (is_host) gate.forget(it->second.address);
          peers.erase(it);
        }
        if (!is_host) server_peer = nullptr;
        TransportEvent ev;
        ev.kind = TransportEvent::Kind::disconnected;
        ev.peer = id;
        events.push_back(std::move(ev));
        return;
      }
      case ENET_EVENT_TYPE_RECEIVE: {
        const std::optional<PeerId> id = peer_id(e.peer);
        Peer* p = id ? find(*id) : nullptr;
        if (p != nullptr && e.channelID < kChannelCount) {
          auto opened = p->channel.open({e.packet->data, e.packet->dataLength}, plain);
          if (opened.ok()) {
            p->stats.bytes_received += e.packet->dataLength;
            TransportEvent ev;
            ev.kind = TransportEvent::Kind::message;
            ev.peer = *id;
            ev.channel = static_cast<Channel>(e.channelID);
            ev.bytes.assign(opened.value().begin(), opened.value().end());
            events.push_back(std::move(ev));
          } else {
            ++counters.datagrams_dropped;
          }
        } else {
          ++counters.datagrams_dropped;
        }
        enet_packet_destroy(e.packet);
        return;
      }
      case ENET_EVENT_TYPE_NONE:
        return;
    }
  }
};

namespace {

int ENET_CALLBACK intercept_hook(ENetHost* host, ENetEvent* /*event*/) {
  EnetTransport::Impl* impl = nullptr;
  {
    std::lock_guard lock(registry_mutex());
    auto it = registry().find(host);
    if (it != registry().end()) impl = it->second;
  }
  return impl == nullptr ? 1 : impl->intercept();
}

Expected<ENetHost*> make_host(const ENetAddress* address, std::size_t peers, EnetTransport::Impl* impl) {
  if (auto st = init_enet(); !st.ok()) return st.error();
  ENetHost* host = enet_host_create(address, peers, kChannelCount, 0, 0);
  if (host == nullptr)
    return fail(address != nullptr
                    ? "ENet: cannot listen on UDP port " + std::to_string(address->port) + " (in use?)"
                    : "ENet: cannot create a UDP socket");
  // Bounded buffers: one message is at most a sealed kMaxMessageBytes.
  host->maximumPacketSize = kMaxSealedBytes;
  host->maximumWaitingData = 4 * kMaxSealedBytes;
  host->duplicatePeers = peers;
  host->intercept = intercept_hook;
  std::lock_guard lock(registry_mutex());
  registry()[host] = impl;
  return host;
}

}  // namespace

EnetTransport::EnetTransport(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
EnetTransport::~EnetTransport() = default;

Expected<std::unique_ptr<EnetTransport>> EnetTransport::listen(const EnetListenConfig& config) {
  auto impl = std::make_unique<Impl>();
  impl->is_host = true;
  impl->room = config.room;
  ENetAddress address{};
  address.host = ENET_HOST_ANY;
  address.port = config.port;
  auto host = make_host(&address, config.max_peers, impl.get());
  if (!host.ok()) return host.error();
  impl->host = host.value();
  return std::unique_ptr<EnetTransport>(new EnetTransport(std::move(impl)));
}

Expected<std::unique_ptr<EnetTransport>> EnetTransport::connect(const EnetConnectConfig& config) {
  auto impl = std::make_unique<Impl>();
  impl->room = config.room;
  if (auto st = init_enet(); !st.ok()) return st.error();
  if (enet_address_set_host(&impl->server, config.host.c_str()) != 0)
    return fail("ENet: cannot resolve host '" + config.host + "'");
  impl->server.port = config.port;
  auto host = make_host(nullptr, 1, impl.get());
  if (!host.ok()) return host.error();
  impl->host = host.value();
  impl->handshake = std::make_unique<ClientHandshake>(config.room);
  impl->connect_deadline_ms = now_ms() + config.timeout_ms;
  impl->last_handshake_ms = now_ms() - kHandshakeResendMs;
  return std::unique_ptr<EnetTransport>(new EnetTransport(std::move(impl)));
}

std::uint16_t EnetTransport::port() const {
  ENetAddress a{};
  enet_socket_get_address(impl_->host->socket, &a);
  return a.port;
}

std::size_t EnetTransport::enet_peers_in_use() const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < impl_->host->peerCount; ++i)
    if (impl_->host->peers[i].state != ENET_PEER_STATE_DISCONNECTED) ++n;
  return n;
}

bool EnetTransport::send(PeerId peer, Channel channel, std::span<const std::uint8_t> bytes) {
  Impl::Peer* p = impl_->find(peer);
  if (p == nullptr || bytes.size() > kMaxMessageBytes) {
    ++impl_->counters.messages_refused;
    return false;
  }
  p->channel.seal(bytes, impl_->sealed);
  const enet_uint32 flags = is_reliable(channel) ? ENET_PACKET_FLAG_RELIABLE : ENET_PACKET_FLAG_UNSEQUENCED;
  ENetPacket* packet = enet_packet_create(impl_->sealed.data(), impl_->sealed.size(), flags);
  if (packet == nullptr || enet_peer_send(p->peer, static_cast<enet_uint8>(channel), packet) != 0) {
    if (packet != nullptr) enet_packet_destroy(packet);
    ++impl_->counters.messages_refused;
    return false;
  }
  p->stats.bytes_sent += impl_->sealed.size();
  return true;
}

void EnetTransport::service(int timeout_ms) {
  impl_->client_tick();
  for (std::size_t i = 0; i < impl_->host->peerCount; ++i)
    if (impl_->host->peers[i].state == ENET_PEER_STATE_CONNECTED) cap_retransmission(&impl_->host->peers[i]);
  ENetEvent e;
  // The first call may wait; then take whatever else is already there.
  int rc = enet_host_service(impl_->host, &e, static_cast<enet_uint32>(std::max(timeout_ms, 0)));
  while (rc > 0) {
    impl_->on_event(e);
    rc = enet_host_service(impl_->host, &e, 0);
  }
  enet_host_flush(impl_->host);
}

bool EnetTransport::poll(TransportEvent& out) {
  if (impl_->events.empty()) return false;
  out = std::move(impl_->events.front());
  impl_->events.pop_front();
  return true;
}

void EnetTransport::disconnect(PeerId peer) {
  Impl::Peer* p = impl_->find(peer);
  if (p == nullptr) return;
  // Let what is queued (a refusal) go out first, then the disconnect event follows.
  enet_peer_disconnect_later(p->peer, 0);
}

LinkStats EnetTransport::link(PeerId peer) const {
  const Impl::Peer* p = impl_->find(peer);
  return p == nullptr ? LinkStats{} : p->stats;
}

TransportCounters EnetTransport::counters() const {
  TransportCounters c = impl_->counters;
  c.wire_bytes_sent += impl_->host->totalSentData;  // ENet's datagrams (ours are the handshakes)
  return c;
}

Expected<std::pair<std::string, std::uint16_t>> parse_host_port(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    return fail("'" + text + "' is not HOST:PORT");
  const std::string port = text.substr(colon + 1);
  if (port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5 || std::stoi(port) == 0 ||
      std::stoi(port) > 65535)
    return fail("'" + port + "' is not a port (1-65535)");
  return std::pair{text.substr(0, colon), static_cast<std::uint16_t>(std::stoi(port))};
}

}  // namespace rhp::net
