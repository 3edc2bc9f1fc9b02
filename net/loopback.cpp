#include "net/loopback.h"

#include "rhp/core/assert.h"

namespace rhp::net {

// Every end's inbox, keyed by end id (0: the host). Single-threaded by design:
// the loopback serves a host and sites that one loop services in turn.
struct LoopbackNetwork::State {
  struct End {
    std::deque<TransportEvent> inbox;
    std::map<PeerId, LinkStats> links;
    bool open = true;
    TransportCounters counters;
  };
  std::map<PeerId, End> ends;  // 0: the host; sites 1, 2, ...
  PeerId next_site = 1;
  bool host_listening = false;
};

namespace {

class LoopbackEnd final : public Transport {
 public:
  LoopbackEnd(std::shared_ptr<LoopbackNetwork::State> state, PeerId self)
      : state_(std::move(state)), self_(self) {}
  ~LoopbackEnd() override {
    auto& me = state_->ends[self_];
    me.open = false;
    for (auto& [peer, _] : me.links) notify_disconnect(peer);
  }

  bool send(PeerId peer, Channel channel, std::span<const std::uint8_t> bytes) override {
    auto& me = state_->ends[self_];
    const PeerId target = to_end(peer);
    auto it = state_->ends.find(target);
    if (bytes.size() > kMaxMessageBytes || !me.links.contains(peer) || it == state_->ends.end() ||
        !it->second.open) {
      ++me.counters.messages_refused;
      return false;
    }
    TransportEvent ev;
    ev.kind = TransportEvent::Kind::message;
    ev.peer = from_end(target);
    ev.channel = channel;
    ev.bytes.assign(bytes.begin(), bytes.end());
    me.links[peer].bytes_sent += bytes.size();
    it->second.links[ev.peer].bytes_received += bytes.size();
    it->second.inbox.push_back(std::move(ev));
    return true;
  }
  void service(int /*timeout_ms*/) override {}
  bool poll(TransportEvent& out) override {
    auto& inbox = state_->ends[self_].inbox;
    if (inbox.empty()) return false;
    out = std::move(inbox.front());
    inbox.pop_front();
    return true;
  }
  void disconnect(PeerId peer) override {
    auto& me = state_->ends[self_];
    if (!me.links.contains(peer)) return;
    notify_disconnect(peer);
    TransportEvent ev;
    ev.kind = TransportEvent::Kind::disconnected;
    ev.peer = peer;
    me.inbox.push_back(std::move(ev));
    me.links.erase(peer);
  }
  LinkStats link(PeerId peer) const override {
    const auto& me = state_->ends[self_];
    auto it = me.links.find(peer);
    return it == me.links.end() ? LinkStats{} : it->second;
  }
  TransportCounters counters() const override { return state_->ends[self_].counters; }

 private:
  // A site's only peer (0) is the host's end; the host's peer N is site end N.
  PeerId to_end(PeerId peer) const { return self_ == 0 ? peer : 0; }
  PeerId from_end(PeerId target) const {
    (void)target;
    return self_ == 0 ? 0 : self_;
  }
  void notify_disconnect(PeerId peer) {
    auto it = state_->ends.find(to_end(peer));
    if (it == state_->ends.end()) return;
    const PeerId as_seen = self_ == 0 ? 0 : self_;
    if (it->second.links.erase(as_seen) == 0) return;
    TransportEvent ev;
    ev.kind = TransportEvent::Kind::disconnected;
    ev.peer = as_seen;
    it->second.inbox.push_back(std::move(ev));
  }

  std::shared_ptr<LoopbackNetwork::State> state_;
  PeerId self_;
};

}  // namespace

LoopbackNetwork::LoopbackNetwork() : state_(std::make_shared<State>()) {}

std::unique_ptr<Transport> LoopbackNetwork::listen() {
  RHP_ASSERT(!state_->host_listening, "LoopbackNetwork: one host per network");
  state_->host_listening = true;
  state_->ends[0];
  return std::make_unique<LoopbackEnd>(state_, 0);
}

std::unique_ptr<Transport> LoopbackNetwork::connect() {
  RHP_ASSERT(state_->host_listening, "LoopbackNetwork: connect before listen");
  const PeerId id = state_->next_site++;
  auto& site = state_->ends[id];
  auto& host = state_->ends[0];
  // Both ends learn of the connection at their next poll, as over ENet.
  site.links[0];
  host.links[id];
  TransportEvent to_site;
  to_site.kind = TransportEvent::Kind::connected;
  to_site.peer = 0;
  site.inbox.push_back(std::move(to_site));
  TransportEvent to_host;
  to_host.kind = TransportEvent::Kind::connected;
  to_host.peer = id;
  host.inbox.push_back(std::move(to_host));
  return std::make_unique<LoopbackEnd>(state_, id);
}

}  // namespace rhp::net
