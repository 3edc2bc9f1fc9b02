// rhp::net — room security over plain bytes: the room key stretched from the
// room code, a three-message handshake over raw datagrams that proves both
// sides know the code (without sending it) and agrees on fresh session keys,
// and the sealed channel that encrypts every later message with a replay window.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "net/transport.h"
#include "rhp/core/expected.h"

namespace rhp::net {

inline constexpr std::size_t kMaxRoomCodeBytes = 64;

struct RoomKey {
  std::array<std::uint8_t, 32> bytes{};
};

// Argon2id of the room code with a fixed salt, so every site that types the
// same code gets the same key and a captured handshake costs an attacker one
// Argon2id per guess. Slow on purpose (tens of milliseconds): call it once per
// process. Refuses an empty code and a code over kMaxRoomCodeBytes.
rhp::Expected<RoomKey> derive_room_key(std::string_view room_code);

// Keys of one session, seen from one side: `tx` seals what this side sends,
// `rx` opens what it receives, so client.tx == host.rx and client.rx == host.tx.
struct SessionKeys {
  std::array<std::uint8_t, 32> rx{};
  std::array<std::uint8_t, 32> tx{};
};

inline constexpr std::uint8_t kHandshakeVersion = 1;
inline constexpr std::size_t kHandshakeNonceBytes = 16;
inline constexpr std::size_t kHandshakeKeyBytes = 32;  // X25519 public key
inline constexpr std::size_t kHandshakeMacBytes = 32;  // keyed BLAKE2b-256
// knock: "RHPk", version, client_nonce, client_kx_pk.
inline constexpr std::size_t kKnockBytes = 4 + 1 + kHandshakeNonceBytes + kHandshakeKeyBytes;
// challenge: "RHPc", version, client_nonce, host_nonce, host_kx_pk, mac.
inline constexpr std::size_t kChallengeBytes =
    4 + 1 + 2 * kHandshakeNonceBytes + kHandshakeKeyBytes + kHandshakeMacBytes;
// proof: "RHPp", version, client_nonce, host_nonce, mac.
inline constexpr std::size_t kProofBytes = 4 + 1 + 2 * kHandshakeNonceBytes + kHandshakeMacBytes;

enum class HandshakeKind : std::uint8_t { none, knock, challenge, proof };

// Classifies a datagram by exact length, magic and version only (no crypto),
// so a transport can route it cheaply. A datagram from an admitted address is
// sealed traffic whatever this says; ask only for unknown addresses.
HandshakeKind handshake_kind(std::span<const std::uint8_t> datagram);

// The client's side: knock(), then on_challenge() with the host's answer,
// which returns the proof to send and makes keys() available.
class ClientHandshake {
 public:
  explicit ClientHandshake(const RoomKey& room_key);
  ~ClientHandshake();
  ClientHandshake(const ClientHandshake&) = delete;
  ClientHandshake& operator=(const ClientHandshake&) = delete;

  // The knock datagram. The first call draws the nonce and ephemeral key;
  // later calls return the same bytes, so a lost knock can be resent.
  std::vector<std::uint8_t> knock();
  // Checks the host's challenge and returns the proof datagram. A refused
  // challenge (malformed, for another knock, wrong MAC, which is what a wrong
  // room code gives) leaves the handshake as it was, so a forged datagram
  // cannot break a handshake in flight. The very challenge answered before
  // gets the same proof again (a resent challenge); any other is refused.
  rhp::Expected<std::vector<std::uint8_t>> on_challenge(std::span<const std::uint8_t> challenge);

  bool complete() const { return complete_; }
  // The session keys; only after on_challenge() succeeded (asserts).
  const SessionKeys& keys() const;

