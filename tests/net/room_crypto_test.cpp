#include "net/room_crypto.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace {

using rhp::net::ClientHandshake;
using rhp::net::HandshakeKind;
using rhp::net::PendingHandshake;
using rhp::net::RoomKey;
using rhp::net::SealedChannel;
using rhp::net::SessionKeys;
using ::testing::HasSubstr;
using Bytes = std::vector<std::uint8_t>;

// Argon2id is slow on purpose: derive each test key once per process (a map,
// so references stay valid as keys are added).
const RoomKey& key_of(const std::string& code) {
  static std::map<std::string, RoomKey> cache;
  auto it = cache.find(code);
  if (it != cache.end()) return it->second;
  auto key = rhp::net::derive_room_key(code);
  EXPECT_TRUE(key.ok()) << key.error().message;
  return cache.emplace(code, key.ok() ? *key : RoomKey{}).first->second;
}
const RoomKey& room_a() { return key_of("TIGER-4821"); }
const RoomKey& room_b() { return key_of("TIGER-4822"); }

struct Handshake {
  Bytes knock, challenge, proof;
  SessionKeys client, host;
};

Handshake run_handshake(const RoomKey& client_key, const RoomKey& host_key) {
  Handshake h;
  ClientHandshake client(client_key);
  h.knock = client.knock();
  PendingHandshake pending;
  auto challenge = rhp::net::host_challenge(host_key, h.knock, pending);
  EXPECT_TRUE(challenge.ok()) << challenge.error().message;
  h.challenge = *challenge;
  auto proof = client.on_challenge(h.challenge);
  EXPECT_TRUE(proof.ok()) << proof.error().message;
  h.proof = *proof;
  h.client = client.keys();
  auto host = rhp::net::host_finish(host_key, pending, h.proof);
  EXPECT_TRUE(host.ok()) << host.error().message;
  h.host = *host;
  return h;
}

// ---- room key ----------------------------------------------------------------

TEST(RoomKey, SameCodeGivesSameKey) {
  auto a = rhp::net::derive_room_key("TIGER-4821");
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->bytes, room_a().bytes);
}

TEST(RoomKey, DifferentCodesGiveDifferentKeys) {
  EXPECT_NE(room_a().bytes, room_b().bytes);
  EXPECT_NE(room_a().bytes, RoomKey{}.bytes);
}

TEST(RoomKey, EmptyCodeIsRefused) {
  auto k = rhp::net::derive_room_key("");
  ASSERT_FALSE(k.ok());
  EXPECT_EQ(k.error().message, "room key: the room code is empty");
}

TEST(RoomKey, CodeOver64BytesIsRefused) {
  auto k = rhp::net::derive_room_key(std::string(65, 'x'));
  ASSERT_FALSE(k.ok());
  EXPECT_EQ(k.error().message, "room key: the room code is 65 bytes, the limit is 64");
  EXPECT_TRUE(rhp::net::derive_room_key(std::string(64, 'x')).ok());
}

// ---- handshake ---------------------------------------------------------------

TEST(Handshake, MessagesHaveTheirSizesAndKinds) {
  Handshake h = run_handshake(room_a(), room_a());
  EXPECT_EQ(h.knock.size(), 53u);
  EXPECT_EQ(h.challenge.size(), 101u);
  EXPECT_EQ(h.proof.size(), 69u);
  EXPECT_EQ(rhp::net::handshake_kind(h.knock), HandshakeKind::knock);
  EXPECT_EQ(rhp::net::handshake_kind(h.challenge), HandshakeKind::challenge);
  EXPECT_EQ(rhp::net::handshake_kind(h.proof), HandshakeKind::proof);
  EXPECT_EQ(std::string(h.knock.begin(), h.knock.begin() + 4), "RHPk");
  EXPECT_EQ(h.knock[4], 1);
}

