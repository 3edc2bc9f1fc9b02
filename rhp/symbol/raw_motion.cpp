#include "rhp/symbol/raw_motion.h"

#include <cmath>
#include <string>

namespace rhp::symbol {

using body::BodyPart;
using body::Bone;

namespace {

constexpr std::array<Bone, 2> kHeadBones = {Bone::neck, Bone::head};
constexpr std::array<Bone, 2> kTorsoBones = {Bone::spine, Bone::chest};
constexpr std::array<Bone, 2> kLeftArmBones = {Bone::left_upper_arm, Bone::left_lower_arm};
constexpr std::array<Bone, 2> kRightArmBones = {Bone::right_upper_arm, Bone::right_lower_arm};
constexpr std::array<Bone, 2> kLeftLegBones = {Bone::left_upper_leg, Bone::left_lower_leg};
constexpr std::array<Bone, 2> kRightLegBones = {Bone::right_upper_leg, Bone::right_lower_leg};

// The bones of `parts`, in bone order (kAll is). No allocation.
FixedVector<Bone, kMaxRawBones> raw_bones(body::PartMask parts) {
  FixedVector<Bone, kMaxRawBones> out;
  const body::BoneMask mask = body::bones_of(parts);
  constexpr std::array<Bone, kMaxRawBones> kAll = {Bone::spine,
                                                   Bone::chest,
                                                   Bone::neck,
                                                   Bone::head,
                                                   Bone::left_upper_leg,
                                                   Bone::left_lower_leg,
                                                   Bone::right_upper_leg,
                                                   Bone::right_lower_leg,
                                                   Bone::left_upper_arm,
                                                   Bone::left_lower_arm,
                                                   Bone::right_upper_arm,
                                                   Bone::right_lower_arm};
  for (Bone b : kAll) {
    if ((mask & body::bone_bit(b)) != 0) (void)out.push_back(b);
  }
  return out;
}

// ---- Smallest three ----------------------------------------------------------

struct Code {
  std::uint32_t index = 0;  // the dropped component: 0 w, 1 x, 2 y, 3 z
  std::array<std::int32_t, 3> v{};
  bool operator==(const Code&) const = default;
};

std::int32_t max_value(int bits) { return (std::int32_t{1} << (bits - 1)) - 1; }
double scale(int bits) { return static_cast<double>(max_value(bits)) * std::sqrt(2.0); }

std::array<double, 4> normalised(const glm::quat& q) {
  std::array<double, 4> c = {q.w, q.x, q.y, q.z};
  const double n = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]);
  for (double& x : c) x /= n;
  return c;
}

// The three kept components of unit `c` with `index` dropped, signed so the
// dropped one is positive.
Code quantise_dropping(const std::array<double, 4>& c, std::uint32_t index, int bits) {
  Code code;
  code.index = index;
  const double sign = c[index] < 0.0 ? -1.0 : 1.0;
  const double s = scale(bits);
  const std::int32_t m = max_value(bits);
  int k = 0;
  for (std::uint32_t i = 0; i < 4; ++i) {
    if (i == index) continue;
    const auto v = static_cast<std::int32_t>(std::lround(sign * c[i] * s));
    code.v[k++] = v > m ? m : (v < -m ? -m : v);
  }
  return code;
}

// Normalises in double (so the decoder's canonical check, which runs this on
// the decoded float quaternion, sees what any encoder sees) and quantises,
// dropping the largest component (ties: the first).
Code quantise(const glm::quat& q, int bits) {
  const std::array<double, 4> c = normalised(q);
  std::uint32_t index = 0;
  for (std::uint32_t i = 1; i < 4; ++i) {
    if (std::fabs(c[i]) > std::fabs(c[index])) index = i;
  }
  return quantise_dropping(c, index, bits);
}

// Components whose squares sum over 1 are refused before this is called; the
// clamp only absorbs rounding at exactly 1.
glm::quat dequantise(const Code& code, int bits) {
  const double s = scale(bits);
  std::array<double, 4> c{};
  double sum = 0.0;
  int k = 0;
  for (std::uint32_t i = 0; i < 4; ++i) {
    if (i == code.index) continue;
    c[i] = static_cast<double>(code.v[k++]) / s;
    sum += c[i] * c[i];
  }
  c[code.index] = std::sqrt(sum < 1.0 ? 1.0 - sum : 0.0);
  return glm::quat(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]),
                   static_cast<float>(c[3]));
}

