#include "game/app/vmc_listener.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "rhp/core/log.h"

namespace rhp::app {
namespace {

constexpr std::string_view kLogModule = "vmc";
// How long recvfrom blocks before the thread looks at stop_: the destructor
// waits at most this long.
constexpr int kReceiveTimeoutMs = 20;
// A tracker sending garbage must not flood the log; the counters keep the tally.
constexpr std::uint64_t kMaxLoggedMalformed = 5;

std::int64_t now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string errno_text(int err) { return std::strerror(err); }

}  // namespace

Expected<std::unique_ptr<VmcListener>> VmcListener::open(int port, const std::string& bind_address,
                                                         std::size_t queue_capacity) {
  RHP_ASSERT(queue_capacity >= 1 && queue_capacity <= kMaxQueuedDatagrams,
             "VmcListener queue capacity out of range");
  const std::string where = "vmc: udp " + bind_address + ":" + std::to_string(port);
  if (port < 0 || port > 65535) return fail(where + ": port must be 0 (any free port) .. 65535");
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, bind_address.c_str(), &addr.sin_addr) != 1) {
    return fail(where + ": bind address '" + bind_address + "' is not an IPv4 address such as 127.0.0.1");
  }
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return fail(where + ": cannot create a UDP socket: " + errno_text(errno));
  timeval timeout{};
  timeout.tv_usec = kReceiveTimeoutMs * 1000;
  if (::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout) != 0) {
    const int err = errno;
    ::close(fd);
    return fail(where + ": cannot set the receive timeout: " + errno_text(err));
  }
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    ::close(fd);
    return fail(
        where + ": cannot bind: " + errno_text(err) +
        (err == EADDRINUSE ? " (another program, perhaps another tracker receiver, holds the port)" : ""));
  }
  sockaddr_in bound{};
  socklen_t bound_size = sizeof bound;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &bound_size) != 0) {
    const int err = errno;
    ::close(fd);
    return fail(where + ": cannot read the bound port: " + errno_text(err));
  }
  return std::unique_ptr<VmcListener>(new VmcListener(fd, ntohs(bound.sin_port), queue_capacity));
}

VmcListener::VmcListener(int fd, int port, std::size_t queue_capacity)
    : fd_(fd),
      port_(port),
      decoder_("vmc: udp " + std::to_string(port)),
      ring_(queue_capacity),
      draining_(queue_capacity) {
  thread_ = std::thread([this] { receive_loop(); });
}

VmcListener::~VmcListener() {
  stop_.store(true);
  thread_.join();
  ::close(fd_);
}

std::string VmcListener::name() const { return "vmc: udp " + std::to_string(port_); }

void VmcListener::receive_loop() {
  std::vector<std::uint8_t> buffer(acquire::kMaxVmcDatagramBytes);
  while (!stop_.load()) {
    const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), 0, nullptr, nullptr);
    if (n < 0) {
      const int err = errno;
      if (err == EAGAIN || err == EWOULDBLOCK || err == EINTR) continue;
      const std::lock_guard lock(mutex_);
      failure_ = name() + ": receive failed: " + errno_text(err);
      return;
    }
    const std::int64_t at = now_us();
    received_.fetch_add(1);
    const std::lock_guard lock(mutex_);
    if (count_ == ring_.size()) {
      head_ = (head_ + 1) % ring_.size();
      --count_;
      dropped_.fetch_add(1);
    }
    Slot& slot = ring_[(head_ + count_) % ring_.size()];
    slot.bytes.assign(buffer.begin(), buffer.begin() + n);  // reuses the slot's capacity
    slot.received_us = at;
    ++count_;
  }
}

Status VmcListener::poll(std::vector<body::BodyFrame>& out) {
  std::size_t n = 0;
  std::string failure;
  {
    const std::lock_guard lock(mutex_);
    for (; n < count_; ++n) {
      Slot& slot = ring_[(head_ + n) % ring_.size()];
      std::swap(slot.bytes, draining_[n].bytes);
      draining_[n].received_us = slot.received_us;
    }
    head_ = (head_ + count_) % ring_.size();
    count_ = 0;
    failure = failure_;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Status st = decoder_.on_datagram(draining_[i].bytes, draining_[i].received_us, out);
    if (!st.ok() && logged_malformed_ < kMaxLoggedMalformed) {
      ++logged_malformed_;
      log_warn(kLogModule, st.error().message + (logged_malformed_ == kMaxLoggedMalformed
                                                     ? " (further bad datagrams are only counted)"
                                                     : ""));
    }
  }
  if (!failure.empty()) return fail(failure);
  return {};
}

}  // namespace rhp::app
