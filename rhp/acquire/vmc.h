// rhp::acquire — decoding of the VMC protocol (OSC over UDP, as sent by webcam
// trackers such as XR Animator and VSeeFace) into BodyFrames. Pure decoding:
// the socket lives in game::app (VmcListener), because nothing in rhp/ opens one.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rhp/body/body_frame.h"
#include "rhp/body/humanoid.h"
#include "rhp/core/expected.h"

namespace rhp::acquire {

// Larger than any UDP payload (65507 bytes), so a real datagram is never refused for size.
inline constexpr std::size_t kMaxVmcDatagramBytes = 65536;
// VMC senders do not nest bundles; a few levels allow for relays that wrap them.
inline constexpr int kMaxVmcBundleDepth = 8;
// A full VMC frame is ~55 bones + root + ~60 blend shapes + OK + T; 1024 is ample.
inline constexpr int kMaxVmcMessagesPerDatagram = 1024;
// Unity bone names are at most ~25 characters ("RightLittleIntermediate").
inline constexpr std::size_t kMaxVmcBoneNameLength = 64;
// A bone not refreshed for this long is reported with confidence 0 (tracker lost it).
inline constexpr std::int64_t kStaleBoneUs = 500'000;

struct VmcCounters {
  std::uint64_t datagrams = 0;          // every datagram handed to on_datagram
  std::uint64_t malformed = 0;          // refused datagrams (framing, liblo, wrong type tags)
  std::uint64_t unknown_addresses = 0;  // messages whose address we do not use (blend shapes, ...)
  std::uint64_t unknown_bones = 0;      // Bone/Pos messages naming no humanoid bone
  std::uint64_t frames = 0;             // BodyFrames emitted
};

// The Unity HumanBodyBones name ("LeftUpperArm") of a bone, or nullopt. Unity's
// thumb Proximal/Intermediate/Distal are VRM's thumbMetacarpal/Proximal/Distal;
// every other Unity name is the VRM name with an upper-case first letter.
std::optional<body::Bone> bone_from_unity_name(std::string_view name);

// Unity (left-handed, +X right) → site frame (right-handed, +X the person's
// left): a mirror of X. Position (x, y, z) → (−x, y, z); a rotation conjugated
// by the mirror, quaternion (x, y, z, w) → (x, −y, −z, w). Applied to local
// transforms, so the composed world transforms are mirrored too.
glm::vec3 unity_to_site(glm::vec3 unity_position);
glm::quat unity_to_site(glm::quat unity_rotation);

// Turns VMC datagrams into BodyFrames. Keeps the latest local transform of the
// root and of every humanoid bone; each datagram that carried at least one
// /VMC/Ext/Bone/Pos gives one BodyFrame (at the datagram's end, not on
// /VMC/Ext/OK: senders put a whole frame into one bundle with its OK, so both
// give one frame per sender frame, and the datagram end also works for
// senders that omit OK or split a frame over several datagrams).
//
// Messages used: /VMC/Ext/Root/Pos (s f×7, extra floats allowed: VMC 2.1 adds
// scale and offset), /VMC/Ext/Bone/Pos (s f×7), /VMC/Ext/OK (any arguments),
// /VMC/Ext/T (f). Other addresses are ignored and counted.
class VmcDecoder {
 public:
  // `source` names the stream in error messages ("vmc: udp 39539").
  explicit VmcDecoder(std::string source = "vmc");

  // Decodes one datagram (an OSC message or bundle) received at `received_us`
  // (the source's clock) and appends at most one BodyFrame to `out`. A
  // malformed datagram (bad framing, a message liblo refuses, a wrong type tag
  // for a known address, non-finite numbers, too many messages) is refused
  // whole: the decoder's state is as before, nothing is appended, and the
  // message names the source, the datagram number, the byte offset and what is
  // wrong. liblo allocates per message it deserialises; the decoder itself
  // reuses its buffers.
  Status on_datagram(std::span<const std::uint8_t> bytes, std::int64_t received_us,
                     std::vector<body::BodyFrame>& out);

  const VmcCounters& counters() const { return counters_; }
  const std::string& source() const { return source_; }

 private:
  struct Local {
    glm::vec3 position{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    std::int64_t received_us = 0;
    bool received = false;
  };
  // Everything a datagram may change, so a refused datagram can be undone by
  // working on a copy (a few kilobytes; no allocation).
  struct State {
    Local root;
    std::array<Local, body::kBoneCount> bones{};
    std::uint64_t unknown_addresses = 0;
    std::uint64_t unknown_bones = 0;
    int messages = 0;
    bool had_bone = false;
  };

  Status walk(std::size_t begin, std::size_t end, int depth, State& state);
  Status message(std::size_t begin, std::size_t end, State& state);
  std::string where(std::size_t offset) const;
  void assemble(const State& state, std::int64_t received_us, body::BodyFrame& frame) const;

  std::string source_;
  VmcCounters counters_{};
  State state_{};
  State scratch_state_{};
  std::int64_t current_us_ = 0;        // received_us of the datagram being decoded
  std::vector<std::uint8_t> scratch_;  // a copy of the datagram that liblo may read
};

}  // namespace rhp::acquire