// The canonical test: a code is canonical when the encoding of its decoded
// rotation is itself, i.e. the reconstructed component really is the largest.
bool canonical(const Code& code, int bits) {
  std::int64_t sum = 0;
  for (std::int32_t v : code.v) sum += std::int64_t{v} * v;
  const std::int64_t m = max_value(bits);
  return sum <= 2 * m * m && quantise(dequantise(code, bits), bits) == code;
}

// The encoder's output, always canonical: of the codes whose components are
// each the floor or the ceiling of the exact scaled value, for the largest
// component's index and for the one requantising the rounded code picks, the
// canonical one nearest `q`. Searching rather than rounding matters twice.
// Rounding each component alone ignores that the dropped one is rebuilt from
// the other three (the joint choice lowers the measured worst case from 0.235°
// to 0.20° at 10 bits). And near a tie between the two largest components,
// rounding the kept one up shrinks the rebuilt one below it (0.700 and 0.700
// store as 0.70017 and rebuild as 0.69983), so the rounded code is not
// canonical and requantising only swaps the two back and forth. The code with
// every component rounded toward zero is always canonical: the rebuilt
// component only grows and the others only shrink.
Code canonical_code(const glm::quat& q, int bits) {
  const Code first = quantise(q, bits);
  const std::array<double, 4> c = normalised(q);
  const std::uint32_t indices[2] = {first.index, quantise(dequantise(first, bits), bits).index};
  const std::int32_t m = max_value(bits);
  const double s = scale(bits);
  Code best;
  double best_dot = -1.0;
  for (int n = 0; n < 2; ++n) {
    const std::uint32_t index = indices[n];
    if (n == 1 && index == indices[0]) break;
    const double sign = c[index] < 0.0 ? -1.0 : 1.0;
    std::array<std::int32_t, 3> floor{};
    int k = 0;
    for (std::uint32_t i = 0; i < 4; ++i) {
      if (i != index) floor[k++] = static_cast<std::int32_t>(std::floor(sign * c[i] * s));
    }
    for (int d = 0; d < 8; ++d) {
      Code cand;
      cand.index = index;
      bool in_range = true;
      std::int64_t sum = 0;
      for (int j = 0; j < 3; ++j) {
        cand.v[j] = floor[j] + ((d >> j) & 1);
        in_range = in_range && cand.v[j] >= -m && cand.v[j] <= m;
        sum += std::int64_t{cand.v[j]} * cand.v[j];
      }
      if (!in_range || sum > 2 * std::int64_t{m} * m) continue;
      const std::array<double, 4> r = normalised(dequantise(cand, bits));
      const double dot = std::fabs(c[0] * r[0] + c[1] * r[1] + c[2] * r[2] + c[3] * r[3]);
      // The canonical test is the dearer half, so only for a better candidate.
      if (dot > best_dot && canonical(cand, bits)) {
        best_dot = dot;
        best = cand;
      }
    }
  }
  RHP_ASSERT(best_dot >= 0.0, "raw motion: no canonical smallest-three code near a rotation");
  return best;
}

int bits_per_bone(int component_bits) { return 2 + 3 * component_bits; }

class BitWriter {
 public:
  explicit BitWriter(BinaryWriter& w) : w_(w) {}
  void put(std::uint32_t value, int bits) {
    acc_ |= std::uint64_t{value & ((1u << bits) - 1u)} << used_;
    used_ += bits;
    while (used_ >= 8) {
      w_.u8(static_cast<std::uint8_t>(acc_));
      acc_ >>= 8;
      used_ -= 8;
    }
  }
  void flush() {
    if (used_ > 0) w_.u8(static_cast<std::uint8_t>(acc_));
    acc_ = 0;
    used_ = 0;
  }

 private:
  BinaryWriter& w_;
  std::uint64_t acc_ = 0;
  int used_ = 0;
};

class BitReader {
 public:
  explicit BitReader(std::span<const std::uint8_t> data) : data_(data) {}
  // The caller has checked the size: reads never run past the end.
  std::uint32_t get(int bits) {
    std::uint32_t v = 0;
    for (int i = 0; i < bits; ++i, ++pos_) {
      const std::uint32_t bit = (data_[pos_ / 8] >> (pos_ % 8)) & 1u;
      v |= bit << i;
    }
    return v;
  }
  std::size_t byte() const { return pos_ / 8; }
  std::size_t bit_position() const { return pos_; }

 private:
  std::span<const std::uint8_t> data_;
  std::size_t pos_ = 0;
};