TEST(Handshake, KindLooksAtLengthMagicAndVersion) {
  Handshake h = run_handshake(room_a(), room_a());
  Bytes longer = h.knock;
  longer.push_back(0);
  EXPECT_EQ(rhp::net::handshake_kind(longer), HandshakeKind::none);
  Bytes old_version = h.challenge;
  old_version[4] = 2;
  EXPECT_EQ(rhp::net::handshake_kind(old_version), HandshakeKind::none);
  Bytes wrong_magic = h.proof;
  wrong_magic[3] = 'k';
  EXPECT_EQ(rhp::net::handshake_kind(wrong_magic), HandshakeKind::none);
  EXPECT_EQ(rhp::net::handshake_kind({}), HandshakeKind::none);
}

TEST(Handshake, BothSidesAgreeOnCrossedKeys) {
  Handshake h = run_handshake(room_a(), room_a());
  EXPECT_EQ(h.client.tx, h.host.rx);
  EXPECT_EQ(h.client.rx, h.host.tx);
  EXPECT_NE(h.client.tx, h.client.rx);
}

TEST(Handshake, EveryHandshakeGetsFreshKeys) {
  Handshake first = run_handshake(room_a(), room_a());
  Handshake second = run_handshake(room_a(), room_a());
  EXPECT_NE(first.client.tx, second.client.tx);
  EXPECT_NE(first.knock, second.knock);
}

TEST(Handshake, KnockIsResentUnchanged) {
  ClientHandshake client(room_a());
  EXPECT_EQ(client.knock(), client.knock());
}

TEST(Handshake, RoomCodeIsNotSent) {
  Handshake h = run_handshake(room_a(), room_a());
  const std::string code = "TIGER-4821";
  for (const Bytes* m : {&h.knock, &h.challenge, &h.proof}) {
    const std::string text(m->begin(), m->end());
    EXPECT_EQ(text.find(code), std::string::npos);
    EXPECT_EQ(std::search(m->begin(), m->end(), room_a().bytes.begin(), room_a().bytes.end()), m->end());
  }
}

TEST(Handshake, WrongCodeIsRefusedByTheClientAtTheChallenge) {
  ClientHandshake client(room_a());
  PendingHandshake pending;
  auto challenge = rhp::net::host_challenge(room_b(), client.knock(), pending);
  ASSERT_TRUE(challenge.ok());
  auto proof = client.on_challenge(*challenge);
  ASSERT_FALSE(proof.ok());
  EXPECT_EQ(proof.error().message, "handshake: challenge MAC does not match (wrong room code?)");
  EXPECT_FALSE(client.complete());
}

TEST(Handshake, WrongCodeIsRefusedByTheHostAtTheProof) {
  // A client with the wrong code never sends a proof (it refuses the
  // challenge), so make its proof by hand: answer a challenge made with its
  // own (wrong) code, then point the proof at the real handshake's nonces so
  // only the host's MAC check is left to refuse it.
  ClientHandshake client(room_b());
  const Bytes knock = client.knock();
  PendingHandshake real;
  ASSERT_TRUE(rhp::net::host_challenge(room_a(), knock, real).ok());
  PendingHandshake fake;
  ASSERT_TRUE(rhp::net::host_challenge(room_b(), knock, fake).ok());
  auto proof = client.on_challenge(Bytes(fake.challenge.begin(), fake.challenge.end()));
  ASSERT_TRUE(proof.ok());
  std::copy(real.host_nonce.begin(), real.host_nonce.end(), proof->begin() + 21);
  auto keys = rhp::net::host_finish(room_a(), real, *proof);
  ASSERT_FALSE(keys.ok());
  EXPECT_EQ(keys.error().message, "handshake: proof MAC does not match (wrong room code?)");
}

