#include "net/conditioner.h"

#include <algorithm>
#include <charconv>
#include <limits>

#include "rhp/core/assert.h"

namespace rhp::net {

namespace {

constexpr std::int64_t kUsPerMs = 1000;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A whole number made only of digits, or -1 for anything else (signs, spaces,
// more digits than any bound here needs).
long long parse_digits(std::string_view s) {
  if (s.empty() || s.size() > 9) return -1;
  long long value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc{} || end != s.data() + s.size()) return -1;
  return value;
}

rhp::Expected<int> parse_delay_ms(std::string_view key, std::string_view value) {
  std::string_view digits = value;
  if (digits.size() > 2 && digits.substr(digits.size() - 2) == "ms") digits.remove_suffix(2);
  const long long ms = parse_digits(digits);
  if (ms < 0) {
    return rhp::fail("fault model: " + std::string(key) + "='" + std::string(value) +
                     "' is not a whole number of milliseconds (e.g. " + std::string(key) + "=250)");
  }
  if (ms > kMaxFaultDelayMs) {
    return rhp::fail("fault model: " + std::string(key) + "=" + std::string(value) +
                     " is over the limit of " + std::to_string(kMaxFaultDelayMs) + " ms");
  }
  return static_cast<int>(ms);
}

rhp::Expected<int> parse_per_mille(std::string_view key, std::string_view value) {
  if (value.empty() || value.back() != '%') {
    return rhp::fail("fault model: " + std::string(key) + "='" + std::string(value) +
                     "' needs a percent sign (e.g. " + std::string(key) + "=2.5%)");
  }
  std::string_view number = value.substr(0, value.size() - 1);
  std::string_view whole = number;
  std::string_view tenths;
  if (const auto dot = number.find('.'); dot != std::string_view::npos) {
    whole = number.substr(0, dot);
    tenths = number.substr(dot + 1);
  }
  const long long w = parse_digits(whole);
  const long long t = tenths.empty() ? 0 : parse_digits(tenths);
  const bool dangling_dot = number.find('.') != std::string_view::npos && tenths.empty();
  if (w < 0 || t < 0 || tenths.size() > 1 || dangling_dot) {
    return rhp::fail("fault model: " + std::string(key) + "='" + std::string(value) +
                     "' is not a percentage with at most one decimal (e.g. " + std::string(key) + "=2.5%)");
  }
  const long long per_mille = w * 10 + t;
  if (per_mille > kPerMille) {
    return rhp::fail("fault model: " + std::string(key) + "=" + std::string(value) + " is over 100%");
  }
  return static_cast<int>(per_mille);
}

std::string percent(int per_mille) {
  std::string s = std::to_string(per_mille / 10);
  if (per_mille % 10 != 0) s += "." + std::to_string(per_mille % 10);
  return s + "%";
}

}  // namespace

bool is_clean(const FaultModel& model) { return model == FaultModel{}; }

rhp::Expected<FaultModel> parse_fault_model(std::string_view text) {
  FaultModel model;
  text = trim(text);
  if (text.empty() || text == "none") return model;

  std::array<bool, 5> seen{};  // per entry of `fields` below
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view item = trim(text.substr(start, comma - start));
    start = comma + 1;
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos) {
      return rhp::fail("fault model: '" + std::string(item) + "' is not key=value (in \"" +
                       std::string(text) + "\")");
    }
    const std::string_view key = trim(item.substr(0, eq));
    const std::string_view value = trim(item.substr(eq + 1));
    struct Field {
      std::string_view key;
      std::string_view alias;
      int* value;
      bool is_rate;
    };
    const std::array<Field, 5> fields{{{"latency", "", &model.latency_ms, false},
                                       {"jitter", "", &model.jitter_ms, false},
                                       {"loss", "", &model.loss_per_mille, true},
                                       {"dup", "duplicate", &model.duplicate_per_mille, true},
                                       {"reorder", "", &model.reorder_per_mille, true}}};
    std::size_t index = 0;
    while (index < fields.size() && key != fields[index].key &&
           (fields[index].alias.empty() || key != fields[index].alias)) {
      ++index;
    }
    if (index == fields.size()) {
      return rhp::fail("fault model: unknown key '" + std::string(key) +
                       "' (the keys are latency, jitter, loss, dup and reorder)");
    }
    if (seen[index]) return rhp::fail("fault model: '" + std::string(key) + "' is given twice");
    seen[index] = true;
    rhp::Expected<int> parsed =
        fields[index].is_rate ? parse_per_mille(key, value) : parse_delay_ms(key, value);
    if (!parsed) return parsed.error();
    *fields[index].value = *parsed;
  }
  return model;
}