std::int32_t sign_extend(std::uint32_t v, int bits) {
  const std::uint32_t sign = 1u << (bits - 1);
  return static_cast<std::int32_t>(v ^ sign) - static_cast<std::int32_t>(sign);
}

Error refuse(std::size_t offset, const std::string& reason) {
  return fail("raw motion message: " + reason + " at byte " + std::to_string(offset));
}

// ---- Geometry ------------------------------------------------------------------

constexpr float kMinSegmentMetres = 0.001f;

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

bool seen(const body::BodyFrame& f, body::Joint j) { return f[j].confidence > 0.0f && finite(f[j].position); }

// The minimal-twist rotation taking unit `from` to unit `to`. Opposite
// directions have no unique swing: the half turn is taken about an axis
// perpendicular to `from` (the one nearest the X axis, else Y).
glm::quat swing(const glm::vec3& from, const glm::vec3& to) {
  const float d = glm::dot(from, to);
  if (d < -1.0f + 1e-6f) {
    const glm::vec3 other =
        std::fabs(from.x) < 0.9f ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    const glm::vec3 axis = glm::normalize(glm::cross(from, other));
    return glm::quat(0.0f, axis.x, axis.y, axis.z);
  }
  const glm::vec3 a = glm::cross(from, to);
  return glm::normalize(glm::quat(1.0f + d, a.x, a.y, a.z));
}

// The half rotation of a swing (w >= 0): same axis, half the angle.
glm::quat half(const glm::quat& q) { return glm::normalize(glm::quat(q.w + 1.0f, q.x, q.y, q.z)); }

// The direction of `v` (already in the parent's frame); false when too short to tell.
bool direction(const glm::vec3& v, glm::vec3& out) {
  const float len = glm::length(v);
  // Two finite joints far apart can still overflow the length: refuse that too.
  if (!(len >= kMinSegmentMetres) || !std::isfinite(len)) return false;
  out = v / len;
  return true;
}

glm::vec3 rest_direction(const body::Skeleton& s, Bone child) {
  const glm::vec3 off = s.rest_offset[body::index(child)];
  const float len = glm::length(off);
  RHP_ASSERT(len > 1e-6f, "RawPartEncoder: the skeleton has a zero-length bone");
  return off / len;
}

}  // namespace

std::span<const Bone> raw_bones_of(BodyPart p) {
  switch (p) {
    case BodyPart::head:
      return kHeadBones;
    case BodyPart::torso:
      return kTorsoBones;
    case BodyPart::left_arm:
      return kLeftArmBones;
    case BodyPart::right_arm:
      return kRightArmBones;
    case BodyPart::left_leg:
      return kLeftLegBones;
    case BodyPart::right_leg:
      return kRightLegBones;
    case BodyPart::left_hand:
    case BodyPart::right_hand:
      return {};
  }
  return {};
}

std::size_t raw_bone_count(body::PartMask parts) {
  std::size_t n = 0;
  for (int i = 0; i < body::kBodyPartCount; ++i) {
    const auto p = static_cast<BodyPart>(i);
    if (parts.contains(p)) n += raw_bones_of(p).size();
  }
  return n;
}

int raw_component_bits(std::size_t bone_count) {
  const std::size_t fine =
      kRawHeaderBytes + (bone_count * static_cast<std::size_t>(bits_per_bone(kRawFineBits)) + 7) / 8;
  return fine <= kRawCommandBytes ? kRawFineBits : kRawCoarseBits;
}

std::size_t raw_message_size(body::PartMask parts) {
  const std::size_t n = raw_bone_count(parts);
  const auto per_bone = static_cast<std::size_t>(bits_per_bone(raw_component_bits(n)));
  return kRawHeaderBytes + (n * per_bone + 7) / 8;
}

void encode_raw(const RawPartFrame& frame, BinaryWriter& w) {
  RHP_ASSERT(frame.parts.without(kRawEncodableParts).empty(),
             "encode_raw: a part that carries no raw rotations");
  const auto bones = raw_bones(frame.parts);
  RHP_ASSERT(bones.size() == frame.bones.size(), "encode_raw: the bones do not match the parts");
  const int bits = raw_component_bits(bones.size());
  w.u8(kRawMotionVersion);
  w.u8(static_cast<std::uint8_t>(frame.parts.bits()));
  BitWriter bw(w);
  for (std::size_t i = 0; i < bones.size(); ++i) {
    const RawBoneRotation& r = frame.bones[i];
    RHP_ASSERT(r.bone == bones[i], "encode_raw: the bones are not the parts' bones in bone order");
    const glm::quat& q = r.rotation;
    RHP_ASSERT(std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z),
               "encode_raw: a non-finite rotation");
    RHP_ASSERT(glm::dot(q, q) > 1e-12f, "encode_raw: a zero rotation");
    const Code code = canonical_code(q, bits);
    bw.put(code.index, 2);
    for (std::int32_t v : code.v) bw.put(static_cast<std::uint32_t>(v), bits);
  }
  bw.flush();
}

