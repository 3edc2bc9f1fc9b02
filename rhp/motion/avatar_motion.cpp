#include "rhp/motion/avatar_motion.h"

#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <optional>

#include "rhp/motion/aim.h"

namespace rhp::motion {
namespace {

// A participant this close to the aiming joint gives no direction to point in.
constexpr float kMinTargetDistance = 1e-3f;
// The elbow bends for a target inside this share of the arm's reach; beyond,
// the authored arm only turns (pointing at someone across the room).
constexpr float kReachShare = 0.98f;
// A straight arm folds forward, toward the figure's front (+Z).
constexpr glm::vec3 kFront(0.0f, 0.0f, 1.0f);

using Transforms = std::array<body::ModelTransform, body::kBoneCount>;

// The tip of a chain: one bone length past the tip bone's origin, along it.
glm::vec3 tip_point(const body::Skeleton& skeleton, const Transforms& xf, body::Bone tip) {
  const body::ModelTransform& t = xf[body::index(tip)];
  return t.translation + t.rotation * skeleton.rest_offset[body::index(tip)];
}

const glm::quat& parent_rotation(const Transforms& xf, body::Bone b) {
  static constexpr glm::quat kIdentity(1.0f, 0.0f, 0.0f, 0.0f);
  const auto p = body::parent(b);
  return p ? xf[body::index(*p)].rotation : kIdentity;
}

}  // namespace

AvatarMotion::AvatarMotion(const MotionModel& model, const body::Skeleton& skeleton)
    : model_(&model), skeleton_(&skeleton), buffer_(model.neutral()) {}

void AvatarMotion::aim(const ActionMotion& am, const behavior::ActionEvent& e, const TargetLayout& layout,
                       Motion& m) const {
  // The target: a point where a participant stands, or a direction.
  std::optional<glm::vec3> point;
  std::optional<glm::vec3> direction;
  const symbol::Symbol& s = e.symbol;
  if (s.form == symbol::TargetForm::participant) {
    const auto id = static_cast<std::size_t>(s.param[0]);
    if (s.param[0] < 0 || id >= layout.participant_positions.size()) return;
    point = layout.participant_positions[id];
  } else if (s.form == symbol::TargetForm::direction) {
    if (s.label == symbol::Label::head_turn) {
      direction = direction_from_yaw_pitch(static_cast<float>(s.param[0]), static_cast<float>(s.param[1]));
    } else {
      const glm::vec3 d(static_cast<float>(s.param[0]), static_cast<float>(s.param[1]),
                        static_cast<float>(s.param[2]));
      if (glm::dot(d, d) < 1e-6f) return;
      direction = d;
    }
  } else {
    return;  // no target transferred: the authored gesture
  }

  // The authored final key posture, over what the avatar does now.
  body::Pose pose = buffer_.posture();
  const MotionClip& clip = am.outward;
  for (const BoneChannel& ch : clip.channels()) {
    const auto keys = clip.keys(ch);
    pose[ch.bone] = keys[keys.size() - 1].segment.start;
  }
  Transforms xf;
  body::local_to_model(*skeleton_, pose, xf);

  const Aim& a = am.aim;
  if (a.kind == Aim::Kind::point) {
    const glm::vec3 pivot = xf[body::index(a.bone)].translation;
    const glm::vec3 to = point ? *point - pivot : *direction;
    const float distance = glm::length(to);
    if (!(distance > kMinTargetDistance)) return;
    if (a.elbow && point) {
      const glm::vec3 elbow = xf[body::index(*a.elbow)].translation;
      const glm::vec3 tip = tip_point(*skeleton_, xf, a.tip);
      const float reach = glm::length(elbow - pivot) + glm::length(tip - elbow);
      if (distance < kReachShare * reach) {
        const glm::quat bent = bend_to_reach(pivot, xf[body::index(a.bone)].rotation,
                                             xf[body::index(*a.elbow)], tip, distance, kFront);
        // Only the elbow's own rotation changed, so the bone chain above it is as it was.
        pose[*a.elbow] = bent;
        body::local_to_model(*skeleton_, pose, xf);
        (void)m.aimed.push_back({*a.elbow, bent});
      }
    }
    const glm::vec3 tip = tip_point(*skeleton_, xf, a.tip);
    const glm::vec3 current = tip - pivot;
    if (glm::dot(current, current) < 1e-12f) return;
    const glm::quat local =
        aim_local(parent_rotation(xf, a.bone), xf[body::index(a.bone)].rotation, current, to);
    (void)m.aimed.push_back({a.bone, local});
    return;
  }
  // look
  const glm::vec3 from = xf[body::index(a.head)].translation;
  const glm::vec3 dir = point ? *point - from : *direction;
  if (!(glm::length(dir) > kMinTargetDistance)) return;
  const body::Bone base = a.neck ? *a.neck : a.head;
  const LookRotations r = look_toward(parent_rotation(xf, base), dir, a.neck_share);
  if (a.neck) (void)m.aimed.push_back({*a.neck, r.neck});
  (void)m.aimed.push_back({a.head, r.head});
}

Motion AvatarMotion::generate(const behavior::ActionEvent& e, const TargetLayout& layout,
                              std::span<const Fixed> mental) const {
  RHP_ASSERT(
      e.action < model_->action_count(),
      "AvatarMotion: the event's action is not in the motion model (built against another behavior model?)");
  const ActionMotion& am = model_->action(e.action);
  Motion m;
  m.action = e.action;
  m.phase = e.phase;
  m.parts = e.parts;
  m.tick = e.tick;
  m.duration_ticks = e.duration_ticks;
  if (e.phase == behavior::Phase::outward) {
    m.clip = &am.outward;
    m.timing = model_->timing(am.outward, mental);
    m.fusion_timing = model_->fusion_timing();
    if (am.hold) {
      m.hold = &*am.hold;
      m.hold_timing = model_->timing(*am.hold, mental);
    }
    if (am.aim.kind != Aim::Kind::none) aim(am, e, layout, m);
  } else {
    m.clip = &am.homeward;
    m.timing = model_->timing(am.homeward, mental);
  }
  return m;
}

void AvatarMotion::apply(const behavior::ActionEvent& e, const TargetLayout& layout,
                         std::span<const Fixed> mental) {
  last_push_ = buffer_.push(generate(e, layout, mental));
}

void AvatarMotion::evaluate(double tick, body::Pose& out) {
  buffer_.advance(tick);
  out = buffer_.posture();
}

}  // namespace rhp::motion