 private:
  RoomKey room_key_;
  std::array<std::uint8_t, kKnockBytes> knock_{};
  std::array<std::uint8_t, 32> kx_secret_{};
  bool knocked_ = false;
  bool complete_ = false;
  std::array<std::uint8_t, kChallengeBytes> challenge_{};  // the one answered
  std::array<std::uint8_t, kProofBytes> proof_{};
  SessionKeys keys_;
};

// What the host keeps between its challenge and the client's proof. The
// session keys are computed when the challenge is made, so the host's
// ephemeral secret key is wiped at once instead of waiting in a table; they
// are handed out only by host_finish() with a valid proof.
struct PendingHandshake {
  std::array<std::uint8_t, kHandshakeNonceBytes> client_nonce{};
  std::array<std::uint8_t, kHandshakeNonceBytes> host_nonce{};
  std::array<std::uint8_t, 32> transcript_hash{};  // BLAKE2b-256 of knock || challenge
  SessionKeys keys;
  // The challenge as sent: a resent knock (same client_nonce) can get it again
  // instead of a new handshake.
  std::array<std::uint8_t, kChallengeBytes> challenge{};
};

// Answers a knock: fills `out` and returns the challenge datagram. Refuses a
// malformed knock or one whose key-exchange key is unusable; `out` is then
// unchanged. Costs two X25519 operations: rate-limit knocks before calling.
rhp::Expected<std::vector<std::uint8_t>> host_challenge(const RoomKey& room_key,
                                                        std::span<const std::uint8_t> knock,
                                                        PendingHandshake& out);
// Checks the client's proof against the pending handshake; the session keys
// on success. A wrong room code fails here at the MAC.
rhp::Expected<SessionKeys> host_finish(const RoomKey& room_key, const PendingHandshake& pending,
                                       std::span<const std::uint8_t> proof);

// Per-message overhead of a sealed message: the 8-byte counter and the 16-byte
// Poly1305 tag.
inline constexpr std::size_t kSealCounterBytes = 8;
inline constexpr std::size_t kSealTagBytes = 16;
inline constexpr std::size_t kSealOverhead = kSealCounterBytes + kSealTagBytes;
// How many counters behind the newest one a message may arrive and still be
// accepted (once): enough for the reordering of an unreliable channel.
inline constexpr std::uint64_t kReplayWindow = 1024;
// The largest sealed message open() looks at (a kMaxMessageBytes message sealed).
inline constexpr std::size_t kMaxSealedBytes = kMaxMessageBytes + kSealOverhead;

// Authenticated encryption of every message after the handshake
// (ChaCha20-Poly1305 IETF). Sealed form: 8-byte little-endian counter, then
// ciphertext and tag; the nonce is the counter, which never repeats under one
// key because each direction has its own key and its own counter.
class SealedChannel {
 public:
  explicit SealedChannel(const SessionKeys& keys);
  ~SealedChannel();
  // Movable, so a transport can keep one per peer in a container; not
  // copyable, since two copies would seal under the same nonces. A moved-from
  // channel has no keys and asserts if it is asked to seal.
  SealedChannel(SealedChannel&& other) noexcept;
  SealedChannel& operator=(SealedChannel&& other) noexcept;
  SealedChannel(const SealedChannel&) = delete;
  SealedChannel& operator=(const SealedChannel&) = delete;

  // Replaces `out` with the sealed form of `plain` (size + kSealOverhead).
  // `out` keeps its capacity, so a reused vector does not allocate.
  void seal(std::span<const std::uint8_t> plain, std::vector<std::uint8_t>& out);
  // Opens a sealed message into `plain_out` and returns a view of it. Refuses
  // (clearing `plain_out`) a message too short or too long, one whose tag does
  // not verify, and a counter already accepted or older than kReplayWindow
  // behind the newest. Only an authentic message moves the replay window.
  rhp::Expected<std::span<const std::uint8_t>> open(std::span<const std::uint8_t> sealed,
                                                    std::vector<std::uint8_t>& plain_out);

  std::uint64_t sealed_count() const { return tx_counter_ - 1; }
  std::uint64_t replays_refused() const { return replays_refused_; }
  // Too short, too long, counter 0 or a tag that does not verify.
  std::uint64_t forgeries_refused() const { return forgeries_refused_; }

 private:
  bool seen(std::uint64_t counter) const;
  void mark_seen(std::uint64_t counter);

  SessionKeys keys_;
  std::uint64_t tx_counter_ = 1;
  std::uint64_t rx_newest_ = 0;                                // 0: nothing accepted yet
  std::array<std::uint64_t, kReplayWindow / 64> rx_window_{};  // bit (c % kReplayWindow) for counter c
  std::uint64_t replays_refused_ = 0;
  std::uint64_t forgeries_refused_ = 0;
};

}  // namespace rhp::net