Status decode_raw(std::span<const std::uint8_t> data, RawPartFrame& out) {
  out.parts = {};
  out.bones.clear();
  if (data.size() < kRawHeaderBytes) {
    return refuse(data.size(), "truncated: needs the 2 header bytes, has " + std::to_string(data.size()));
  }
  if (data[0] != kRawMotionVersion) {
    return refuse(0, "version " + std::to_string(data[0]) + " is not the supported " +
                         std::to_string(kRawMotionVersion));
  }
  const body::PartMask parts(data[1]);
  const body::PartMask stray = parts.without(kRawEncodableParts);
  if (!stray.empty())
    return refuse(1, "part mask has " + body::to_string(stray) + ", parts that carry no raw rotations");
  const std::size_t size = raw_message_size(parts);
  if (data.size() < size) {
    return refuse(data.size(), "truncated: " + body::to_string(parts) + " need " + std::to_string(size) +
                                   " bytes, has " + std::to_string(data.size()));
  }
  if (data.size() > size) return refuse(size, std::to_string(data.size() - size) + " trailing bytes");

  const auto bones = raw_bones(parts);
  const int bits = raw_component_bits(bones.size());
  const std::int32_t m = max_value(bits);
  const auto body_bytes = data.subspan(kRawHeaderBytes);
  BitReader br(body_bytes);
  FixedVector<RawBoneRotation, kMaxRawBones> decoded;
  for (Bone bone : bones) {
    const std::size_t at = kRawHeaderBytes + br.byte();
    const std::string name(body::vrm_name(bone));
    Code code;
    code.index = br.get(2);
    std::int64_t sum = 0;
    for (std::int32_t& v : code.v) {
      v = sign_extend(br.get(bits), bits);
      if (v < -m) {
        return refuse(at, name + ": component " + std::to_string(v) + " is outside -" + std::to_string(m) +
                              ".." + std::to_string(m));
      }
      sum += std::int64_t{v} * v;
    }
    // sum / (2 m^2) is the squared length of the three components, exactly.
    if (sum > 2 * std::int64_t{m} * m) return refuse(at, name + ": components square to more than 1");
    if (!canonical(code, bits)) {
      return refuse(at, name + ": non-canonical rotation (the dropped component " +
                            std::to_string(code.index) + " is not the one an encoder drops)");
    }
    (void)decoded.push_back({bone, dequantise(code, bits)});
  }
  const std::size_t used = br.bit_position();
  for (std::size_t bit = used; bit < body_bytes.size() * 8; ++bit) {
    if (((body_bytes[bit / 8] >> (bit % 8)) & 1u) != 0) {
      return refuse(kRawHeaderBytes + bit / 8, "padding bits are not zero");
    }
  }
  out.parts = parts;
  out.bones = decoded;
  return {};
}

void apply_raw(const RawPartFrame& frame, body::Pose& pose) {
  for (const RawBoneRotation& r : frame.bones) pose[r.bone] = r.rotation;
}

// ---- RawPartEncoder ---------------------------------------------------------------

RawPartEncoder::RawPartEncoder(const body::Skeleton& skeleton) : skeleton_(skeleton) {
  // The directions used by estimate(): checked once here.
  for (Bone b :
       {Bone::upper_chest, Bone::left_lower_leg, Bone::left_foot, Bone::right_lower_leg, Bone::right_foot,
        Bone::left_lower_arm, Bone::left_hand, Bone::right_lower_arm, Bone::right_hand}) {
    (void)rest_direction(skeleton_, b);
  }
}

