#include "net/admission.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

namespace {

using rhp::net::Address;
using rhp::net::AdmissionGate;
using rhp::net::AdmissionLimits;
using rhp::net::PendingHandshake;
using rhp::net::SessionKeys;

Address addr(std::uint32_t n, std::uint16_t port = 7777) { return Address{n, port}; }

PendingHandshake pending_tagged(std::uint8_t tag) {
  PendingHandshake p;
  p.client_nonce.fill(tag);
  return p;
}

SessionKeys keys_tagged(std::uint8_t tag) {
  SessionKeys k;
  k.rx.fill(tag);
  k.tx.fill(static_cast<std::uint8_t>(tag + 1));
  return k;
}

TEST(Address, PrintsAsDottedQuadInNetworkOrder) {
  // 10.0.0.42 as ENet stores it: the bytes in memory are 10, 0, 0, 42.
  const std::uint8_t octets[4] = {10, 0, 0, 42};
  Address a;
  std::memcpy(&a.host, octets, 4);
  a.port = 7777;
  EXPECT_EQ(rhp::net::to_string(a), "10.0.0.42:7777");
}

TEST(Address, OrdersByHostThenPort) {
  EXPECT_LT(addr(1, 9), addr(2, 1));
  EXPECT_LT(addr(1, 1), addr(1, 2));
  EXPECT_EQ(addr(3, 4), addr(3, 4));
}

TEST(AdmissionGate, BurstThenRefused) {
  AdmissionGate gate;  // burst 4, 2 per second
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(gate.allow_knock(addr(1), 1000)) << i;
  EXPECT_FALSE(gate.allow_knock(addr(1), 1000));
  EXPECT_EQ(gate.counters().knocks_allowed, 4u);
  EXPECT_EQ(gate.counters().knocks_rate_limited, 1u);
  // Another address has its own bucket.
  EXPECT_TRUE(gate.allow_knock(addr(2), 1000));
}

TEST(AdmissionGate, BucketRefillsWithTime) {
  AdmissionGate gate;
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(gate.allow_knock(addr(1), 0));
  EXPECT_FALSE(gate.allow_knock(addr(1), 499));  // 0.998 of a token
  EXPECT_TRUE(gate.allow_knock(addr(1), 500));   // one token at 2 per second
  EXPECT_FALSE(gate.allow_knock(addr(1), 500));
  EXPECT_TRUE(gate.allow_knock(addr(1), 1000));
  // A long idle refills to the burst, not beyond.
  const std::int64_t later = 1'000'000'000;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(gate.allow_knock(addr(1), later)) << i;
  EXPECT_FALSE(gate.allow_knock(addr(1), later));
}

TEST(AdmissionGate, ClockGoingBackAddsNothing) {
  AdmissionGate gate;
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(gate.allow_knock(addr(1), 10'000));
  EXPECT_FALSE(gate.allow_knock(addr(1), 0));
  EXPECT_FALSE(gate.allow_knock(addr(1), 10'400));
  EXPECT_TRUE(gate.allow_knock(addr(1), 10'500));
}

TEST(AdmissionGate, GlobalCapHoldsAcrossAddresses) {
  AdmissionGate gate;  // 200 per second over all addresses
  int allowed = 0;
  for (std::uint32_t a = 0; a < 1000; ++a) allowed += gate.allow_knock(addr(a), 5000) ? 1 : 0;
  EXPECT_EQ(allowed, 200);
  EXPECT_EQ(gate.counters().knocks_globally_limited, 800u);
  // 5 ms later the global bucket has one token again.
  EXPECT_TRUE(gate.allow_knock(addr(5000), 5005));
  EXPECT_FALSE(gate.allow_knock(addr(5001), 5005));
}

TEST(AdmissionGate, RefusedKnockSpendsNoGlobalToken) {
  AdmissionLimits limits;
  limits.global_knocks_per_second = 5;
  AdmissionGate gate(limits);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(gate.allow_knock(addr(1), 0));
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(gate.allow_knock(addr(1), 0));
  EXPECT_TRUE(gate.allow_knock(addr(2), 0));  // the fifth global token is still there
  EXPECT_FALSE(gate.allow_knock(addr(3), 0));
}

TEST(AdmissionGate, RateTableIsBounded) {
  AdmissionLimits limits;
  limits.rate_table_capacity = 3;
  limits.global_knocks_per_second = 1000;
  AdmissionGate gate(limits);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(gate.allow_knock(addr(1), 0));
  ASSERT_FALSE(gate.allow_knock(addr(1), 0));
  // Three newer addresses push out address 1's bucket (the stalest)...
  for (std::uint32_t a = 2; a <= 4; ++a) ASSERT_TRUE(gate.allow_knock(addr(a), 1 + a));
  // ...which then starts again full: forgetting costs an attacker nothing the
  // global cap does not already bound.
  EXPECT_TRUE(gate.allow_knock(addr(1), 10));
}

TEST(AdmissionGate, PendingIsKeptUntilItExpires) {
  AdmissionGate gate;
  gate.put_pending(addr(1), pending_tagged(9), 1000);
  ASSERT_NE(gate.pending(addr(1), 1000), nullptr);
  EXPECT_EQ(gate.pending(addr(1), 6000)->client_nonce[0], 9);  // exactly 5 s: still there
  EXPECT_EQ(gate.pending(addr(2), 1000), nullptr);
  EXPECT_EQ(gate.pending(addr(1), 6001), nullptr);
  EXPECT_EQ(gate.pending_count(), 0u);
  EXPECT_EQ(gate.counters().pending_expired, 1u);
}

TEST(AdmissionGate, PendingFromTheSameAddressIsReplaced) {
  AdmissionGate gate;
  gate.put_pending(addr(1), pending_tagged(1), 0);
  gate.put_pending(addr(1), pending_tagged(2), 10);
  EXPECT_EQ(gate.pending_count(), 1u);
  EXPECT_EQ(gate.pending(addr(1), 10)->client_nonce[0], 2);
}

TEST(AdmissionGate, FullPendingTableEvictsTheOldest) {
  AdmissionLimits limits;
  limits.pending_capacity = 3;
  AdmissionGate gate(limits);
  gate.put_pending(addr(5), pending_tagged(5), 100);
  gate.put_pending(addr(1), pending_tagged(1), 200);
  gate.put_pending(addr(9), pending_tagged(9), 300);
  gate.put_pending(addr(4), pending_tagged(4), 400);
  EXPECT_EQ(gate.pending_count(), 3u);
  EXPECT_EQ(gate.pending(addr(5), 400), nullptr);
  EXPECT_NE(gate.pending(addr(1), 400), nullptr);
  EXPECT_NE(gate.pending(addr(9), 400), nullptr);
  EXPECT_EQ(gate.pending(addr(4), 400)->client_nonce[0], 4);
  EXPECT_EQ(gate.counters().pending_evicted, 1u);
}

TEST(AdmissionGate, FullPendingTableDropsExpiredFirst) {
  AdmissionLimits limits;
  limits.pending_capacity = 2;
  AdmissionGate gate(limits);
  gate.put_pending(addr(1), pending_tagged(1), 0);
  gate.put_pending(addr(2), pending_tagged(2), 0);
  gate.put_pending(addr(3), pending_tagged(3), 10'000);
  EXPECT_EQ(gate.pending_count(), 1u);
  EXPECT_EQ(gate.counters().pending_expired, 2u);
  EXPECT_EQ(gate.counters().pending_evicted, 0u);
}

TEST(AdmissionGate, AdmitMovesFromPendingToAdmitted) {
  AdmissionGate gate;
  gate.put_pending(addr(1), pending_tagged(1), 0);
  EXPECT_FALSE(gate.admitted(addr(1)));
  gate.admit(addr(1), keys_tagged(7), 10);
  EXPECT_TRUE(gate.admitted(addr(1)));
  EXPECT_EQ(gate.pending(addr(1), 10), nullptr);
  ASSERT_NE(gate.keys(addr(1)), nullptr);
  EXPECT_EQ(gate.keys(addr(1))->rx[0], 7);
  EXPECT_EQ(gate.keys(addr(1))->tx[0], 8);
  EXPECT_EQ(gate.keys(addr(1, 7778)), nullptr);  // another port is another peer
}

TEST(AdmissionGate, ReadmitReplacesKeys) {
  AdmissionGate gate;
  gate.admit(addr(1), keys_tagged(1), 0);
  gate.admit(addr(1), keys_tagged(3), 10);
  EXPECT_EQ(gate.admitted_count(), 1u);
  EXPECT_EQ(gate.keys(addr(1))->rx[0], 3);
}

TEST(AdmissionGate, ForgetDropsAdmittedAndPending) {
  AdmissionGate gate;
  gate.admit(addr(1), keys_tagged(1), 0);
  gate.put_pending(addr(2), pending_tagged(2), 0);
  gate.forget(addr(1));
  gate.forget(addr(2));
  gate.forget(addr(3));  // unknown: nothing happens
  EXPECT_FALSE(gate.admitted(addr(1)));
  EXPECT_EQ(gate.keys(addr(1)), nullptr);
  EXPECT_EQ(gate.pending(addr(2), 0), nullptr);
  EXPECT_EQ(gate.admitted_count(), 0u);
}

TEST(AdmissionGate, AdmittedTableIsBoundedAndEvictsTheIdlest) {
  AdmissionLimits limits;
  limits.admitted_capacity = 3;
  AdmissionGate gate(limits);
  gate.admit(addr(1), keys_tagged(1), 0);  // a seated peer with traffic
  gate.admit(addr(2), keys_tagged(2), 10);
  gate.admit(addr(3), keys_tagged(3), 20);
  EXPECT_TRUE(gate.note_traffic(addr(1), 30));
  EXPECT_FALSE(gate.note_traffic(addr(9), 30));
  gate.admit(addr(4), keys_tagged(4), 40);
  EXPECT_EQ(gate.admitted_count(), 3u);
  EXPECT_TRUE(gate.admitted(addr(1)));
  EXPECT_FALSE(gate.admitted(addr(2)));  // admitted at 10, silent since
  EXPECT_TRUE(gate.admitted(addr(3)));
  EXPECT_TRUE(gate.admitted(addr(4)));
  EXPECT_EQ(gate.counters().admitted_evicted, 1u);
}

TEST(AdmissionGate, DefaultCapacitiesAreNamed) {
  AdmissionGate gate;
  EXPECT_EQ(gate.limits().pending_capacity, 256u);
  EXPECT_EQ(gate.limits().admitted_capacity, 256u);
  for (std::uint32_t a = 0; a < 300; ++a) gate.admit(addr(a), keys_tagged(1), a);
  EXPECT_EQ(gate.admitted_count(), 256u);
  EXPECT_FALSE(gate.admitted(addr(43)));
  EXPECT_TRUE(gate.admitted(addr(44)));
}

}  // namespace