TEST(Handshake, ProofWithTheWrongRoomKeyAtTheHostIsRefused) {
  ClientHandshake client(room_a());
  PendingHandshake pending;
  auto challenge = rhp::net::host_challenge(room_a(), client.knock(), pending);
  ASSERT_TRUE(challenge.ok());
  auto proof = client.on_challenge(*challenge);
  ASSERT_TRUE(proof.ok());
  auto keys = rhp::net::host_finish(room_b(), pending, *proof);
  ASSERT_FALSE(keys.ok());
  EXPECT_EQ(keys.error().message, "handshake: proof MAC does not match (wrong room code?)");
}

TEST(Handshake, TruncatedMessagesAreRefusedWithTheirLength) {
  ClientHandshake client(room_a());
  Bytes knock = client.knock();
  PendingHandshake pending;
  auto bad_knock = rhp::net::host_challenge(room_a(), Bytes(knock.begin(), knock.begin() + 12), pending);
  ASSERT_FALSE(bad_knock.ok());
  EXPECT_EQ(bad_knock.error().message, "handshake: knock is 12 bytes, expected 53");

  auto challenge = rhp::net::host_challenge(room_a(), knock, pending);
  ASSERT_TRUE(challenge.ok());
  auto bad_challenge = client.on_challenge(Bytes(challenge->begin(), challenge->end() - 1));
  ASSERT_FALSE(bad_challenge.ok());
  EXPECT_EQ(bad_challenge.error().message, "handshake: challenge is 100 bytes, expected 101");

  auto proof = client.on_challenge(*challenge);
  ASSERT_TRUE(proof.ok());
  Bytes long_proof = *proof;
  long_proof.push_back(0);
  auto bad_proof = rhp::net::host_finish(room_a(), pending, long_proof);
  ASSERT_FALSE(bad_proof.ok());
  EXPECT_EQ(bad_proof.error().message, "handshake: proof is 70 bytes, expected 69");
  EXPECT_TRUE(rhp::net::host_finish(room_a(), pending, *proof).ok());
}

TEST(Handshake, GarbageIsRefusedAtTheMagic) {
  ClientHandshake client(room_a());
  (void)client.knock();
  PendingHandshake pending;
  auto k = rhp::net::host_challenge(room_a(), Bytes(53, 0xAB), pending);
  ASSERT_FALSE(k.ok());
  EXPECT_EQ(k.error().message, "handshake: knock does not start with \"RHPk\"");
  auto c = client.on_challenge(Bytes(101, 0xAB));
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().message, "handshake: challenge does not start with \"RHPc\"");
  auto p = rhp::net::host_finish(room_a(), pending, Bytes(69, 0xAB));
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().message, "handshake: proof does not start with \"RHPp\"");
}

TEST(Handshake, OtherVersionIsRefused) {
  ClientHandshake client(room_a());
  Bytes knock = client.knock();
  knock[4] = 2;
  PendingHandshake pending;
  auto k = rhp::net::host_challenge(room_a(), knock, pending);
  ASSERT_FALSE(k.ok());
  EXPECT_EQ(k.error().message, "handshake: knock has version 2, this build speaks version 1");
}

TEST(Handshake, ChallengeBeforeKnockIsRefused) {
  ClientHandshake client(room_a());
  auto c = client.on_challenge(Bytes(101, 0));
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().message, "handshake: a challenge arrived before this side knocked");
}

// Flips each byte after the header of a message in turn; every flip must be refused.
TEST(Handshake, EveryFlippedChallengeByteIsRefused) {
  ClientHandshake client(room_a());
  PendingHandshake pending;
  auto challenge = rhp::net::host_challenge(room_a(), client.knock(), pending);
  ASSERT_TRUE(challenge.ok());
  for (std::size_t i = 0; i < challenge->size(); ++i) {
    Bytes flipped = *challenge;
    flipped[i] ^= 0x01;
    auto r = client.on_challenge(flipped);
    ASSERT_FALSE(r.ok()) << "byte " << i;
    if (i >= 5 && i < 21) {
      EXPECT_EQ(r.error().message, "handshake: the challenge answers another knock (client nonce differs)");
    } else if (i >= 21) {
      EXPECT_EQ(r.error().message, "handshake: challenge MAC does not match (wrong room code?)") << i;
    }
  }
  // The refusals left the handshake intact: the real challenge still works.
  EXPECT_TRUE(client.on_challenge(*challenge).ok());
}

