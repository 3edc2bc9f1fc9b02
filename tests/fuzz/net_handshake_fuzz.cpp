// Fuzz target for the room security parsers (net/room_crypto.h): arbitrary
// bytes as a knock, a challenge, a proof and a sealed message. Every refusal
// must name its data; nothing forged may be accepted (the input cannot know
// the nonces or keys drawn here, except the fixed channel key the seeds are
// sealed with, whose messages must then open once and only once); sealing the
// input must open back to it. Any mismatch aborts.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>
#include <vector>

#include "net/room_crypto.h"

namespace {

using namespace rhp::net;

[[noreturn]] void mismatch(const char* what) {
  std::fprintf(stderr, "net_handshake_fuzz: %s\n", what);
  std::abort();
}

void expect_prefix(const rhp::Error& e, const std::string& prefix) {
  if (e.message.rfind(prefix, 0) != 0) mismatch("error message does not name the data");
}

const RoomKey& room_key() {
  static const RoomKey kKey = [] {
    auto k = derive_room_key("fuzz room");
    if (!k) mismatch("cannot derive the fuzz room key");
    return *k;
  }();
  return kKey;
}

// The seeds in corpus/net_handshake/ are sealed under this key (tx 0x11):
// the receiving side here opens with rx 0x11.
SessionKeys fixed_keys(std::uint8_t rx, std::uint8_t tx) {
  SessionKeys k;
  k.rx.fill(rx);
  k.tx.fill(tx);
  return k;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  const RoomKey& key = room_key();
  const HandshakeKind kind = handshake_kind(bytes);

  // As a knock.
  PendingHandshake pending;
  pending.host_nonce.fill(0x5a);
  auto challenge = host_challenge(key, bytes, pending);
  if (challenge.ok()) {
    if (kind != HandshakeKind::knock) mismatch("host_challenge accepted what handshake_kind calls no knock");
    if (challenge->size() != kChallengeBytes) mismatch("challenge has the wrong size");
    if (handshake_kind(*challenge) != HandshakeKind::challenge)
      mismatch("challenge is not classified as one");
    if (host_finish(key, pending, bytes).ok()) mismatch("a knock was accepted as a proof");
  } else {
    expect_prefix(challenge.error(), "handshake: ");
    if (pending.host_nonce[0] != 0x5a) mismatch("a refused knock changed the pending handshake");
  }

  // As a challenge, raw and with the client's nonce spliced in so the MAC
  // check is reached.
  ClientHandshake client(key);
  const std::vector<std::uint8_t> knock = client.knock();
  std::vector<std::uint8_t> spliced(bytes.begin(), bytes.end());
  if (spliced.size() >= 5 + kHandshakeNonceBytes) {
    std::copy_n(knock.begin() + 5, kHandshakeNonceBytes, spliced.begin() + 5);
  }
  for (const auto& c : {std::vector<std::uint8_t>(bytes.begin(), bytes.end()), spliced}) {
    auto proof = client.on_challenge(c);
    if (proof.ok()) mismatch("a forged challenge was accepted");
    expect_prefix(proof.error(), "handshake: ");
    if (client.complete()) mismatch("a refused challenge completed the handshake");
  }

  // As a proof for a handshake whose nonces are the input's own, so only the
  // MAC stands between the input and the keys.
  PendingHandshake mine;
  if (size >= 5 + 2 * kHandshakeNonceBytes) {
    std::copy_n(bytes.begin() + 5, kHandshakeNonceBytes, mine.client_nonce.begin());
    std::copy_n(bytes.begin() + 5 + kHandshakeNonceBytes, kHandshakeNonceBytes, mine.host_nonce.begin());
  }
  auto keys = host_finish(key, mine, bytes);
  if (keys.ok()) mismatch("a forged proof was accepted");
  expect_prefix(keys.error(), "handshake: ");

  // As a sealed message.
  SealedChannel receiver(fixed_keys(0x11, 0x22));
  std::vector<std::uint8_t> plain;
  auto opened = receiver.open(bytes, plain);
  if (opened.ok()) {
    if (opened->size() != size - kSealOverhead) mismatch("opened plaintext has the wrong size");
    auto again = receiver.open(bytes, plain);
    if (again.ok()) mismatch("a sealed message opened twice");
    expect_prefix(again.error(), "sealed message: replayed counter");
    if (receiver.replays_refused() != 1) mismatch("the replay was not counted");
  } else {
    expect_prefix(opened.error(), "sealed message: ");
    if (!plain.empty()) mismatch("a refused message left plaintext behind");
    if (receiver.forgeries_refused() + receiver.replays_refused() != 1)
      mismatch("the refusal was not counted");
  }

  // As a plaintext: sealing then opening gives it back.
  SealedChannel sender(fixed_keys(0x22, 0x11));
  SealedChannel peer(fixed_keys(0x11, 0x22));
  std::vector<std::uint8_t> sealed;
  sender.seal(bytes, sealed);
  if (sealed.size() != size + kSealOverhead) mismatch("sealed message has the wrong size");
  auto back = peer.open(sealed, plain);
  if (!back.ok()) mismatch("a sealed message did not open");
  if (!std::equal(back->begin(), back->end(), bytes.begin(), bytes.end())) mismatch("opened other bytes");
  return 0;
}
