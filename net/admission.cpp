#include "net/admission.h"

#include <cstring>

namespace rhp::net {

std::string to_string(Address address) {
  // ENet keeps the host in network byte order: its bytes in memory are the
  // dotted quad, first to last.
  std::uint8_t octets[4];
  std::memcpy(octets, &address.host, sizeof octets);
  return std::to_string(octets[0]) + "." + std::to_string(octets[1]) + "." + std::to_string(octets[2]) + "." +
         std::to_string(octets[3]) + ":" + std::to_string(address.port);
}

void TokenBucket::refill(std::int64_t now_ms, std::int64_t burst, std::int64_t per_second) {
  const std::int64_t cap = burst * 1000;
  if (now_ms > updated_ms && per_second > 0) {
    const std::int64_t elapsed = now_ms - updated_ms;
    // Past the time a refill from empty takes, the bucket is full; checking
    // first keeps elapsed * per_second from overflowing after a long idle.
    const std::int64_t to_full = cap / per_second + 1;
    milli_tokens = elapsed >= to_full ? cap : std::min(cap, milli_tokens + elapsed * per_second);
  }
  if (now_ms > updated_ms) updated_ms = now_ms;
}

AdmissionGate::AdmissionGate(AdmissionLimits limits)
    : limits_(limits),
      buckets_(limits.rate_table_capacity),
      global_(TokenBucket::full(limits.global_knocks_per_second, 0)),
      pending_(limits.pending_capacity),
      admitted_(limits.admitted_capacity) {
  RHP_ASSERT(limits.knock_burst > 0 && limits.knocks_per_second >= 0 && limits.global_knocks_per_second > 0,
             "AdmissionLimits: the burst and the global rate must be positive");
}

bool AdmissionGate::allow_knock(Address from, std::int64_t now_ms) {
  // Neither bucket is charged unless both have a token: a refused knock must
  // not spend the other bucket's allowance.
  TokenBucket* known = buckets_.find(from);
  TokenBucket bucket = known ? *known : TokenBucket::full(limits_.knock_burst, now_ms);
  bucket.refill(now_ms, limits_.knock_burst, limits_.knocks_per_second);
  if (!bucket.has_token()) {
    if (known) *known = bucket;  // an unknown address starts full and never gets here
    ++counters_.knocks_rate_limited;
    return false;
  }
  global_.refill(now_ms, limits_.global_knocks_per_second, limits_.global_knocks_per_second);
  if (!global_.has_token()) {
    if (known) *known = bucket;
    ++counters_.knocks_globally_limited;
    return false;
  }
  global_.take();
  bucket.take();
  if (known) {
    *known = bucket;
  } else {
    // New addresses get here at most global_knocks_per_second times a second,
    // so the linear search for the stalest bucket stays cheap under a flood.
    if (buckets_.full()) {
      const auto* stalest = buckets_.min_by([](const TokenBucket& b) { return b.updated_ms; });
      buckets_.erase(stalest->address);
    }
    buckets_.put(from, bucket);
  }
  ++counters_.knocks_allowed;
  return true;
}

void AdmissionGate::put_pending(Address from, const PendingHandshake& pending, std::int64_t now_ms) {
  if (!pending_.find(from) && pending_.full()) {
    const std::size_t expired =
        pending_.erase_if([&](const Pending& p) { return now_ms - p.created_ms > limits_.pending_ttl_ms; });
    counters_.pending_expired += expired;
    if (pending_.full()) {
      const auto* oldest = pending_.min_by([](const Pending& p) { return p.created_ms; });
      pending_.erase(oldest->address);
      ++counters_.pending_evicted;
    }
  }
  pending_.put(from, Pending{pending, now_ms});
}

PendingHandshake* AdmissionGate::pending(Address from, std::int64_t now_ms) {
  Pending* p = pending_.find(from);
  if (!p) return nullptr;
  if (now_ms - p->created_ms > limits_.pending_ttl_ms) {
    pending_.erase(from);
    ++counters_.pending_expired;
    return nullptr;
  }
  return &p->handshake;
}

void AdmissionGate::admit(Address from, const SessionKeys& keys, std::int64_t now_ms) {
  pending_.erase(from);
  if (!admitted_.find(from) && admitted_.full()) {
    const auto* idlest = admitted_.min_by([](const Admitted& a) { return a.active_ms; });
    admitted_.erase(idlest->address);
    ++counters_.admitted_evicted;
  }
  admitted_.put(from, Admitted{keys, now_ms});
}

bool AdmissionGate::admitted(Address from) const { return admitted_.find(from) != nullptr; }

bool AdmissionGate::note_traffic(Address from, std::int64_t now_ms) {
  Admitted* a = admitted_.find(from);
  if (!a) return false;
  a->active_ms = std::max(a->active_ms, now_ms);
  return true;
}

const SessionKeys* AdmissionGate::keys(Address from) const {
  const Admitted* a = admitted_.find(from);
  return a ? &a->keys : nullptr;
}

void AdmissionGate::forget(Address from) {
  pending_.erase(from);
  admitted_.erase(from);
}

}  // namespace rhp::net
