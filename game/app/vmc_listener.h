// game::app — a BodySource that listens for the VMC protocol (OSC over UDP,
// from XR Animator, VSeeFace, ...). The socket lives here because nothing in
// rhp/ opens one; decoding is rhp::acquire::VmcDecoder's, on the caller's thread.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "rhp/acquire/body_source.h"
#include "rhp/acquire/vmc.h"
#include "rhp/core/expected.h"

namespace rhp::app {

// Datagrams waiting for poll(). A tracker sends ~60 a second, so this is
// seconds of backlog; when full the oldest is dropped (stale motion is worth
// less than fresh) and counted.
inline constexpr std::size_t kMaxQueuedDatagrams = 256;

class VmcListener final : public acquire::BodySource {
 public:
  // Binds a UDP socket on `bind_address` (IPv4 dotted quad) and `port` (0 = any
  // free port; see port()) and starts the receive thread. Fails with a message
  // naming the address, port and errno text. `queue_capacity` (1 ..
  // kMaxQueuedDatagrams) exists so tests can fill the queue quickly.
  static Expected<std::unique_ptr<VmcListener>> open(int port, const std::string& bind_address = "127.0.0.1",
                                                     std::size_t queue_capacity = kMaxQueuedDatagrams);
  // Stops and joins the receive thread (within its receive timeout) and closes the socket.
  ~VmcListener() override;
  VmcListener(const VmcListener&) = delete;
  VmcListener& operator=(const VmcListener&) = delete;

  // Decodes the queued datagrams on the caller's thread and appends their
  // frames. A malformed datagram is logged (the first few) and counted, and
  // polling goes on: one bad packet does not end the stream. Fails only when
  // the socket has failed; frames decoded before that are kept in `out`.
  Status poll(std::vector<body::BodyFrame>& out) override;
  // "vmc: udp 39539".
  std::string name() const override;
  int port() const { return port_; }

  // The decoder's counters (datagrams decoded, malformed, ...); poll()'s thread only.
  const acquire::VmcCounters& counters() const { return decoder_.counters(); }
  // Datagrams the receive thread has taken off the socket, and those it
  // dropped from a full queue. Safe from any thread.
  std::uint64_t received() const { return received_.load(); }
  std::uint64_t dropped() const { return dropped_.load(); }

 private:
  struct Slot {
    std::vector<std::uint8_t> bytes;
    std::int64_t received_us = 0;
  };

  VmcListener(int fd, int port, std::size_t queue_capacity);
  void receive_loop();

  const int fd_;
  const int port_;
  acquire::VmcDecoder decoder_;

  std::mutex mutex_;  // guards ring_, head_, count_, failure_
  std::vector<Slot> ring_;
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::string failure_;  // set once when the socket fails

  std::vector<Slot> draining_;  // poll()'s side of the swap; buffers circulate, none are freed
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::uint64_t logged_malformed_ = 0;
  std::thread thread_;
};

}  // namespace rhp::app
