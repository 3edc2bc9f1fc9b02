#include "net/udp_conditioner.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rhp/core/log.h"

namespace rhp::net {

namespace {

constexpr std::size_t kMaxDatagramBytes = 65536;
// Datagrams read from one socket per wake-up, so one busy client cannot starve the others.
constexpr int kReadBurst = 64;
// The loop wakes at least this often even when idle, to expire clients.
constexpr int kIdleWakeMs = 100;
constexpr std::uint64_t kDownStream = 0x9e3779b97f4a7c15ULL;
constexpr std::uint64_t kUpStream = 0xda3e39cb94b95bdbULL;

std::string errno_text() { return std::strerror(errno); }

std::string address_text(const sockaddr_in& a) {
  std::array<char, INET_ADDRSTRLEN> text{};
  inet_ntop(AF_INET, &a.sin_addr, text.data(), text.size());
  return std::string(text.data()) + ":" + std::to_string(ntohs(a.sin_port));
}

std::uint64_t address_key(const sockaddr_in& a) {
  return (std::uint64_t{ntohl(a.sin_addr.s_addr)} << 16) | ntohs(a.sin_port);
}

bool set_non_blocking(int fd) {
  const int flags = fcntl(fd, F_GETFL, 0);
  return flags >= 0 && fcntl(fd, F_SETFL, flags | O_NONBLOCK) == 0 && fcntl(fd, F_SETFD, FD_CLOEXEC) == 0;
}

// A non-blocking IPv4 UDP socket, or -1 with errno set.
int open_udp_socket() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return -1;
  if (!set_non_blocking(fd)) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    return -1;
  }
  return fd;
}

rhp::Expected<sockaddr_in> resolve_ipv4(const std::string& host, std::uint16_t port, const char* what) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) == 1) return a;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || found == nullptr) {
    return rhp::fail(std::string("UdpConditioner: cannot resolve the ") + what + " host '" + host +
                     "': " + gai_strerror(rc));
  }
  a.sin_addr = reinterpret_cast<const sockaddr_in*>(found->ai_addr)->sin_addr;
  freeaddrinfo(found);
  return a;
}

// A count written by the proxy thread and read by stats() from any thread.
using Count = std::atomic<std::uint64_t>;

struct DirectionCounts {
  Count in{0}, out{0}, lost{0}, duplicated{0}, reordered{0}, queue_dropped{0};

  UdpDirectionStats load() const {
    return {in.load(), out.load(), lost.load(), duplicated.load(), reordered.load(), queue_dropped.load()};
  }
};

void bump(Count& c) { c.fetch_add(1, std::memory_order_relaxed); }

}  // namespace

struct UdpConditioner::Impl {
  struct Client {
    sockaddr_in address{};
    int upstream_fd = -1;  // connected to the target, so it hears only the target
    std::int64_t last_heard_us = 0;
  };
  enum class Direction : std::uint8_t { up, down };
  struct Queued {
    Direction direction = Direction::up;
    std::uint64_t client = 0;
    std::vector<std::uint8_t> bytes;
  };

  UdpConditionerConfig config;
  sockaddr_in target{};
  int listen_fd = -1;
  std::array<int, 2> wake_pipe{-1, -1};

  FaultInjector up_faults;
  FaultInjector down_faults;
  std::mutex faults_mutex;
  bool faults_changed = false;  // under faults_mutex, with the two below
  FaultModel next_up;
  FaultModel next_down;

  std::atomic<bool> stopping{false};
  DirectionCounts up_counts;
  DirectionCounts down_counts;
  Count clients_now{0}, clients_refused{0}, send_errors{0};

  // Only the proxy thread touches these.
  std::unordered_map<std::uint64_t, Client> clients;
  // Due time then arrival order, so equal times keep order.
  std::map<std::pair<std::int64_t, std::uint64_t>, Queued> queue;
  std::uint64_t next_sequence = 0;
  std::int64_t next_expiry_check_us = 0;
  std::vector<std::uint8_t> buffer = std::vector<std::uint8_t>(kMaxDatagramBytes);

  explicit Impl(const UdpConditionerConfig& c)
      : config(c), up_faults(c.up, c.seed, kUpStream), down_faults(c.down, c.seed, kDownStream) {}

  ~Impl() {
    for (auto& [key, client] : clients) ::close(client.upstream_fd);
    if (listen_fd >= 0) ::close(listen_fd);
    for (int fd : wake_pipe) {
      if (fd >= 0) ::close(fd);
    }
  }

  DirectionCounts& counts(Direction d) { return d == Direction::up ? up_counts : down_counts; }

