// rhp::net — an in-process transport: a host end and any number of site ends
// joined by queues, with the reliable, ordered delivery of ENet's reliable
// channels and nothing lost. `rhp play` runs its host and its site over it, so
// a local game goes through the same lockstep as a game across sites; tests
// wrap it in a ConditionedTransport for faults on a virtual clock.
#pragma once

#include <deque>
#include <map>
#include <memory>

#include "net/transport.h"

namespace rhp::net {

class LoopbackNetwork {
 public:
  LoopbackNetwork();
  // The host end (one per network; peers are numbered from 1 as sites connect).
  std::unique_ptr<Transport> listen();
  // A site end; its only peer is the host, PeerId 0, connected at its first service().
  std::unique_ptr<Transport> connect();

  struct State;

 private:
  std::shared_ptr<State> state_;
};

}  // namespace rhp::net
