#include "rhp/acquire/vmc.h"

#include <lo/lo.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <type_traits>

namespace rhp::acquire {
namespace {

using body::Bone;

constexpr std::string_view kBonePos = "/VMC/Ext/Bone/Pos";
constexpr std::string_view kRootPos = "/VMC/Ext/Root/Pos";
constexpr std::string_view kOk = "/VMC/Ext/OK";
constexpr std::string_view kTime = "/VMC/Ext/T";
constexpr char kBundleTag[8] = {'#', 'b', 'u', 'n', 'd', 'l', 'e', '\0'};
constexpr std::size_t kBundleHeaderBytes = 16;  // "#bundle\0" + 64-bit timetag
// Type tag strings are quoted in messages; a pathological one is shortened.
constexpr std::size_t kMaxQuotedTypes = 24;

struct UnityThumb {
  std::string_view name;
  Bone bone;
};
// Unity counts three thumb bones from the hand as Proximal/Intermediate/Distal;
// VRM 1.0 calls the same three Metacarpal/Proximal/Distal.
constexpr std::array<UnityThumb, 6> kUnityThumbs = {{
    {"LeftThumbProximal", Bone::left_thumb_metacarpal},
    {"LeftThumbIntermediate", Bone::left_thumb_proximal},
    {"LeftThumbDistal", Bone::left_thumb_distal},
    {"RightThumbProximal", Bone::right_thumb_metacarpal},
    {"RightThumbIntermediate", Bone::right_thumb_proximal},
    {"RightThumbDistal", Bone::right_thumb_distal},
}};

bool is_thumb(Bone b) {
  return b == Bone::left_thumb_metacarpal || b == Bone::left_thumb_proximal || b == Bone::left_thumb_distal ||
         b == Bone::right_thumb_metacarpal || b == Bone::right_thumb_proximal ||
         b == Bone::right_thumb_distal;
}

std::uint32_t read_be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

std::string liblo_error_text(int code) {
  switch (code) {
    case LO_ESIZE:
      return "size is not a multiple of 4 or is too small";
    case LO_EINVALIDPATH:
      return "address is not a terminated, padded string";
    case LO_EINVALIDTYPE:
      return "type tag string is not a terminated, padded string starting with ','";
    case LO_EBADTYPE:
      return "unknown type tag";
    case LO_EINVALIDARG:
      return "an argument runs past the end of the message";
    case LO_ETERM:
      return "a string argument is not terminated";
    case LO_EPAD:
      return "a string argument is not padded with zeros";
    case LO_ENOTYPE:
      return "no type tag string";
    case LO_EALLOC:
      return "out of memory";
    default:
      return "error " + std::to_string(code);
  }
}

std::string quote_types(const char* types) {
  std::string t = types != nullptr ? types : "";
  if (t.size() > kMaxQuotedTypes) t = t.substr(0, kMaxQuotedTypes) + "...";
  return "'" + t + "'";
}

struct MessageFree {
  void operator()(lo_message m) const { lo_message_free(m); }
};
using MessagePtr = std::unique_ptr<std::remove_pointer_t<lo_message>, MessageFree>;

}  // namespace

std::optional<Bone> bone_from_unity_name(std::string_view name) {
  for (const auto& t : kUnityThumbs) {
    if (name == t.name) return t.bone;
  }
  if (name.empty() || name.size() > kMaxVmcBoneNameLength || name[0] < 'A' || name[0] > 'Z')
    return std::nullopt;
  std::array<char, kMaxVmcBoneNameLength> vrm{};
  std::copy(name.begin(), name.end(), vrm.begin());
  vrm[0] = static_cast<char>(vrm[0] - 'A' + 'a');
  const auto bone = body::bone_from_vrm_name(std::string_view(vrm.data(), name.size()));
  // "LeftThumbMetacarpal" is no Unity name, and Unity's "...ThumbProximal" was matched above.
  if (!bone || is_thumb(*bone)) return std::nullopt;
  return bone;
}

glm::vec3 unity_to_site(glm::vec3 p) { return {-p.x, p.y, p.z}; }
glm::quat unity_to_site(glm::quat q) { return glm::quat(q.w, q.x, -q.y, -q.z); }

VmcDecoder::VmcDecoder(std::string source) : source_(std::move(source)) {
  scratch_.reserve(kMaxVmcDatagramBytes);
}

std::string VmcDecoder::where(std::size_t offset) const {
  return source_ + ": datagram " + std::to_string(counters_.datagrams) + ", byte " + std::to_string(offset) +
         ": ";
}

Status VmcDecoder::on_datagram(std::span<const std::uint8_t> bytes, std::int64_t received_us,
                               std::vector<body::BodyFrame>& out) {
  ++counters_.datagrams;
  if (bytes.size() > kMaxVmcDatagramBytes) {
    ++counters_.malformed;
    return fail(where(0) + std::to_string(bytes.size()) + " bytes exceed the limit of " +
                std::to_string(kMaxVmcDatagramBytes));
  }
  // liblo's deserialiser takes a non-const pointer; it gets our copy, never the caller's bytes.
  scratch_.assign(bytes.begin(), bytes.end());
  scratch_state_ = state_;
  scratch_state_.messages = 0;
  scratch_state_.had_bone = false;
  scratch_state_.unknown_addresses = 0;
  scratch_state_.unknown_bones = 0;
  current_us_ = received_us;
  if (Status st = walk(0, scratch_.size(), 0, scratch_state_); !st.ok()) {
    ++counters_.malformed;
    return st;
  }
  state_ = scratch_state_;
  counters_.unknown_addresses += state_.unknown_addresses;
  counters_.unknown_bones += state_.unknown_bones;
  if (state_.had_bone) {
    body::BodyFrame& frame = out.emplace_back();
    assemble(state_, received_us, frame);
    ++counters_.frames;
  }
  return {};
}

Status VmcDecoder::walk(std::size_t begin, std::size_t end, int depth, State& state) {
  const std::size_t size = end - begin;
  if (size == 0) return fail(where(begin) + "empty packet");
  if (size >= sizeof kBundleTag && std::memcmp(scratch_.data() + begin, kBundleTag, sizeof kBundleTag) == 0) {
    if (depth + 1 > kMaxVmcBundleDepth) {
      return fail(where(begin) + "bundles nested deeper than " + std::to_string(kMaxVmcBundleDepth) +
                  " levels");
    }
    if (size < kBundleHeaderBytes) {
      return fail(where(begin) + "bundle header truncated (" + std::to_string(size) + " bytes, need " +
                  std::to_string(kBundleHeaderBytes) + ")");
    }
    // The timetag is ignored: VMC senders stamp "immediately" and we stamp on arrival.
    std::size_t pos = begin + kBundleHeaderBytes;
    while (pos < end) {
      if (end - pos < 4) {
        return fail(where(pos) + "bundle element size truncated (" + std::to_string(end - pos) +
                    " bytes left)");
      }
      const std::uint32_t element = read_be32(scratch_.data() + pos);
      if (element == 0 || element % 4 != 0 || element > 0x7fffffffu) {
        return fail(where(pos) + "bundle element size " + std::to_string(element) +
                    " is not a positive multiple of 4");
      }
      if (element > end - pos - 4) {
        return fail(where(pos) + "bundle element size " + std::to_string(element) + " exceeds the " +
                    std::to_string(end - pos - 4) + " bytes left in the bundle");
      }
      if (Status st = walk(pos + 4, pos + 4 + element, depth + 1, state); !st.ok()) return st;
      pos += 4 + element;
    }
    return {};
  }
  return message(begin, end, state);
}

Status VmcDecoder::message(std::size_t begin, std::size_t end, State& state) {
  if (++state.messages > kMaxVmcMessagesPerDatagram) {
    return fail(where(begin) + "more than " + std::to_string(kMaxVmcMessagesPerDatagram) +
                " messages in one datagram");
  }
  const std::size_t size = end - begin;
  if (scratch_[begin] != '/') {
    return fail(where(begin) + "neither an OSC message (address starting with '/') nor a bundle ('#bundle')");
  }
  if (size % 4 != 0)
    return fail(where(begin) + "message size " + std::to_string(size) + " is not a multiple of 4");
  int result = 0;
  const MessagePtr m(lo_message_deserialise(scratch_.data() + begin, size, &result));
  if (!m) return fail(where(begin) + "liblo refuses the message: " + liblo_error_text(result));

  // liblo has checked that the address is terminated within the message.
  const char* path = reinterpret_cast<const char*>(scratch_.data() + begin);
  const std::string_view address(path, strnlen(path, size));
  const char* types_c = lo_message_get_types(m.get());
  const std::string_view types = types_c != nullptr ? std::string_view(types_c) : std::string_view();
  lo_arg** argv = lo_message_get_argv(m.get());

  const bool bone_pos = address == kBonePos;
  if (bone_pos || address == kRootPos) {
    // Bone/Pos is exactly s f×7; Root/Pos may carry more floats (VMC 2.1: scale, offset).
    const bool types_ok =
        bone_pos ? types == "sfffffff"
                 : types.size() >= 8 && types[0] == 's' &&
                       std::all_of(types.begin() + 1, types.end(), [](char c) { return c == 'f'; });
    if (!types_ok) {
      return fail(where(begin) + std::string(address) + " wants type tags " +
                  (bone_pos ? "'sfffffff'" : "'sfffffff' (+ more f)") + ", got " + quote_types(types_c));
    }
    std::array<float, 7> v{};
    for (int i = 0; i < 7; ++i) {
      // liblo packs arguments at 4-byte offsets, but lo_arg (it holds doubles)
      // wants 8: read the bytes rather than the union member.
      std::memcpy(&v[i], argv[i + 1], sizeof(float));
      if (!std::isfinite(v[i])) {
        return fail(where(begin) + std::string(address) + " argument " + std::to_string(i + 1) +
                    " is not finite");
      }
    }
    const glm::quat unity_rotation(v[6], v[3], v[4], v[5]);
    const float length = glm::length(unity_rotation);
    if (length < 1e-3f) {
      return fail(where(begin) + std::string(address) + " rotation is no quaternion (length " +
                  std::to_string(length) + ")");
    }
    Local local;
    local.position = unity_to_site(glm::vec3(v[0], v[1], v[2]));
    local.rotation = unity_to_site(unity_rotation / length);
    local.received_us = current_us_;
    local.received = true;
    if (!bone_pos) {
      state.root = local;
      return {};
    }
    const char* name = reinterpret_cast<const char*>(argv[0]);
    const auto bone = bone_from_unity_name(std::string_view(name, strnlen(name, kMaxVmcBoneNameLength + 1)));
    if (!bone) {
      ++state.unknown_bones;
      return {};
    }
    state.bones[body::index(*bone)] = local;
    state.had_bone = true;
    return {};
  }
  if (address == kTime) {
    if (types != "f")
      return fail(where(begin) + "/VMC/Ext/T wants type tag 'f', got " + quote_types(types_c));
    return {};
  }
  if (address == kOk) return {};  // its arguments (loaded, calibration state) vary by version
  ++state.unknown_addresses;
  return {};
}

void VmcDecoder::assemble(const State& state, std::int64_t received_us, body::BodyFrame& frame) const {
  struct World {
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 position{0.0f};
  };
  World root;
  if (state.root.received) root = {state.root.rotation, state.root.position};
  std::array<World, body::kBoneCount> world{};
  // Parents precede children, so one forward pass composes. A bone's parent is
  // its nearest received ancestor: VMC gives each transform relative to its
  // real transform parent, and an avatar without (say) upperChest has neck
  // under chest.
  for (int i = 0; i < body::kBoneCount; ++i) {
    const Local& local = state.bones[i];
    if (!local.received) continue;
    World parent = root;
    for (auto p = body::parent(static_cast<Bone>(i)); p; p = body::parent(*p)) {
      if (state.bones[body::index(*p)].received) {
        parent = world[body::index(*p)];
        break;
      }
    }
    world[i].rotation = parent.rotation * local.rotation;
    world[i].position = parent.position + parent.rotation * local.position;
  }
  const auto fresh = [&](Bone b) {
    const Local& l = state.bones[body::index(b)];
    return l.received && received_us - l.received_us <= kStaleBoneUs;
  };
  const auto set = [&](body::Joint j, Bone b) {
    if (!state.bones[body::index(b)].received) return;
    frame[j].position = world[body::index(b)].position;
    frame[j].confidence = fresh(b) ? 1.0f : 0.0f;
  };
  frame.timestamp_us = received_us;
  using body::Joint;
  set(Joint::head, Bone::head);
  for (Bone b : {Bone::chest, Bone::spine, Bone::hips}) {
    if (state.bones[body::index(b)].received) {
      set(Joint::torso, b);
      break;
    }
  }
  set(Joint::left_hand, Bone::left_hand);
  set(Joint::right_hand, Bone::right_hand);
  set(Joint::left_elbow, Bone::left_lower_arm);
  set(Joint::right_elbow, Bone::right_lower_arm);
  set(Joint::left_knee, Bone::left_lower_leg);
  set(Joint::right_knee, Bone::right_lower_leg);
  set(Joint::left_foot, Bone::left_foot);
  set(Joint::right_foot, Bone::right_foot);
  if (state.bones[body::index(Bone::head)].received) {
    frame.facing = glm::normalize(world[body::index(Bone::head)].rotation * glm::vec3(0.0f, 0.0f, 1.0f));
    frame.facing_confidence = fresh(Bone::head) ? 1.0f : 0.0f;
  }
}

}  // namespace rhp::acquire