void RawPartEncoder::estimate(const body::BodyFrame& f) {
  using body::Joint;
  const auto& off = skeleton_.rest_offset;
  auto o = [&](Bone b) { return off[body::index(b)]; };
  auto rot = [&](Bone b) -> glm::quat& { return pose_[b]; };

  // Trunk: chest → head at rest, in the chest's frame (upper_chest and neck at identity).
  const bool torso_seen = seen(f, Joint::torso);
  glm::vec3 dir;
  if (torso_seen && seen(f, Joint::head) &&
      direction(f[Joint::head].position - f[Joint::torso].position, dir)) {
    const glm::vec3 rest = glm::normalize(o(Bone::upper_chest) + o(Bone::neck) + o(Bone::head));
    const glm::quat lean_half = half(swing(rest, dir));
    rot(Bone::spine) = lean_half;
    rot(Bone::chest) = lean_half;
  }
  const glm::quat spine = rot(Bone::spine);
  const glm::quat chest_model = spine * rot(Bone::chest);  // hips at identity

  // Head: facing, in the upper chest's frame (upper_chest at identity).
  if (f.facing_confidence > 0.0f && finite(f.facing) &&
      direction(glm::conjugate(chest_model) * f.facing, dir)) {
    const glm::quat turn_half = half(swing(glm::vec3(0.0f, 0.0f, 1.0f), dir));
    rot(Bone::neck) = turn_half;
    rot(Bone::head) = turn_half;
  } else {
    rot(Bone::neck) = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
    rot(Bone::head) = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  }

  if (!torso_seen) return;  // hips and shoulders are estimated from the torso
  const glm::vec3 torso = f[Joint::torso].position;
  const glm::vec3 hips = torso - (o(Bone::spine) + spine * o(Bone::chest));

  struct Limb {
    Bone upper, lower, end;  // end: the bone whose origin is the distal joint
    Joint middle, tip;
  };
  const Limb legs[2] = {
      {Bone::left_upper_leg, Bone::left_lower_leg, Bone::left_foot, Joint::left_knee, Joint::left_foot},
      {Bone::right_upper_leg, Bone::right_lower_leg, Bone::right_foot, Joint::right_knee, Joint::right_foot}};
  const Limb arms[2] = {
      {Bone::left_upper_arm, Bone::left_lower_arm, Bone::left_hand, Joint::left_elbow, Joint::left_hand},
      {Bone::right_upper_arm, Bone::right_lower_arm, Bone::right_hand, Joint::right_elbow,
       Joint::right_hand}};

  auto solve = [&](const Limb& limb, const glm::vec3& root, const glm::quat& parent_model) {
    if (!seen(f, limb.middle)) return;
    const glm::vec3 mid = f[limb.middle].position;
    if (direction(glm::conjugate(parent_model) * (mid - root), dir)) {
      rot(limb.upper) = swing(rest_direction(skeleton_, limb.lower), dir);
    }
    if (!seen(f, limb.tip)) return;
    const glm::quat upper_model = parent_model * rot(limb.upper);
    if (direction(glm::conjugate(upper_model) * (f[limb.tip].position - mid), dir)) {
      rot(limb.lower) = swing(rest_direction(skeleton_, limb.end), dir);
    }
  };
  const glm::quat identity(1.0f, 0.0f, 0.0f, 0.0f);
  for (const Limb& leg : legs) solve(leg, hips + o(leg.upper), identity);
  for (const Limb& arm : arms) {
    const Bone shoulder = arm.upper == Bone::left_upper_arm ? Bone::left_shoulder : Bone::right_shoulder;
    const glm::vec3 root = torso + chest_model * (o(Bone::upper_chest) + o(shoulder) + o(arm.upper));
    solve(arm, root, chest_model);
  }
}

void RawPartEncoder::encode(const body::BodyFrame& frame, body::PartMask parts, RawPartFrame& out) {
  estimate(frame);
  out.parts = parts & kRawEncodableParts;
  out.bones.clear();
  for (Bone b : raw_bones(out.parts)) (void)out.bones.push_back({b, pose_[b]});
}

// ---- Rate ---------------------------------------------------------------------------

bool raw_due(const Situation& situation, std::int64_t tick) {
  const int divisor = situation.raw_rate_divisor();
  RHP_ASSERT(divisor >= 1 && divisor <= kMaxRawRateDivisor, "raw_due: a situation with a bad rate divisor");
  return tick % divisor == 0;
}

std::span<const std::uint8_t> RawPartStream::update(const Situation& situation, std::int64_t tick,
                                                    const body::BodyFrame& frame) {
  bytes_.clear();
  const body::PartMask parts = situation.raw_parts() & kRawEncodableParts;
  if (parts.empty() || !raw_due(situation, tick)) return {};
  encoder_.encode(frame, parts, frame_);
  BinaryWriter w(bytes_);
  encode_raw(frame_, w);
  return bytes_;
}

}  // namespace rhp::symbol