TEST(Handshake, EveryFlippedProofByteIsRefused) {
  ClientHandshake client(room_a());
  PendingHandshake pending;
  auto challenge = rhp::net::host_challenge(room_a(), client.knock(), pending);
  ASSERT_TRUE(challenge.ok());
  auto proof = client.on_challenge(*challenge);
  ASSERT_TRUE(proof.ok());
  for (std::size_t i = 0; i < proof->size(); ++i) {
    Bytes flipped = *proof;
    flipped[i] ^= 0x80;
    auto r = rhp::net::host_finish(room_a(), pending, flipped);
    ASSERT_FALSE(r.ok()) << "byte " << i;
    if (i >= 5 && i < 37) {
      EXPECT_EQ(r.error().message, "handshake: the proof is for another handshake (nonces differ)");
    } else if (i >= 37) {
      EXPECT_EQ(r.error().message, "handshake: proof MAC does not match (wrong room code?)");
    }
  }
}

TEST(Handshake, KnockChangedOnTheWayFailsAtTheChallengeMac) {
  // The host cannot check a knock, but the challenge MAC covers it: a knock
  // changed on the way makes the client refuse the challenge.
  ClientHandshake client(room_a());
  Bytes knock = client.knock();
  knock[30] ^= 0x01;  // inside client_kx_pk
  PendingHandshake pending;
  auto challenge = rhp::net::host_challenge(room_a(), knock, pending);
  ASSERT_TRUE(challenge.ok());
  auto proof = client.on_challenge(*challenge);
  ASSERT_FALSE(proof.ok());
  EXPECT_EQ(proof.error().message, "handshake: challenge MAC does not match (wrong room code?)");
}

TEST(Handshake, UnusableKeyInKnockIsRefused) {
  ClientHandshake client(room_a());
  Bytes knock = client.knock();
  std::fill(knock.begin() + 21, knock.end(), 0);  // the all-zero point gives an all-zero secret
  PendingHandshake pending;
  pending.host_nonce.fill(7);
  auto r = rhp::net::host_challenge(room_a(), knock, pending);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "handshake: the knock carries an unusable key-exchange key");
  EXPECT_EQ(pending.host_nonce[0], 7);  // left as it was
}

TEST(Handshake, ResentChallengeGetsTheSameProofAndOthersAreRefused) {
  ClientHandshake client(room_a());
  const Bytes knock = client.knock();
  PendingHandshake first;
  PendingHandshake second;
  auto c1 = rhp::net::host_challenge(room_a(), knock, first);
  auto c2 = rhp::net::host_challenge(room_a(), knock, second);
  ASSERT_TRUE(c1.ok() && c2.ok());
  auto p1 = client.on_challenge(*c1);
  auto again = client.on_challenge(*c1);
  ASSERT_TRUE(p1.ok() && again.ok());
  EXPECT_EQ(*p1, *again);
  auto other = client.on_challenge(*c2);
  ASSERT_FALSE(other.ok());
  EXPECT_EQ(other.error().message, "handshake: a second, different challenge after one was answered");
}

TEST(Handshake, ProofForAnotherHandshakeIsRefused) {
  Handshake h = run_handshake(room_a(), room_a());
  ClientHandshake client(room_a());
  PendingHandshake pending;
  ASSERT_TRUE(rhp::net::host_challenge(room_a(), client.knock(), pending).ok());
  auto r = rhp::net::host_finish(room_a(), pending, h.proof);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "handshake: the proof is for another handshake (nonces differ)");
}

TEST(HandshakeDeathTest, KeysBeforeChallengeAssert) {
  ClientHandshake client(room_a());
  EXPECT_DEATH((void)client.keys(), "keys\\(\\) before a challenge was accepted");
}