  void run() {
    std::vector<pollfd> fds;
    std::vector<std::uint64_t> fd_clients;  // the client of fds[i + 2]
    while (!stopping.load()) {
      std::int64_t now = steady_clock_us();
      take_new_faults();
      flush_due(now);
      expire_idle(now, false);

      int timeout_ms = kIdleWakeMs;
      if (!queue.empty()) {
        const std::int64_t until_due_us = queue.begin()->first.first - now;
        timeout_ms = static_cast<int>(std::clamp<std::int64_t>((until_due_us + 999) / 1000, 0, kIdleWakeMs));
      }
      fds.clear();
      fd_clients.clear();
      fds.push_back({wake_pipe[0], POLLIN, 0});
      fds.push_back({listen_fd, POLLIN, 0});
      for (const auto& [key, client] : clients) {
        fds.push_back({client.upstream_fd, POLLIN, 0});
        fd_clients.push_back(key);
      }
      if (::poll(fds.data(), fds.size(), timeout_ms) < 0 && errno != EINTR) {
        log_error("net", "UdpConditioner: poll failed: " + errno_text());
        return;
      }
      now = steady_clock_us();
      if (fds[0].revents & POLLIN) {
        std::array<char, 64> drain{};
        while (::read(wake_pipe[0], drain.data(), drain.size()) > 0) {
        }
      }
      if (fds[1].revents & POLLIN) read_from_clients(now);
      for (std::size_t i = 2; i < fds.size(); ++i) {
        if (fds[i].revents & (POLLIN | POLLERR)) read_from_target(fd_clients[i - 2], now);
      }
    }
  }

  void take_new_faults() {
    std::lock_guard lock(faults_mutex);
    if (!faults_changed) return;
    up_faults.set_model(next_up);
    down_faults.set_model(next_down);
    faults_changed = false;
  }

  void read_from_clients(std::int64_t now) {
    for (int i = 0; i < kReadBurst; ++i) {
      sockaddr_in from{};
      socklen_t from_size = sizeof(from);
      const ssize_t n = ::recvfrom(listen_fd, buffer.data(), buffer.size(), 0,
                                   reinterpret_cast<sockaddr*>(&from), &from_size);
      if (n < 0) return;  // EAGAIN: drained (other errors are a client's ICMP, also nothing to read)
      bump(up_counts.in);
      const std::uint64_t key = address_key(from);
      auto it = clients.find(key);
      if (it == clients.end()) {
        it = add_client(key, from, now);
        if (it == clients.end()) continue;
      }
      it->second.last_heard_us = now;
      condition(Direction::up, key, static_cast<std::size_t>(n), now);
    }
  }

  void read_from_target(std::uint64_t key, std::int64_t now) {
    auto it = clients.find(key);
    if (it == clients.end()) return;
    for (int i = 0; i < kReadBurst; ++i) {
      const ssize_t n = ::recv(it->second.upstream_fd, buffer.data(), buffer.size(), 0);
      if (n < 0) {
        // ECONNREFUSED: the target's port is closed (an ICMP reply); keep the
        // client, the target may come back.
        if (errno == EAGAIN || errno == EWOULDBLOCK) return;
        if (errno == ECONNREFUSED) continue;
        return;
      }
      bump(down_counts.in);
      condition(Direction::down, key, static_cast<std::size_t>(n), now);
    }
  }

  std::unordered_map<std::uint64_t, Client>::iterator add_client(std::uint64_t key, const sockaddr_in& from,
                                                                 std::int64_t now) {
    if (clients.size() >= config.max_clients) expire_idle(now, true);
    if (clients.size() >= config.max_clients) {
      bump(clients_refused);
      return clients.end();
    }
    const int fd = open_udp_socket();
    if (fd < 0 || ::connect(fd, reinterpret_cast<const sockaddr*>(&target), sizeof(target)) != 0) {
      log_warn("net", "UdpConditioner: cannot open an upstream socket for " + address_text(from) + ": " +
                          errno_text());
      if (fd >= 0) ::close(fd);
      bump(clients_refused);
      return clients.end();
    }
    clients_now.store(clients.size() + 1);
    return clients.emplace(key, Client{from, fd, now}).first;
  }

  void expire_idle(std::int64_t now, bool force) {
    if (!force && now < next_expiry_check_us) return;
    const std::int64_t idle_us = std::int64_t{config.client_idle_timeout_ms} * 1000;
    // Once a second is plenty for a timeout of a minute, and short timeouts still work.
    next_expiry_check_us = now + std::clamp<std::int64_t>(idle_us, 1000, 1'000'000);
    for (auto it = clients.begin(); it != clients.end();) {
      if (now - it->second.last_heard_us >= idle_us) {
        ::close(it->second.upstream_fd);
        it = clients.erase(it);
      } else {
        ++it;
      }
    }
    clients_now.store(clients.size());
  }

