#include "net/room_crypto.h"

#include <sodium.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <utility>

#include "rhp/core/assert.h"

namespace rhp::net {
namespace {

using Bytes = std::span<const std::uint8_t>;

constexpr std::array<std::uint8_t, 4> kKnockMagic = {'R', 'H', 'P', 'k'};
constexpr std::array<std::uint8_t, 4> kChallengeMagic = {'R', 'H', 'P', 'c'};
constexpr std::array<std::uint8_t, 4> kProofMagic = {'R', 'H', 'P', 'p'};

// Domain strings: every hash of this protocol starts with its own label, so no
// value computed for one purpose can be replayed as another.
constexpr std::string_view kSaltLabel = "rhp room v1 salt";
constexpr std::string_view kHostMacLabel = "rhp room v1 host";
constexpr std::string_view kClientMacLabel = "rhp room v1 client";
constexpr std::string_view kClientToHostLabel = "rhp room v1 client to host";
constexpr std::string_view kHostToClientLabel = "rhp room v1 host to client";

// Argon2id cost: libsodium's interactive level (2 passes over 64 MiB),
// measured at 0.08 s on the 2-core CI box, and no slower under ASan because
// the sanitizer does not instrument the system libsodium. It runs once per
// process, so there is no reason to go lower.
constexpr unsigned long long kPwhashOpsLimit = crypto_pwhash_OPSLIMIT_INTERACTIVE;
constexpr std::size_t kPwhashMemLimit = crypto_pwhash_MEMLIMIT_INTERACTIVE;

// Offsets inside the messages (after magic and version).
constexpr std::size_t kHeaderBytes = 5;
constexpr std::size_t kKnockNonceAt = kHeaderBytes;
constexpr std::size_t kKnockKeyAt = kKnockNonceAt + kHandshakeNonceBytes;
constexpr std::size_t kChallengeClientNonceAt = kHeaderBytes;
constexpr std::size_t kChallengeHostNonceAt = kChallengeClientNonceAt + kHandshakeNonceBytes;
constexpr std::size_t kChallengeKeyAt = kChallengeHostNonceAt + kHandshakeNonceBytes;
constexpr std::size_t kChallengeMacAt = kChallengeKeyAt + kHandshakeKeyBytes;
constexpr std::size_t kProofClientNonceAt = kHeaderBytes;
constexpr std::size_t kProofHostNonceAt = kProofClientNonceAt + kHandshakeNonceBytes;
constexpr std::size_t kProofMacAt = kProofHostNonceAt + kHandshakeNonceBytes;
static_assert(kChallengeMacAt + kHandshakeMacBytes == kChallengeBytes);
static_assert(kProofMacAt + kHandshakeMacBytes == kProofBytes);
static_assert(crypto_kx_PUBLICKEYBYTES == kHandshakeKeyBytes);
static_assert(crypto_kx_SECRETKEYBYTES == 32);
static_assert(crypto_kx_SESSIONKEYBYTES == 32);
static_assert(crypto_aead_chacha20poly1305_ietf_ABYTES == kSealTagBytes);
static_assert(crypto_aead_chacha20poly1305_ietf_KEYBYTES == 32);
static_assert(crypto_aead_chacha20poly1305_ietf_NPUBBYTES == 12);

void ensure_sodium() {
  // sodium_init() is thread-safe and idempotent; the static only saves the call.
  static const int kResult = sodium_init();
  RHP_ASSERT(kResult >= 0, "libsodium failed to initialise");
}

Bytes label_bytes(std::string_view label) {
  return {reinterpret_cast<const std::uint8_t*>(label.data()), label.size()};
}

// Multi-part BLAKE2b-256, keyed (a MAC) or not (a hash).
class Blake2b {
 public:
  explicit Blake2b(const RoomKey* key) {
    crypto_generichash_init(&state_, key ? key->bytes.data() : nullptr, key ? key->bytes.size() : 0, 32);
  }
  ~Blake2b() { sodium_memzero(&state_, sizeof state_); }
  Blake2b& add(Bytes data) {
    crypto_generichash_update(&state_, data.data(), data.size());
    return *this;
  }
  Blake2b& add(std::string_view label) { return add(label_bytes(label)); }
  std::array<std::uint8_t, 32> digest() {
    std::array<std::uint8_t, 32> out{};
    crypto_generichash_final(&state_, out.data(), out.size());
    return out;
  }