// ---- sealed channel ------------------------------------------------------------

struct ChannelPair {
  ChannelPair() : h(run_handshake(room_a(), room_a())), client(h.client), host(h.host) {}
  Handshake h;
  SealedChannel client;
  SealedChannel host;
};

Bytes text(const std::string& s) { return {s.begin(), s.end()}; }

TEST(SealedChannel, RoundTripsBothWays) {
  ChannelPair p;
  Bytes sealed, plain;
  p.client.seal(text("turn 17: inputs"), sealed);
  EXPECT_EQ(sealed.size(), 15 + rhp::net::kSealOverhead);
  auto opened = p.host.open(sealed, plain);
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  EXPECT_EQ(Bytes(opened->begin(), opened->end()), text("turn 17: inputs"));
  EXPECT_EQ(plain, text("turn 17: inputs"));

  p.host.seal(text("bundle"), sealed);
  ASSERT_TRUE(p.client.open(sealed, plain).ok());
  EXPECT_EQ(plain, text("bundle"));
}

TEST(SealedChannel, CounterStartsAtOneLittleEndian) {
  ChannelPair p;
  Bytes sealed;
  p.client.seal(text("a"), sealed);
  EXPECT_EQ(Bytes(sealed.begin(), sealed.begin() + 8), Bytes({1, 0, 0, 0, 0, 0, 0, 0}));
  p.client.seal(text("a"), sealed);
  EXPECT_EQ(Bytes(sealed.begin(), sealed.begin() + 8), Bytes({2, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(p.client.sealed_count(), 2u);
}

TEST(SealedChannel, PlaintextDoesNotAppear) {
  ChannelPair p;
  Bytes sealed;
  const Bytes plain = text("a secret nobody should read");
  p.client.seal(plain, sealed);
  EXPECT_EQ(std::search(sealed.begin(), sealed.end(), plain.begin(), plain.end()), sealed.end());
}

TEST(SealedChannel, EmptyPlaintextRoundTrips) {
  ChannelPair p;
  Bytes sealed, plain = text("stale");
  p.client.seal({}, sealed);
  EXPECT_EQ(sealed.size(), rhp::net::kSealOverhead);
  auto opened = p.host.open(sealed, plain);
  ASSERT_TRUE(opened.ok());
  EXPECT_TRUE(opened->empty());
  EXPECT_TRUE(plain.empty());
}

TEST(SealedChannel, EveryFlippedByteIsRefused) {
  ChannelPair p;
  Bytes sealed, plain;
  p.client.seal(text("inputs"), sealed);
  for (std::size_t i = 0; i < sealed.size(); ++i) {
    Bytes flipped = sealed;
    flipped[i] ^= 0x04;
    auto r = p.host.open(flipped, plain);
    ASSERT_FALSE(r.ok()) << "byte " << i;
    EXPECT_THAT(r.error().message, HasSubstr("sealed message: authentication failed")) << "byte " << i;
    EXPECT_TRUE(plain.empty());
  }
  EXPECT_EQ(p.host.forgeries_refused(), sealed.size());
  // Forgeries did not move the replay window: the real message still opens.
  EXPECT_TRUE(p.host.open(sealed, plain).ok());
}

TEST(SealedChannel, OwnDirectionDoesNotOpen) {
  // A message reflected back to its sender is refused: each direction has its own key.
  ChannelPair p;
  Bytes sealed, plain;
  p.client.seal(text("inputs"), sealed);
  auto r = p.client.open(sealed, plain);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "sealed message: authentication failed (counter 1)");
}

TEST(SealedChannel, TooShortIsRefused) {
  ChannelPair p;
  Bytes plain;
  auto r = p.host.open(Bytes(23, 1), plain);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "sealed message: 23 bytes, shorter than the 24-byte overhead");
  EXPECT_EQ(p.host.forgeries_refused(), 1u);
}

TEST(SealedChannel, CounterZeroIsRefused) {
  ChannelPair p;
  Bytes plain;
  auto r = p.host.open(Bytes(30, 0), plain);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "sealed message: counter 0 is never sent");
}