  // Queues the datagram in `buffer` (n bytes) as the fault model decides.
  void condition(Direction direction, std::uint64_t client, std::size_t n, std::int64_t now) {
    DirectionCounts& c = counts(direction);
    const Delivery d = (direction == Direction::up ? up_faults : down_faults).decide(now);
    if (d.copies == 0) {
      bump(c.lost);
      return;
    }
    if (d.copies == 2) bump(c.duplicated);
    if (d.reordered) bump(c.reordered);
    for (int i = 0; i < d.copies; ++i) {
      if (queue.size() >= config.queue_capacity) {
        bump(c.queue_dropped);
        continue;
      }
      queue.emplace(std::pair{d.at_us[static_cast<std::size_t>(i)], next_sequence++},
                    Queued{direction, client, std::vector<std::uint8_t>(buffer.begin(), buffer.begin() + n)});
    }
    // A datagram due now goes out before the loop sleeps.
    flush_due(now);
  }

  void flush_due(std::int64_t now) {
    while (!queue.empty() && queue.begin()->first.first <= now) {
      auto node = queue.extract(queue.begin());
      const Queued& q = node.mapped();
      DirectionCounts& c = counts(q.direction);
      const auto it = clients.find(q.client);
      if (it == clients.end()) {
        bump(c.queue_dropped);  // the client expired while this waited
        continue;
      }
      ssize_t sent = 0;
      if (q.direction == Direction::up) {
        sent = ::send(it->second.upstream_fd, q.bytes.data(), q.bytes.size(), 0);
      } else {
        sent = ::sendto(listen_fd, q.bytes.data(), q.bytes.size(), 0,
                        reinterpret_cast<const sockaddr*>(&it->second.address), sizeof(it->second.address));
      }
      if (sent < 0) {
        bump(send_errors);
      } else {
        bump(c.out);
      }
    }
  }
};

rhp::Expected<std::unique_ptr<UdpConditioner>> UdpConditioner::start(const UdpConditionerConfig& config) {
  if (config.target_host.empty()) return rhp::fail("UdpConditioner: no target host given");
  if (config.target_port == 0) return rhp::fail("UdpConditioner: the target port must not be 0");
  if (config.listen_host.empty()) return rhp::fail("UdpConditioner: no listen host given");
  if (config.max_clients == 0) return rhp::fail("UdpConditioner: max_clients must be at least 1");
  if (config.queue_capacity == 0) return rhp::fail("UdpConditioner: queue_capacity must be at least 1");

  auto impl = std::make_unique<Impl>(config);
  rhp::Expected<sockaddr_in> target = resolve_ipv4(config.target_host, config.target_port, "target");
  if (!target) return target.error();
  impl->target = *target;
  rhp::Expected<sockaddr_in> listen_at = resolve_ipv4(config.listen_host, config.listen_port, "listen");
  if (!listen_at) return listen_at.error();

  const std::string where = config.listen_host + ":" + std::to_string(config.listen_port);
  impl->listen_fd = open_udp_socket();
  if (impl->listen_fd < 0) return rhp::fail("UdpConditioner: cannot open a UDP socket: " + errno_text());
  if (::bind(impl->listen_fd, reinterpret_cast<const sockaddr*>(&*listen_at), sizeof(sockaddr_in)) != 0) {
    return rhp::fail("UdpConditioner: cannot bind the listen socket to " + where + ": " + errno_text());
  }
  sockaddr_in bound{};
  socklen_t bound_size = sizeof(bound);
  if (::getsockname(impl->listen_fd, reinterpret_cast<sockaddr*>(&bound), &bound_size) != 0) {
    return rhp::fail("UdpConditioner: cannot read the port bound at " + where + ": " + errno_text());
  }
  if (::pipe(impl->wake_pipe.data()) != 0 || !set_non_blocking(impl->wake_pipe[0]) ||
      !set_non_blocking(impl->wake_pipe[1])) {
    return rhp::fail("UdpConditioner: cannot make the wake-up pipe: " + errno_text());
  }

  std::unique_ptr<UdpConditioner> proxy(new UdpConditioner(std::move(impl)));
  proxy->port_ = ntohs(bound.sin_port);
  Impl* running = proxy->impl_.get();
  proxy->thread_ = std::thread([running] { running->run(); });
  return proxy;
}

UdpConditioner::UdpConditioner(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

UdpConditioner::~UdpConditioner() {
  impl_->stopping.store(true);
  const char byte = 1;
  (void)!::write(impl_->wake_pipe[1], &byte, 1);
  if (thread_.joinable()) thread_.join();
}

UdpConditionerStats UdpConditioner::stats() const {
  UdpConditionerStats s;
  s.up = impl_->up_counts.load();
  s.down = impl_->down_counts.load();
  s.clients = impl_->clients_now.load();
  s.clients_refused = impl_->clients_refused.load();
  s.send_errors = impl_->send_errors.load();
  return s;
}

void UdpConditioner::set_faults(const FaultModel& up, const FaultModel& down) {
  {
    std::lock_guard lock(impl_->faults_mutex);
    impl_->next_up = up;
    impl_->next_down = down;
    impl_->faults_changed = true;
  }
  const char byte = 1;
  (void)!::write(impl_->wake_pipe[1], &byte, 1);
}

}  // namespace rhp::net
