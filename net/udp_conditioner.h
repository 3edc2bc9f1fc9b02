// rhp::net — a UDP proxy that conditions the traffic of real processes: clients
// talk to it as if it were the server, and it forwards each datagram to the
// real target through a socket of that client's own, applying a FaultModel in
// each direction. It never reads the payload, so ENet and its encryption pass
// through unchanged. `rhp-netcond` (tools/netcond) is its command line.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "net/conditioner.h"
#include "rhp/core/expected.h"

namespace rhp::net {

struct UdpConditionerConfig {
  std::uint16_t listen_port = 0;          // 0: the system picks one; port() tells which
  std::string listen_host = "127.0.0.1";  // an IPv4 address; "0.0.0.0" for every interface
  std::string target_host;                // an IPv4 address or a host name
  std::uint16_t target_port = 0;
  FaultModel up;           // client → target
  FaultModel down;         // target → client
  std::uint64_t seed = 1;  // each direction draws from its own stream of it
  std::size_t max_clients = 256;
  int client_idle_timeout_ms = 60'000;  // a client silent this long loses its upstream socket
  std::size_t queue_capacity = 4096;    // datagrams waiting for their delivery time, both directions
};

// Counts of one direction.
struct UdpDirectionStats {
  std::uint64_t datagrams_in = 0;   // received
  std::uint64_t datagrams_out = 0;  // sent on (duplicates included)
  std::uint64_t lost = 0;           // dropped by the fault model
  std::uint64_t duplicated = 0;     // extra copies sent
  std::uint64_t reordered = 0;      // held back so later ones could overtake
  std::uint64_t queue_dropped = 0;  // over the delay queue's capacity, or their client expired
};

struct UdpConditionerStats {
  UdpDirectionStats up;               // client → target
  UdpDirectionStats down;             // target → client
  std::uint64_t clients = 0;          // clients with an upstream socket now
  std::uint64_t clients_refused = 0;  // datagrams from new clients over max_clients
  std::uint64_t send_errors = 0;      // sendto failures (e.g. nothing listening at the target)
};

class UdpConditioner {
 public:
  // Binds the listen socket, resolves the target and starts the proxy's
  // thread. Errors name what failed: a bad config, an unknown host, a port in use.
  static rhp::Expected<std::unique_ptr<UdpConditioner>> start(const UdpConditionerConfig& config);

  // Stops and joins the thread, closes every socket; queued datagrams are dropped.
  ~UdpConditioner();
  UdpConditioner(const UdpConditioner&) = delete;
  UdpConditioner& operator=(const UdpConditioner&) = delete;

  // The port clients send to.
  std::uint16_t port() const { return port_; }
  // A snapshot; each count is read atomically, the set is not.
  UdpConditionerStats stats() const;
  // New fault models, taking effect on the next datagram; the generators keep their state.
  void set_faults(const FaultModel& up, const FaultModel& down);

 private:
  struct Impl;  // the sockets, the queue and the proxy loop (udp_conditioner.cpp)

  explicit UdpConditioner(std::unique_ptr<Impl> impl);

  std::unique_ptr<Impl> impl_;
  std::uint16_t port_ = 0;
  std::thread thread_;
};

}  // namespace rhp::net