 private:
  crypto_generichash_state state_{};
};

// The per-message checks every handshake parse makes, in one place so every
// kind says the same things.
rhp::Status check_frame(Bytes msg, std::string_view what, std::size_t expected_size,
                        const std::array<std::uint8_t, 4>& magic) {
  if (msg.size() != expected_size) {
    return rhp::fail("handshake: " + std::string(what) + " is " + std::to_string(msg.size()) +
                     " bytes, expected " + std::to_string(expected_size));
  }
  if (!std::equal(magic.begin(), magic.end(), msg.begin())) {
    return rhp::fail("handshake: " + std::string(what) + " does not start with \"" +
                     std::string(magic.begin(), magic.end()) + "\"");
  }
  if (msg[4] != kHandshakeVersion) {
    return rhp::fail("handshake: " + std::string(what) + " has version " + std::to_string(msg[4]) +
                     ", this build speaks version " + std::to_string(kHandshakeVersion));
  }
  return {};
}

bool frame_matches(Bytes msg, std::size_t expected_size, const std::array<std::uint8_t, 4>& magic) {
  return msg.size() == expected_size && std::equal(magic.begin(), magic.end(), msg.begin()) &&
         msg[4] == kHandshakeVersion;
}

bool same_bytes(Bytes a, Bytes b) {
  return a.size() == b.size() && sodium_memcmp(a.data(), b.data(), a.size()) == 0;
}

// MAC the host puts on its challenge: covers the knock and every challenge
// field, so neither side's nonce or key can be swapped without the room key.
std::array<std::uint8_t, 32> challenge_mac(const RoomKey& room_key, Bytes knock, Bytes challenge) {
  return Blake2b(&room_key).add(kHostMacLabel).add(knock).add(challenge.first(kChallengeMacAt)).digest();
}

// The transcript hash stands for knock || challenge (the challenge includes its
// MAC) in the proof MAC and in the session keys.
std::array<std::uint8_t, 32> transcript_hash(Bytes knock, Bytes challenge) {
  return Blake2b(nullptr).add(knock).add(challenge).digest();
}

std::array<std::uint8_t, 32> proof_mac(const RoomKey& room_key,
                                       const std::array<std::uint8_t, 32>& transcript, Bytes proof) {
  return Blake2b(&room_key).add(kClientMacLabel).add(transcript).add(proof.first(kProofMacAt)).digest();
}

// A session key: the X25519 one mixed with the room key and the transcript,
// so a man in the middle who ran his own key exchange with each side still
// lacks the room key and gets nothing usable.
std::array<std::uint8_t, 32> mix_session_key(const RoomKey& room_key, std::string_view direction,
                                             const std::uint8_t* kx_key,
                                             const std::array<std::uint8_t, 32>& transcript) {
  return Blake2b(&room_key)
      .add(direction)
      .add(Bytes(kx_key, crypto_kx_SESSIONKEYBYTES))
      .add(transcript)
      .digest();
}

}  // namespace

rhp::Expected<RoomKey> derive_room_key(std::string_view room_code) {
  ensure_sodium();
  if (room_code.empty()) return rhp::fail("room key: the room code is empty");
  if (room_code.size() > kMaxRoomCodeBytes) {
    return rhp::fail("room key: the room code is " + std::to_string(room_code.size()) +
                     " bytes, the limit is " + std::to_string(kMaxRoomCodeBytes));
  }
  static_assert(crypto_pwhash_SALTBYTES == 16);
  std::array<std::uint8_t, crypto_pwhash_SALTBYTES> salt{};
  crypto_generichash(salt.data(), salt.size(), label_bytes(kSaltLabel).data(), kSaltLabel.size(), nullptr, 0);
  RoomKey key;
  if (crypto_pwhash(key.bytes.data(), key.bytes.size(), room_code.data(), room_code.size(), salt.data(),
                    kPwhashOpsLimit, kPwhashMemLimit, crypto_pwhash_ALG_ARGON2ID13) != 0) {
    return rhp::fail("room key: Argon2id could not get its " + std::to_string(kPwhashMemLimit >> 20) +
                     " MiB of memory; free some memory and start again");
  }
  return key;
}

HandshakeKind handshake_kind(std::span<const std::uint8_t> datagram) {
  if (frame_matches(datagram, kKnockBytes, kKnockMagic)) return HandshakeKind::knock;
  if (frame_matches(datagram, kChallengeBytes, kChallengeMagic)) return HandshakeKind::challenge;
  if (frame_matches(datagram, kProofBytes, kProofMagic)) return HandshakeKind::proof;
  return HandshakeKind::none;
}

// ---- client ----------------------------------------------------------------

ClientHandshake::ClientHandshake(const RoomKey& room_key) : room_key_(room_key) { ensure_sodium(); }

ClientHandshake::~ClientHandshake() {
  sodium_memzero(kx_secret_.data(), kx_secret_.size());
  sodium_memzero(&keys_, sizeof keys_);
  sodium_memzero(room_key_.bytes.data(), room_key_.bytes.size());
}

std::vector<std::uint8_t> ClientHandshake::knock() {
  if (!knocked_) {
    std::copy(kKnockMagic.begin(), kKnockMagic.end(), knock_.begin());
    knock_[4] = kHandshakeVersion;
    randombytes_buf(knock_.data() + kKnockNonceAt, kHandshakeNonceBytes);
    crypto_kx_keypair(knock_.data() + kKnockKeyAt, kx_secret_.data());
    knocked_ = true;
  }
  return {knock_.begin(), knock_.end()};
}

rhp::Expected<std::vector<std::uint8_t>> ClientHandshake::on_challenge(
    std::span<const std::uint8_t> challenge) {
  if (!knocked_) return rhp::fail("handshake: a challenge arrived before this side knocked");
  if (auto st = check_frame(challenge, "challenge", kChallengeBytes, kChallengeMagic); !st) return st.error();
  if (complete_) {
    if (same_bytes(challenge, challenge_)) return std::vector<std::uint8_t>(proof_.begin(), proof_.end());
    return rhp::fail("handshake: a second, different challenge after one was answered");
  }
  if (!same_bytes(challenge.subspan(kChallengeClientNonceAt, kHandshakeNonceBytes),
                  Bytes(knock_).subspan(kKnockNonceAt, kHandshakeNonceBytes))) {
    return rhp::fail("handshake: the challenge answers another knock (client nonce differs)");
  }
  const auto expected_mac = challenge_mac(room_key_, knock_, challenge);
  if (crypto_verify_32(expected_mac.data(), challenge.data() + kChallengeMacAt) != 0) {
    return rhp::fail("handshake: challenge MAC does not match (wrong room code?)");
  }
  std::array<std::uint8_t, 32> kx_rx{};
  std::array<std::uint8_t, 32> kx_tx{};
  if (crypto_kx_client_session_keys(kx_rx.data(), kx_tx.data(), knock_.data() + kKnockKeyAt,
                                    kx_secret_.data(), challenge.data() + kChallengeKeyAt) != 0) {
    return rhp::fail("handshake: the challenge carries an unusable key-exchange key");
  }
  const auto transcript = transcript_hash(knock_, challenge);
  keys_.tx = mix_session_key(room_key_, kClientToHostLabel, kx_tx.data(), transcript);
  keys_.rx = mix_session_key(room_key_, kHostToClientLabel, kx_rx.data(), transcript);
  sodium_memzero(kx_rx.data(), kx_rx.size());
  sodium_memzero(kx_tx.data(), kx_tx.size());
  // Forward secrecy: the ephemeral secret is gone once the keys are made.
  sodium_memzero(kx_secret_.data(), kx_secret_.size());

  std::copy(kProofMagic.begin(), kProofMagic.end(), proof_.begin());
  proof_[4] = kHandshakeVersion;
  std::copy_n(challenge.data() + kChallengeClientNonceAt, 2 * kHandshakeNonceBytes,
              proof_.begin() + kProofClientNonceAt);
  const auto mac = proof_mac(room_key_, transcript, proof_);
  std::copy(mac.begin(), mac.end(), proof_.begin() + kProofMacAt);
  std::copy(challenge.begin(), challenge.end(), challenge_.begin());
  complete_ = true;
  return std::vector<std::uint8_t>(proof_.begin(), proof_.end());
}

const SessionKeys& ClientHandshake::keys() const {
  RHP_ASSERT(complete_, "ClientHandshake::keys() before a challenge was accepted");
  return keys_;
}

// ---- host ------------------------------------------------------------------

rhp::Expected<std::vector<std::uint8_t>> host_challenge(const RoomKey& room_key,
                                                        std::span<const std::uint8_t> knock,
                                                        PendingHandshake& out) {
  ensure_sodium();
  if (auto st = check_frame(knock, "knock", kKnockBytes, kKnockMagic); !st) return st.error();

  PendingHandshake pending;
  std::copy_n(knock.data() + kKnockNonceAt, kHandshakeNonceBytes, pending.client_nonce.begin());
  randombytes_buf(pending.host_nonce.data(), pending.host_nonce.size());

  std::array<std::uint8_t, crypto_kx_PUBLICKEYBYTES> host_pk{};
  std::array<std::uint8_t, crypto_kx_SECRETKEYBYTES> host_sk{};
  crypto_kx_keypair(host_pk.data(), host_sk.data());
  std::array<std::uint8_t, 32> kx_rx{};
  std::array<std::uint8_t, 32> kx_tx{};
  const int kx = crypto_kx_server_session_keys(kx_rx.data(), kx_tx.data(), host_pk.data(), host_sk.data(),
                                               knock.data() + kKnockKeyAt);
  sodium_memzero(host_sk.data(), host_sk.size());
  if (kx != 0) return rhp::fail("handshake: the knock carries an unusable key-exchange key");

  auto& c = pending.challenge;
  std::copy(kChallengeMagic.begin(), kChallengeMagic.end(), c.begin());
  c[4] = kHandshakeVersion;
  std::copy(pending.client_nonce.begin(), pending.client_nonce.end(), c.begin() + kChallengeClientNonceAt);
  std::copy(pending.host_nonce.begin(), pending.host_nonce.end(), c.begin() + kChallengeHostNonceAt);
  std::copy(host_pk.begin(), host_pk.end(), c.begin() + kChallengeKeyAt);
  const auto mac = challenge_mac(room_key, knock, c);
  std::copy(mac.begin(), mac.end(), c.begin() + kChallengeMacAt);

  pending.transcript_hash = transcript_hash(knock, c);
  pending.keys.rx = mix_session_key(room_key, kClientToHostLabel, kx_rx.data(), pending.transcript_hash);
  pending.keys.tx = mix_session_key(room_key, kHostToClientLabel, kx_tx.data(), pending.transcript_hash);
  sodium_memzero(kx_rx.data(), kx_rx.size());
  sodium_memzero(kx_tx.data(), kx_tx.size());

  out = pending;
  sodium_memzero(&pending, sizeof pending);
  return std::vector<std::uint8_t>(out.challenge.begin(), out.challenge.end());
}

rhp::Expected<SessionKeys> host_finish(const RoomKey& room_key, const PendingHandshake& pending,
                                       std::span<const std::uint8_t> proof) {
  ensure_sodium();
  if (auto st = check_frame(proof, "proof", kProofBytes, kProofMagic); !st) return st.error();
  if (!same_bytes(proof.subspan(kProofClientNonceAt, kHandshakeNonceBytes), pending.client_nonce) ||
      !same_bytes(proof.subspan(kProofHostNonceAt, kHandshakeNonceBytes), pending.host_nonce)) {
    return rhp::fail("handshake: the proof is for another handshake (nonces differ)");
  }
  const auto expected_mac = proof_mac(room_key, pending.transcript_hash, proof);
  if (crypto_verify_32(expected_mac.data(), proof.data() + kProofMacAt) != 0) {
    return rhp::fail("handshake: proof MAC does not match (wrong room code?)");
  }
  return pending.keys;
}

// ---- sealed channel --------------------------------------------------------

namespace {

std::array<std::uint8_t, crypto_aead_chacha20poly1305_ietf_NPUBBYTES> nonce_for(std::uint64_t counter) {
  std::array<std::uint8_t, crypto_aead_chacha20poly1305_ietf_NPUBBYTES> nonce{};
  for (std::size_t i = 0; i < kSealCounterBytes; ++i)
    nonce[i] = static_cast<std::uint8_t>(counter >> (8 * i));
  return nonce;
}

}  // namespace

SealedChannel::SealedChannel(const SessionKeys& keys) : keys_(keys) { ensure_sodium(); }

SealedChannel::~SealedChannel() { sodium_memzero(&keys_, sizeof keys_); }

SealedChannel::SealedChannel(SealedChannel&& other) noexcept { *this = std::move(other); }

SealedChannel& SealedChannel::operator=(SealedChannel&& other) noexcept {
  if (this != &other) {
    keys_ = other.keys_;
    tx_counter_ = other.tx_counter_;
    rx_newest_ = other.rx_newest_;
    rx_window_ = other.rx_window_;
    replays_refused_ = other.replays_refused_;
    forgeries_refused_ = other.forgeries_refused_;
    sodium_memzero(&other.keys_, sizeof other.keys_);
    other.tx_counter_ = 0;  // seal() asserts: the moved-to channel owns the counters now
  }
  return *this;
}

void SealedChannel::seal(std::span<const std::uint8_t> plain, std::vector<std::uint8_t>& out) {
  RHP_ASSERT(tx_counter_ != 0,
             "SealedChannel: seal() on a moved-from channel, or 2^64 messages under one key");
  const std::uint64_t counter = tx_counter_++;
  out.resize(kSealCounterBytes + plain.size() + kSealTagBytes);
  for (std::size_t i = 0; i < kSealCounterBytes; ++i) out[i] = static_cast<std::uint8_t>(counter >> (8 * i));
  const auto nonce = nonce_for(counter);
  unsigned long long written = 0;
  // The counter is the additional data as well as the nonce: it travels in clear.
  crypto_aead_chacha20poly1305_ietf_encrypt(out.data() + kSealCounterBytes, &written, plain.data(),
                                            plain.size(), out.data(), kSealCounterBytes, nullptr,
                                            nonce.data(), keys_.tx.data());
  RHP_ASSERT(written == plain.size() + kSealTagBytes, "SealedChannel: unexpected ciphertext size");
}

bool SealedChannel::seen(std::uint64_t counter) const {
  const std::uint64_t bit = counter % kReplayWindow;
  return (rx_window_[bit / 64] >> (bit % 64)) & 1u;
}

void SealedChannel::mark_seen(std::uint64_t counter) {
  if (counter > rx_newest_) {
    // Slots of the counters skipped over now stand for them, not for counters
    // a whole window older: clear them.
    if (counter - rx_newest_ >= kReplayWindow) {
      rx_window_.fill(0);
    } else {
      for (std::uint64_t c = rx_newest_ + 1; c < counter; ++c) {
        const std::uint64_t bit = c % kReplayWindow;
        rx_window_[bit / 64] &= ~(std::uint64_t{1} << (bit % 64));
      }
    }
    rx_newest_ = counter;
  }
  const std::uint64_t bit = counter % kReplayWindow;
  rx_window_[bit / 64] |= std::uint64_t{1} << (bit % 64);
}

rhp::Expected<std::span<const std::uint8_t>> SealedChannel::open(std::span<const std::uint8_t> sealed,
                                                                 std::vector<std::uint8_t>& plain_out) {
  plain_out.clear();
  if (sealed.size() < kSealOverhead) {
    ++forgeries_refused_;
    return rhp::fail("sealed message: " + std::to_string(sealed.size()) + " bytes, shorter than the " +
                     std::to_string(kSealOverhead) + "-byte overhead");
  }
  if (sealed.size() > kMaxSealedBytes) {
    ++forgeries_refused_;
    return rhp::fail("sealed message: " + std::to_string(sealed.size()) + " bytes, over the limit of " +
                     std::to_string(kMaxSealedBytes));
  }
  std::uint64_t counter = 0;
  for (std::size_t i = 0; i < kSealCounterBytes; ++i) counter |= std::uint64_t{sealed[i]} << (8 * i);
  if (counter == 0) {
    ++forgeries_refused_;
    return rhp::fail("sealed message: counter 0 is never sent");
  }
  // Replays are refused before the (costlier) decryption; the window itself
  // moves only after the tag verifies, so forgeries cannot push it along.
  if (rx_newest_ >= kReplayWindow && counter <= rx_newest_ - kReplayWindow) {
    ++replays_refused_;
    return rhp::fail("sealed message: counter " + std::to_string(counter) +
                     " is older than the replay window (newest " + std::to_string(rx_newest_) + ")");
  }
  if (counter <= rx_newest_ && seen(counter)) {
    ++replays_refused_;
    return rhp::fail("sealed message: replayed counter " + std::to_string(counter));
  }
  plain_out.resize(sealed.size() - kSealOverhead);
  const auto nonce = nonce_for(counter);
  unsigned long long written = 0;
  if (crypto_aead_chacha20poly1305_ietf_decrypt(plain_out.data(), &written, nullptr,
                                                sealed.data() + kSealCounterBytes,
                                                sealed.size() - kSealCounterBytes, sealed.data(),
                                                kSealCounterBytes, nonce.data(), keys_.rx.data()) != 0) {
    plain_out.clear();
    ++forgeries_refused_;
    return rhp::fail("sealed message: authentication failed (counter " + std::to_string(counter) + ")");
  }
  mark_seen(counter);
  return std::span<const std::uint8_t>(plain_out);
}

}  // namespace rhp::net
