#include "rhp/motion/motion_buffer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "test_support.h"

namespace rhp::motion {
namespace {

using behavior::Phase;
using body::Bone;
using test::degrees_between;
using test::small_behavior;
using test::small_motion;

Motion make(std::string_view action, Phase phase, std::int32_t tick, std::uint16_t duration = 0) {
  const MotionModel& model = small_motion();
  const behavior::ActionId id = *model.find(action);
  const ActionMotion& am = model.action(id);
  Motion m;
  m.action = id;
  m.phase = phase;
  m.parts = small_behavior().action(id).parts;
  m.tick = tick;
  m.clip = phase == Phase::outward ? &am.outward : &am.homeward;
  m.duration_ticks = duration != 0 ? duration : m.clip->frames();
  m.timing = m.clip->timing();
  if (phase == Phase::outward && am.hold) {
    m.hold = &*am.hold;
    m.hold_timing = am.hold->timing();
  }
  return m;
}

MotionBuffer fresh() { return MotionBuffer(small_motion().neutral()); }

const MotionChannel* find(const MotionBuffer& b, std::string_view action, Phase phase) {
  const auto id = *small_motion().find(action);
  for (const MotionChannel& c : b.channels()) {
    if (c.motion.action == id && c.motion.phase == phase) return &c;
  }
  return nullptr;
}

glm::quat final_key(std::string_view action, Bone bone) {
  const MotionClip& clip = small_motion().action(*small_motion().find(action)).outward;
  const auto keys = clip.keys(*clip.channel(bone));
  return keys[keys.size() - 1].segment.start;
}

constexpr body::PartMask kRightArm{body::BodyPart::right_arm, body::BodyPart::right_hand};
constexpr body::PartMask kLegs{body::BodyPart::left_leg, body::BodyPart::right_leg};

TEST(MotionBuffer, MotionsOnDisjointPartsAreUnifiedIntoOneEntry) {
  MotionBuffer b = fresh();
  EXPECT_EQ(b.push(make("walking", Phase::outward, 0)), PushResult::unified);
  EXPECT_EQ(b.push(make("pointing", Phase::outward, 2)), PushResult::unified);
  EXPECT_EQ(b.entry_count(), 1u);
  EXPECT_EQ(b.channels().size(), 2u);
  EXPECT_EQ(b.entry_parts(0), kLegs | kRightArm);
  EXPECT_EQ(describe(b, small_motion()), "[walking pointing]");
  for (const MotionChannel& c : b.channels()) EXPECT_TRUE(c.playing);
}

TEST(MotionBuffer, CollidingMotionGoesAfterTheLastMotionItCollidesWith) {
  MotionBuffer b = fresh();
  EXPECT_EQ(b.push(make("pointing", Phase::outward, 0)), PushResult::unified);
  EXPECT_EQ(b.push(make("wave", Phase::outward, 1)), PushResult::queued);
  EXPECT_EQ(b.push(make("walking", Phase::outward, 2)), PushResult::unified);
  // Folding arms collides with pointing (entry 0) and wave (entry 1): it goes to the tail.
  EXPECT_EQ(b.push(make("folding_arms", Phase::outward, 3)), PushResult::queued);
  EXPECT_EQ(b.entry_count(), 3u);
  EXPECT_EQ(describe(b, small_motion()), "[pointing walking] [wave] [folding_arms]");
  EXPECT_FALSE(find(b, "wave", Phase::outward)->playing);
  EXPECT_EQ(find(b, "folding_arms", Phase::outward)->entry, 2);
}

TEST(MotionBuffer, QueuedMotionMovesUpWhenItsPartsComeFree) {
  MotionBuffer b = fresh();
  (void)b.push(make("pointing", Phase::outward, 0));  // frames 0..9
  (void)b.push(make("wave", Phase::outward, 1));
  b.advance(8.5);
  EXPECT_FALSE(find(b, "wave", Phase::outward)->playing);
  EXPECT_EQ(b.entry_count(), 2u);
  b.advance(9.75);
  ASSERT_EQ(b.channels().size(), 1u);
  const MotionChannel& wave = b.channels()[0];
  EXPECT_TRUE(wave.playing);
  // It starts when pointing ended (tick 9), not when the frame noticed, and
  // from where pointing left the arm.
  EXPECT_EQ(wave.start_tick, 9.0);
  const glm::quat held = final_key("pointing", Bone::right_upper_arm);
  EXPECT_GT(degrees_between(b.posture()[Bone::right_upper_arm], held), 0.1f);
  EXPECT_LT(degrees_between(b.posture()[Bone::right_upper_arm], held), 10.0f);
  MotionBuffer at_end = fresh();
  (void)at_end.push(make("pointing", Phase::outward, 0));
  (void)at_end.push(make("wave", Phase::outward, 1));
  at_end.advance(9.0);  // the hand-over tick: pointing's last posture is wave's first
  EXPECT_EQ(at_end.posture()[Bone::right_upper_arm], held);
  b.advance(16.0);
  EXPECT_EQ(b.posture()[Bone::right_upper_arm], final_key("wave", Bone::right_upper_arm));
  EXPECT_TRUE(b.channels().empty());
}

TEST(MotionBuffer, LoopingWalkNeverBlocksAQueuedArmMotion) {
  MotionBuffer b = fresh();
  (void)b.push(make("walking", Phase::outward, 0));
  (void)b.push(make("pointing", Phase::outward, 0));
  EXPECT_EQ(b.push(make("wave", Phase::outward, 1)), PushResult::queued);
  b.advance(12.0);
  EXPECT_EQ(describe(b, small_motion()), "[walking wave]");
  EXPECT_TRUE(find(b, "wave", Phase::outward)->playing);
  b.advance(1000.0);
  EXPECT_EQ(describe(b, small_motion()), "[walking]");
  // The walk loops on: its legs keep moving.
  const glm::quat a = b.posture()[Bone::left_upper_leg];
  b.advance(1002.0);
  EXPECT_GT(degrees_between(a, b.posture()[Bone::left_upper_leg]), 1.0f);
}

TEST(MotionBuffer, HomewardReplacesItsRunningOutwardFromTheCurrentPosture) {
  MotionBuffer alone = fresh();
  MotionBuffer b = fresh();
  (void)alone.push(make("pointing", Phase::outward, 0));
  (void)b.push(make("pointing", Phase::outward, 0));
  for (int t = 0; t <= 3; ++t) {
    alone.advance(t);
    b.advance(t);
  }
  EXPECT_EQ(b.push(make("pointing", Phase::homeward, 4)), PushResult::replaced);
  ASSERT_EQ(b.channels().size(), 1u);
  EXPECT_EQ(b.channels()[0].motion.phase, Phase::homeward);
  alone.advance(4.0);
  b.advance(4.0);
  // At its first tick the homeward is exactly where the outward would have been.
  for (Bone bone : {Bone::right_upper_arm, Bone::right_lower_arm, Bone::right_middle_proximal}) {
    EXPECT_LT(degrees_between(b.posture()[bone], alone.posture()[bone]), 1e-3f) << body::vrm_name(bone);
  }
  b.advance(13.0);
  EXPECT_EQ(b.posture()[Bone::right_upper_arm], small_motion().neutral()[Bone::right_upper_arm]);
  EXPECT_EQ(b.posture()[Bone::right_middle_proximal], glm::quat(1, 0, 0, 0));
  EXPECT_TRUE(b.channels().empty());
}

TEST(MotionBuffer, HomewardAfterAFinishedOutwardStartsFromTheHeldPosture) {
  MotionBuffer b = fresh();
  (void)b.push(make("pointing", Phase::outward, 0));
  b.advance(20.0);  // finished: the arm holds the final key
  EXPECT_TRUE(b.channels().empty());
  const glm::quat held = b.posture()[Bone::right_upper_arm];
  EXPECT_EQ(b.push(make("pointing", Phase::homeward, 30)), PushResult::unified);
  b.advance(30.0);
  EXPECT_EQ(b.posture()[Bone::right_upper_arm], held);
  b.advance(34.5);
  EXPECT_GT(degrees_between(b.posture()[Bone::right_upper_arm], held), 5.0f);
}

TEST(MotionBuffer, BonesNoMotionDrivesKeepTheirPosture) {
  MotionBuffer b = fresh();
  (void)b.push(make("head_turn", Phase::outward, 0));
  b.advance(10.0);
  const body::Pose held = b.posture();
  b.advance(500.0);
  for (int i = 0; i < body::kBoneCount; ++i) EXPECT_EQ(b.posture().rotation[i], held.rotation[i]) << i;
  EXPECT_EQ(b.driven_bones(), 0u);
}

TEST(MotionBuffer, IsBounded) {
  MotionBuffer b = fresh();
  EXPECT_EQ(b.push(make("pointing", Phase::outward, 0)), PushResult::unified);
  for (std::size_t i = 1; i < kMaxBufferedMotions; ++i) {
    EXPECT_EQ(b.push(make("wave", Phase::outward, static_cast<std::int32_t>(i))), PushResult::queued) << i;
  }
  EXPECT_EQ(b.entry_count(), kMaxBufferedMotions);
  EXPECT_EQ(b.push(make("wave", Phase::outward, 9)), PushResult::dropped);
  EXPECT_EQ(b.dropped(), 1u);
  EXPECT_EQ(b.channels().size(), kMaxBufferedMotions);
  // Motions that collide with nothing still join the head.
  EXPECT_EQ(b.push(make("walking", Phase::outward, 9)), PushResult::unified);
  // The line drains one entry after another.
  b.advance(9.0 + 7.0 * 7.0 + 1.0);
  EXPECT_EQ(describe(b, small_motion()), "[walking]");
}

TEST(MotionBuffer, OutwardOverAHomewardIsFusedWithIt) {
  MotionBuffer b = fresh();
  (void)b.push(make("folding_arms", Phase::outward, 0));
  b.advance(12.0);  // arms folded and held
  EXPECT_EQ(b.push(make("folding_arms", Phase::homeward, 12)), PushResult::unified);
  b.advance(12.0);
  const glm::quat folded = b.posture()[Bone::right_upper_arm];
  EXPECT_EQ(b.push(make("pointing", Phase::outward, 12)), PushResult::fused);
  EXPECT_EQ(describe(b, small_motion()), "[~folding_arms +pointing]");
  const MotionChannel& home = *find(b, "folding_arms", Phase::homeward);
  const MotionChannel& point = *find(b, "pointing", Phase::outward);
  // The homeward keeps the left side; the right arm is the outward's, blended from the homeward.
  EXPECT_EQ(home.parts, (body::PartMask{body::BodyPart::left_arm, body::BodyPart::left_hand}));
  EXPECT_EQ(point.fused, body::bone_bit(Bone::right_upper_arm) | body::bone_bit(Bone::right_lower_arm));
  EXPECT_EQ(home.lent, point.fused);
  b.advance(12.0);
  EXPECT_LT(degrees_between(b.posture()[Bone::right_upper_arm], folded), 1e-4f);  // starts at Q_h
  b.advance(21.0);
  EXPECT_LT(degrees_between(b.posture()[Bone::right_upper_arm], final_key("pointing", Bone::right_upper_arm)),
            1e-4f);
  // The left arm went home on its own; the fusion is over.
  EXPECT_EQ(b.posture()[Bone::left_upper_arm], small_motion().neutral()[Bone::left_upper_arm]);
  EXPECT_EQ(describe(b, small_motion()), "");
}

// Paper 4.2.3 with its linear f (the format's default, which the small model
// keeps): frame i of the fusion is Q_h(i) blended toward Q_o(i) by i/(M-1),
// where Q_h and Q_o are what the homeward and the outward alone would show.
TEST(MotionBuffer, LinearFusionBlendsByIOverMMinusOne) {
  const auto folded = [] {
    MotionBuffer b = fresh();
    (void)b.push(make("folding_arms", Phase::outward, 0));
    b.advance(12.0);
    return b;
  };
  MotionBuffer home = folded();
  MotionBuffer out = folded();
  MotionBuffer both = folded();
  ASSERT_TRUE(small_motion().fusion_timing().is_linear());
  (void)home.push(make("folding_arms", Phase::homeward, 12));
  (void)out.push(make("pointing", Phase::outward, 12));
  (void)both.push(make("folding_arms", Phase::homeward, 12));
  ASSERT_EQ(both.push(make("pointing", Phase::outward, 12)), PushResult::fused);
  const int m = make("pointing", Phase::outward, 12).duration_ticks;
  ASSERT_GE(m, 3);
  for (int i = 0; i < m; ++i) {
    const double t = 12.0 + i;
    home.advance(t);
    out.advance(t);
    both.advance(t);
    const float w = static_cast<float>(i) / static_cast<float>(m - 1);
    for (Bone b : {Bone::right_upper_arm, Bone::right_lower_arm}) {
      const glm::quat expected = blend(home.posture()[b], out.posture()[b], w);
      EXPECT_LT(degrees_between(both.posture()[b], expected), 1e-3f) << body::vrm_name(b) << " frame " << i;
    }
  }
}

TEST(MotionBuffer, ResampledMotionMeetsTheSameKeysAtStartAndEnd) {
  MotionBuffer authored = fresh();
  MotionBuffer slow = fresh();
  (void)authored.push(make("pointing", Phase::outward, 0, 10));
  (void)slow.push(make("pointing", Phase::outward, 0, 25));
  authored.advance(0.0);
  slow.advance(0.0);
  EXPECT_EQ(slow.posture()[Bone::right_upper_arm], authored.posture()[Bone::right_upper_arm]);
  // The middle key (authored frame 4 of 0..9) lands at tick 4·24/9 of a 25-tick motion.
  authored.advance(4.0);
  slow.advance(4.0 * 24.0 / 9.0);
  EXPECT_LT(degrees_between(slow.posture()[Bone::right_upper_arm], authored.posture()[Bone::right_upper_arm]),
            1e-3f);
  authored.advance(9.0);
  slow.advance(24.0);
  EXPECT_EQ(slow.posture()[Bone::right_upper_arm], authored.posture()[Bone::right_upper_arm]);
  EXPECT_EQ(slow.posture()[Bone::right_upper_arm], final_key("pointing", Bone::right_upper_arm));
}

TEST(MotionBuffer, FractionalTicksLieBetweenWholeOnes) {
  MotionBuffer b = fresh();
  (void)b.push(make("pointing", Phase::outward, 0));
  b.advance(2.0);
  const glm::quat q2 = b.posture()[Bone::right_upper_arm];
  b.advance(2.5);
  const glm::quat q25 = b.posture()[Bone::right_upper_arm];
  b.advance(3.0);
  const glm::quat q3 = b.posture()[Bone::right_upper_arm];
  const float a = degrees_between(q2, q25);
  const float c = degrees_between(q25, q3);
  EXPECT_GT(a, 0.5f);
  EXPECT_GT(c, 0.5f);
  EXPECT_NEAR(a + c, degrees_between(q2, q3), 0.05f);
}

TEST(MotionBuffer, TimeNeverGoesBack) {
  MotionBuffer b = fresh();
  (void)b.push(make("pointing", Phase::outward, 0));
  b.advance(5.0);
  const glm::quat at5 = b.posture()[Bone::right_upper_arm];
  b.advance(3.0);
  EXPECT_EQ(b.tick(), 5.0);
  EXPECT_EQ(b.posture()[Bone::right_upper_arm], at5);
}

}  // namespace
}  // namespace rhp::motion