std::string to_string(const FaultModel& model) {
  return "latency=" + std::to_string(model.latency_ms) + ",jitter=" + std::to_string(model.jitter_ms) +
         ",loss=" + percent(model.loss_per_mille) + ",dup=" + percent(model.duplicate_per_mille) +
         ",reorder=" + percent(model.reorder_per_mille);
}

// --- FaultInjector ---------------------------------------------------------

FaultInjector::FaultInjector(const FaultModel& model, std::uint64_t seed, std::uint64_t stream)
    : model_(model), random_(seed, stream) {}

bool FaultInjector::chance(int per_mille) {
  // No draw for the certain cases, so a clean model costs nothing; the
  // sequence stays deterministic for a given model either way.
  if (per_mille <= 0) return false;
  if (per_mille >= kPerMille) return true;
  return random_.below(kPerMille) < static_cast<std::uint32_t>(per_mille);
}

std::int64_t FaultInjector::jitter_us() {
  if (model_.jitter_ms <= 0) return 0;
  const auto span = static_cast<std::uint32_t>(model_.jitter_ms * kUsPerMs + 1);
  return random_.below(span);
}

std::int64_t FaultInjector::one_way_us() { return model_.latency_ms * kUsPerMs + jitter_us(); }

Delivery FaultInjector::decide(std::int64_t now_us) {
  Delivery d;
  if (chance(model_.loss_per_mille)) return d;
  d.copies = chance(model_.duplicate_per_mille) ? 2 : 1;
  std::int64_t hold_us = 0;
  if (chance(model_.reorder_per_mille)) {
    d.reordered = true;
    const int span_ms = std::max(model_.latency_ms + model_.jitter_ms, kReorderSpanMs);
    hold_us = kMinReorderHoldUs + random_.below(static_cast<std::uint32_t>(span_ms * kUsPerMs + 1));
  }
  for (int i = 0; i < d.copies; ++i) d.at_us[static_cast<std::size_t>(i)] = now_us + hold_us + one_way_us();
  return d;
}

ReliableDelivery FaultInjector::decide_reliable(std::int64_t now_us) {
  ReliableDelivery d;
  d.at_us = now_us;
  while (d.retransmissions < kMaxRetransmissions && chance(model_.loss_per_mille)) {
    ++d.retransmissions;
    d.at_us += 2 * model_.latency_ms * kUsPerMs + jitter_us();
  }
  d.at_us += one_way_us();
  return d;
}

// --- ConditionedTransport --------------------------------------------------

ConditionedTransport::ConditionedTransport(std::unique_ptr<Transport> inner, const FaultModel& model,
                                           std::uint64_t seed, Clock clock, std::size_t queue_capacity)
    : inner_(std::move(inner)),
      injector_(model, seed),
      clock_(std::move(clock)),
      queue_capacity_(queue_capacity) {
  RHP_ASSERT(inner_ != nullptr, "ConditionedTransport needs an inner transport");
  RHP_ASSERT(static_cast<bool>(clock_), "ConditionedTransport needs a clock");
  RHP_ASSERT(queue_capacity_ > 0, "ConditionedTransport queue capacity must be > 0");
}

bool ConditionedTransport::enqueue(std::int64_t due_us, PeerId peer, Channel channel,
                                   std::span<const std::uint8_t> bytes) {
  if (queue_.size() >= queue_capacity_) return false;
  queue_.emplace(QueueKey{due_us, next_sequence_++},
                 Pending{peer, channel, std::vector<std::uint8_t>(bytes.begin(), bytes.end())});
  return true;
}

