// rhp::net — the host's admission gate: what its ENet intercept hook asks
// before ENet allocates a peer for a datagram. Rate limits handshake attempts
// per address and globally, holds handshakes in flight and the admitted
// addresses with their session keys, every table with a named capacity.
#pragma once

#include <algorithm>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "net/room_crypto.h"
#include "rhp/core/assert.h"

namespace rhp::net {

// An IPv4 address and port as ENet stores them (host in network byte order).
struct Address {
  std::uint32_t host = 0;
  std::uint16_t port = 0;
  friend auto operator<=>(const Address&, const Address&) = default;
};
// "a.b.c.d:port", for log lines.
std::string to_string(Address address);

struct AdmissionLimits {
  // Handshake attempts per address: a burst, then a steady rate.
  std::int64_t knock_burst = 4;
  std::int64_t knocks_per_second = 2;
  // Handshake attempts from all addresses together: each costs two X25519
  // operations, so a flood from many addresses must not burn the host's CPU.
  std::int64_t global_knocks_per_second = 200;
  std::size_t rate_table_capacity = 1024;  // addresses whose bucket is remembered
  std::size_t pending_capacity = 256;
  std::int64_t pending_ttl_ms = 5000;
  // More than the 64 seats, so reconnects and handshakes that never became
  // an ENet connection do not push out a seated peer.
  std::size_t admitted_capacity = 256;
};

// What the gate refused or dropped, for TransportCounters and logs.
struct AdmissionCounters {
  std::uint64_t knocks_allowed = 0;
  std::uint64_t knocks_rate_limited = 0;      // the address's bucket was empty
  std::uint64_t knocks_globally_limited = 0;  // the global bucket was empty
  std::uint64_t pending_evicted = 0;          // pushed out by a newer knock when full
  std::uint64_t pending_expired = 0;
  std::uint64_t admitted_evicted = 0;  // pushed out, least recently active, when full
};

// A table keyed by address, sorted, with a fixed capacity: lookups are a
// binary search and nothing allocates after construction.
template <typename Value>
class AddressTable {
 public:
  struct Entry {
    Address address;
    Value value;
  };

  explicit AddressTable(std::size_t capacity) : capacity_(capacity) {
    RHP_ASSERT(capacity > 0, "AddressTable needs a capacity");
    entries_.reserve(capacity);
  }

  Value* find(Address a) {
    auto it = lower(a);
    return it != entries_.end() && it->address == a ? &it->value : nullptr;
  }
  const Value* find(Address a) const { return const_cast<AddressTable*>(this)->find(a); }
  // Inserts or replaces. The table must not be full unless `a` is in it
  // (callers evict first: which entry to evict is their policy).
  Value& put(Address a, Value v) {
    auto it = lower(a);
    if (it != entries_.end() && it->address == a) {
      it->value = std::move(v);
      return it->value;
    }
    RHP_ASSERT(entries_.size() < capacity_, "AddressTable::put into a full table");
    return entries_.insert(it, Entry{a, std::move(v)})->value;
  }
  bool erase(Address a) {
    auto it = lower(a);
    if (it == entries_.end() || it->address != a) return false;
    entries_.erase(it);
    return true;
  }
  // The entry with the smallest key(value), or null when empty.
  template <typename Key>
  const Entry* min_by(Key key) const {
    auto it = std::min_element(entries_.begin(), entries_.end(),
                               [&](const Entry& x, const Entry& y) { return key(x.value) < key(y.value); });
    return it == entries_.end() ? nullptr : &*it;
  }
  template <typename Pred>
  std::size_t erase_if(Pred pred) {
    return std::erase_if(entries_, [&](const Entry& e) { return pred(e.value); });
  }

  bool full() const { return entries_.size() >= capacity_; }
  std::size_t size() const { return entries_.size(); }
  std::size_t capacity() const { return capacity_; }

 private:
  typename std::vector<Entry>::iterator lower(Address a) {
    return std::lower_bound(entries_.begin(), entries_.end(), a,
                            [](const Entry& e, Address k) { return e.address < k; });
  }

  std::vector<Entry> entries_;
  std::size_t capacity_;
};

// A token bucket in thousandths of a token, so refills are exact integers.
struct TokenBucket {
  std::int64_t milli_tokens = 0;
  std::int64_t updated_ms = 0;
  static TokenBucket full(std::int64_t burst, std::int64_t now_ms) { return {burst * 1000, now_ms}; }
  // Adds what `per_second` gave since the last refill, up to `burst` tokens.
  // A clock that goes back adds nothing.
  void refill(std::int64_t now_ms, std::int64_t burst, std::int64_t per_second);
  bool has_token() const { return milli_tokens >= 1000; }
  void take() { milli_tokens -= 1000; }
};

class AdmissionGate {
 public:
  explicit AdmissionGate(AdmissionLimits limits = {});

  // Whether a knock from `from` may be answered now (and counts it). Refused
  // when the address's bucket is empty or, failing that, the global one.
  bool allow_knock(Address from, std::int64_t now_ms);

  // Holds a handshake in flight, replacing one from the same address. When
  // the table is full the oldest entry is evicted (expired ones first).
  void put_pending(Address from, const PendingHandshake& pending, std::int64_t now_ms);
  // The handshake in flight from `from`, or null when there is none or it is
  // older than pending_ttl_ms (it is then dropped). Valid until the next call
  // that changes the gate.
  PendingHandshake* pending(Address from, std::int64_t now_ms);

  // `from` finished its handshake: its pending entry goes, its keys are kept
  // (replacing earlier keys of the same address, as on a reconnect). When the
  // table is full the least recently active address is evicted.
  void admit(Address from, const SessionKeys& keys, std::int64_t now_ms);
  bool admitted(Address from) const;
  // Marks an admitted address active (the hook calls it for each datagram it
  // lets through to ENet), so eviction takes idle entries. False when not admitted.
  bool note_traffic(Address from, std::int64_t now_ms);
  // The session keys of an admitted address, or null. Valid until the next
  // call that changes the gate.
  const SessionKeys* keys(Address from) const;
  // The peer at `from` disconnected: its pending and admitted entries go. Its
  // rate bucket stays, so reconnecting in a loop is still limited.
  void forget(Address from);

  std::size_t pending_count() const { return pending_.size(); }
  std::size_t admitted_count() const { return admitted_.size(); }
  const AdmissionCounters& counters() const { return counters_; }
  const AdmissionLimits& limits() const { return limits_; }

 private:
  struct Pending {
    PendingHandshake handshake;
    std::int64_t created_ms = 0;
  };
  struct Admitted {
    SessionKeys keys;
    std::int64_t active_ms = 0;
  };

  AdmissionLimits limits_;
  AddressTable<TokenBucket> buckets_;
  TokenBucket global_;
  AddressTable<Pending> pending_;
  AddressTable<Admitted> admitted_;
  AdmissionCounters counters_;
};

}  // namespace rhp::net