TEST(SealedChannel, ReplayIsRefused) {
  ChannelPair p;
  Bytes sealed, plain;
  p.client.seal(text("inputs"), sealed);
  ASSERT_TRUE(p.host.open(sealed, plain).ok());
  auto r = p.host.open(sealed, plain);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "sealed message: replayed counter 1");
  EXPECT_EQ(p.host.replays_refused(), 1u);
  EXPECT_TRUE(plain.empty());
}

TEST(SealedChannel, ReorderedWithinTheWindowIsAcceptedOnce) {
  ChannelPair p;
  std::vector<Bytes> sealed(5);
  for (auto& s : sealed) p.client.seal(text("m"), s);
  Bytes plain;
  for (int i : {4, 0, 2, 1, 3}) ASSERT_TRUE(p.host.open(sealed[i], plain).ok()) << i;
  for (int i : {0, 1, 2, 3, 4}) {
    auto r = p.host.open(sealed[i], plain);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, "sealed message: replayed counter " + std::to_string(i + 1));
  }
  EXPECT_EQ(p.host.replays_refused(), 5u);
}

TEST(SealedChannel, OlderThanTheWindowIsRefused) {
  ChannelPair p;
  std::vector<Bytes> sealed(1100);
  for (auto& s : sealed) p.client.seal(text("m"), s);
  Bytes plain;
  ASSERT_TRUE(p.host.open(sealed[1099], plain).ok());  // counter 1100
  // 1100 - 1024 = 76 is just out of the window, 77 just in.
  auto old = p.host.open(sealed[75], plain);
  ASSERT_FALSE(old.ok());
  EXPECT_EQ(old.error().message, "sealed message: counter 76 is older than the replay window (newest 1100)");
  EXPECT_TRUE(p.host.open(sealed[76], plain).ok());
  EXPECT_FALSE(p.host.open(sealed[0], plain).ok());
  EXPECT_EQ(p.host.replays_refused(), 2u);
}

TEST(SealedChannel, JumpAheadClearsSkippedSlots) {
  // Counter 1 and 1025 share a window slot: after accepting 1, a jump to 1030
  // must not make 1025 look already seen.
  ChannelPair p;
  std::vector<Bytes> sealed(1030);
  for (auto& s : sealed) p.client.seal(text("m"), s);
  Bytes plain;
  ASSERT_TRUE(p.host.open(sealed[0], plain).ok());
  ASSERT_TRUE(p.host.open(sealed[1029], plain).ok());
  EXPECT_TRUE(p.host.open(sealed[1024], plain).ok());
  EXPECT_TRUE(p.host.open(sealed[10], plain).ok());  // 11: 1030 - 11 < 1024, unseen
}

TEST(SealedChannel, ChannelsOfAnotherSessionDoNotOpen) {
  ChannelPair one;
  ChannelPair two;
  Bytes sealed, plain;
  one.client.seal(text("inputs"), sealed);
  EXPECT_FALSE(two.host.open(sealed, plain).ok());
}

TEST(SealedChannel, MovedChannelKeepsItsCounters) {
  ChannelPair p;
  Bytes sealed, plain;
  p.client.seal(text("one"), sealed);
  SealedChannel moved(std::move(p.client));
  moved.seal(text("two"), sealed);
  EXPECT_EQ(sealed[0], 2);
  ASSERT_TRUE(p.host.open(sealed, plain).ok());
  EXPECT_EQ(plain, text("two"));
}

TEST(SealedChannelDeathTest, MovedFromChannelRefusesToSeal) {
  ChannelPair p;
  SealedChannel moved(std::move(p.client));
  Bytes sealed;
  EXPECT_DEATH(p.client.seal(text("x"), sealed), "seal\\(\\) on a moved-from channel");
}

}  // namespace
