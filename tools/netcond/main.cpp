// rhp-netcond — a UDP proxy that conditions the traffic of real processes:
//   rhp-netcond --listen 7001 --to 127.0.0.1:7000 --faults latency=250,jitter=100,loss=5%,dup=10%
// Clients connect to the listen port instead of the server. Runs until SIGINT
// or SIGTERM; stats lines go to stderr. Usage errors exit 2, start failures 1.
#include <charconv>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "net/udp_conditioner.h"

namespace {

constexpr const char* kUsage =
    "usage: rhp-netcond --listen [HOST:]PORT --to HOST:PORT [--faults SPEC] [--faults-down SPEC]\n"
    "                   [--seed N] [--stats-every SECONDS]\n"
    "  --listen       where clients send (HOST defaults to 0.0.0.0; PORT 0 picks one)\n"
    "  --to           the real server\n"
    "  --faults       e.g. latency=250,jitter=100,loss=5%,dup=10%,reorder=2% (both directions)\n"
    "  --faults-down  other faults for server -> client (default: those of --faults)\n"
    "  --seed         seed of the fault decisions (default 1)\n"
    "  --stats-every  print stats every SECONDS (default 5; 0: only at exit)\n";

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int usage_error(const std::string& message) {
  std::fprintf(stderr, "rhp-netcond: %s\n%s", message.c_str(), kUsage);
  return 2;
}

template <typename T>
std::optional<T> parse_number(std::string_view s) {
  T value{};
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || ec != std::errc{} || end != s.data() + s.size()) return std::nullopt;
  return value;
}

// "HOST:PORT" or, where a host is optional, "PORT".
bool parse_endpoint(std::string_view text, bool host_optional, std::string& host, std::uint16_t& port) {
  const std::size_t colon = text.rfind(':');
  std::string_view port_text = text;
  if (colon != std::string_view::npos) {
    host = std::string(text.substr(0, colon));
    port_text = text.substr(colon + 1);
    if (host.empty()) return false;
  } else if (!host_optional) {
    return false;
  }
  const auto p = parse_number<std::uint16_t>(port_text);
  if (!p) return false;
  port = *p;
  return true;
}

void print_stats(const rhp::net::UdpConditionerStats& s) {
  auto line = [](const rhp::net::UdpDirectionStats& d) {
    return "in=" + std::to_string(d.datagrams_in) + " out=" + std::to_string(d.datagrams_out) +
           " lost=" + std::to_string(d.lost) + " dup=" + std::to_string(d.duplicated) +
           " reordered=" + std::to_string(d.reordered) + " queue_dropped=" + std::to_string(d.queue_dropped);
  };
  std::fprintf(stderr, "rhp-netcond: up %s | down %s | clients=%llu refused=%llu send_errors=%llu\n",
               line(s.up).c_str(), line(s.down).c_str(), static_cast<unsigned long long>(s.clients),
               static_cast<unsigned long long>(s.clients_refused),
               static_cast<unsigned long long>(s.send_errors));
}

}  // namespace

int main(int argc, char** argv) {
  rhp::net::UdpConditionerConfig config;
  config.listen_host = "0.0.0.0";
  bool have_listen = false;
  bool have_target = false;
  std::optional<std::string> faults_down;
  std::string faults;
  int stats_every_s = 5;

  for (int i = 1; i < argc; ++i) {
    std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    std::string_view value;
    if (const std::size_t eq = arg.find('='); arg.starts_with("--") && eq != std::string_view::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
    } else if (i + 1 < argc) {
      value = argv[++i];
    } else {
      return usage_error(std::string(arg) + " needs a value");
    }
    if (arg == "--listen") {
      if (!parse_endpoint(value, true, config.listen_host, config.listen_port)) {
        return usage_error("--listen '" + std::string(value) + "' is not [HOST:]PORT");
      }
      have_listen = true;
    } else if (arg == "--to") {
      if (!parse_endpoint(value, false, config.target_host, config.target_port) || config.target_port == 0) {
        return usage_error("--to '" + std::string(value) + "' is not HOST:PORT");
      }
      have_target = true;
    } else if (arg == "--faults") {
      faults = std::string(value);
    } else if (arg == "--faults-down") {
      faults_down = std::string(value);
    } else if (arg == "--seed") {
      const auto seed = parse_number<std::uint64_t>(value);
      if (!seed) return usage_error("--seed '" + std::string(value) + "' is not a whole number");
      config.seed = *seed;
    } else if (arg == "--stats-every") {
      const auto s = parse_number<int>(value);
      if (!s || *s < 0)
        return usage_error("--stats-every '" + std::string(value) + "' is not a number of seconds");
      stats_every_s = *s;
    } else {
      return usage_error("unknown option '" + std::string(arg) + "'");
    }
  }
  if (!have_listen) return usage_error("--listen is required");
  if (!have_target) return usage_error("--to is required");

  const auto up = rhp::net::parse_fault_model(faults);
  if (!up) return usage_error("--faults: " + up.error().message);
  config.up = *up;
  config.down = *up;
  if (faults_down) {
    const auto down = rhp::net::parse_fault_model(*faults_down);
    if (!down) return usage_error("--faults-down: " + down.error().message);
    config.down = *down;
  }

  auto proxy = rhp::net::UdpConditioner::start(config);
  if (!proxy) {
    std::fprintf(stderr, "rhp-netcond: %s\n", proxy.error().message.c_str());
    return 1;
  }
  std::fprintf(stderr, "rhp-netcond: listening on %s:%u, forwarding to %s:%u\n  up   %s\n  down %s\n",
               config.listen_host.c_str(), static_cast<unsigned>((*proxy)->port()),
               config.target_host.c_str(), static_cast<unsigned>(config.target_port),
               rhp::net::to_string(config.up).c_str(), rhp::net::to_string(config.down).c_str());

  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  using Clock = std::chrono::steady_clock;
  auto next_stats = Clock::now() + std::chrono::seconds(stats_every_s);
  while (g_stop == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (stats_every_s > 0 && Clock::now() >= next_stats) {
      print_stats((*proxy)->stats());
      next_stats += std::chrono::seconds(stats_every_s);
    }
  }
  print_stats((*proxy)->stats());
  return 0;
}