bool ConditionedTransport::send(PeerId peer, Channel channel, std::span<const std::uint8_t> bytes) {
  // Refused here rather than when due: the caller is owed the answer now.
  if (bytes.size() > kMaxMessageBytes) {
    ++refused_oversized_;
    return false;
  }
  const std::int64_t now = clock_();
  // Whatever is already due goes first, so a message sent now cannot overtake it.
  flush_due(now);

  if (is_reliable(channel)) {
    const ReliableDelivery d = injector_.decide_reliable(now);
    stats_.retransmissions += static_cast<std::uint64_t>(d.retransmissions);
    auto [it, inserted] = reliable_tail_us_.try_emplace(peer);
    if (inserted) it->second.fill(std::numeric_limits<std::int64_t>::min());
    std::int64_t& tail = it->second[static_cast<std::size_t>(channel)];
    // Head-of-line blocking: never due before the message ahead of it.
    const std::int64_t due = std::max(d.at_us, tail);
    if (due <= now) {
      tail = due;
      return inner_->send(peer, channel, bytes);
    }
    if (!enqueue(due, peer, channel, bytes)) {
      ++stats_.queue_refused;
      return false;
    }
    tail = due;
    return true;
  }

  const Delivery d = injector_.decide(now);
  if (d.copies == 0) {
    ++stats_.lost;
    return true;  // a lost datagram looks sent to its sender
  }
  if (d.copies == 2) ++stats_.duplicated;
  if (d.reordered) ++stats_.reordered;
  bool accepted = true;
  for (int i = 0; i < d.copies; ++i) {
    const std::int64_t due = d.at_us[static_cast<std::size_t>(i)];
    if (due <= now) {
      accepted = inner_->send(peer, channel, bytes) && accepted;
    } else if (!enqueue(due, peer, channel, bytes)) {
      ++stats_.queue_dropped;
    }
  }
  return accepted;
}

void ConditionedTransport::flush_due(std::int64_t now_us) {
  while (!queue_.empty() && queue_.begin()->first.first <= now_us) {
    auto node = queue_.extract(queue_.begin());
    const Pending& p = node.mapped();
    // A refusal (the peer went away meanwhile) is counted by the inner transport.
    (void)inner_->send(p.peer, p.channel, p.bytes);
  }
}

void ConditionedTransport::service(int timeout_ms) {
  const std::int64_t now = clock_();
  flush_due(now);
  int wait_ms = timeout_ms;
  if (!queue_.empty() && wait_ms > 0) {
    const std::int64_t until_due_us = queue_.begin()->first.first - now;
    const std::int64_t until_due_ms = (until_due_us + kUsPerMs - 1) / kUsPerMs;
    wait_ms = static_cast<int>(std::min<std::int64_t>(wait_ms, std::max<std::int64_t>(until_due_ms, 0)));
  }
  inner_->service(wait_ms);
}

bool ConditionedTransport::poll(TransportEvent& out) {
  if (!inner_->poll(out)) return false;
  if (out.kind == TransportEvent::Kind::disconnected) drop_queued(out.peer);
  return true;
}

void ConditionedTransport::drop_queued(PeerId peer) {
  for (auto it = queue_.begin(); it != queue_.end();) {
    if (it->second.peer == peer) {
      it = queue_.erase(it);
      ++stats_.disconnect_dropped;
    } else {
      ++it;
    }
  }
  reliable_tail_us_.erase(peer);
}

void ConditionedTransport::disconnect(PeerId peer) {
  drop_queued(peer);
  inner_->disconnect(peer);
}

LinkStats ConditionedTransport::link(PeerId peer) const { return inner_->link(peer); }

TransportCounters ConditionedTransport::counters() const {
  TransportCounters c = inner_->counters();
  c.datagrams_dropped += stats_.lost + stats_.queue_dropped;
  c.messages_refused += stats_.queue_refused + refused_oversized_;
  return c;
}

}  // namespace rhp::net
