#include "rhp/motion/quaternion_interp.h"

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include "test_support.h"

namespace rhp::motion {
namespace {

using test::degrees_between;
using test::kDeg;
using test::rot_z;

TEST(Segment, TakesTheShortWay) {
  // From identity toward a 350° turn about Z the short way is 10° the other way round.
  const Segment seg = make_segment(glm::quat(1.0f, 0.0f, 0.0f, 0.0f), rot_z(350.0f));
  EXPECT_NEAR(seg.half_angle, 5.0f * kDeg, 1e-6f);
  EXPECT_NEAR(seg.axis.z, -1.0f, 1e-6f);
  EXPECT_LT(degrees_between(rotate_along(seg, 0.5f), rot_z(-5.0f)), 1e-3f);
  EXPECT_GT(degrees_between(rotate_along(seg, 0.5f), rot_z(175.0f)), 179.0f);
}

TEST(Segment, StartsExactlyAtTheFirstKey) {
  const glm::quat q1 = glm::normalize(glm::quat(0.9f, 0.1f, -0.3f, 0.2f));
  const glm::quat q2 = glm::normalize(glm::quat(0.2f, 0.7f, 0.1f, -0.4f));
  const Segment seg = make_segment(q1, q2);
  const glm::quat at0 = rotate_along(seg, 0.0f);
  EXPECT_EQ(at0.w, q1.w);
  EXPECT_EQ(at0.x, q1.x);
  EXPECT_EQ(at0.y, q1.y);
  EXPECT_EQ(at0.z, q1.z);
  EXPECT_LT(degrees_between(rotate_along(seg, 1.0f), q2), 1e-3f);
  // t is clamped.
  EXPECT_EQ(rotate_along(seg, -1.0f), at0);
  EXPECT_LT(degrees_between(rotate_along(seg, 2.0f), q2), 1e-3f);
}

TEST(Segment, MatchesSlerpAlongTheWay) {
  struct Case {
    glm::quat a, b;
  };
  const Case cases[] = {
      {glm::quat(1.0f, 0.0f, 0.0f, 0.0f), rot_z(90.0f)},
      {rot_z(-30.0f), from_axis_angle({1.0f, 1.0f, 0.0f}, 2.5f)},
      {glm::normalize(glm::quat(0.3f, -0.5f, 0.6f, 0.2f)),
       glm::normalize(glm::quat(-0.4f, 0.1f, 0.8f, -0.3f))},
      {from_axis_angle({0.0f, 1.0f, 0.0f}, 3.1f), from_axis_angle({0.0f, 1.0f, 0.0f}, -3.1f)},
  };
  for (const Case& c : cases) {
    const Segment seg = make_segment(c.a, c.b);
    for (float t : {0.1f, 0.25f, 0.5f, 0.8f, 1.0f}) {
      glm::quat b = c.b;
      if (glm::dot(c.a, b) < 0.0f) b = -b;
      EXPECT_LT(degrees_between(rotate_along(seg, t), glm::slerp(c.a, b, t)), 2e-3f) << "t " << t;
    }
  }
}

TEST(Segment, SameRotationHasNoAngle) {
  const glm::quat q = rot_z(40.0f);
  const Segment seg = make_segment(q, -q);  // the same rotation, other sign
  EXPECT_EQ(seg.half_angle, 0.0f);
  EXPECT_LT(degrees_between(rotate_along(seg, 0.7f), q), 1e-4f);
}

TEST(Blend, MatchesSlerpWithoutTrigonometry) {
  const glm::quat a = glm::normalize(glm::quat(0.3f, -0.5f, 0.6f, 0.2f));
  for (float angle : {1.0f, 30.0f, 90.0f, 150.0f, 179.0f}) {
    const glm::quat b = from_axis_angle({0.2f, 1.0f, -0.4f}, angle * kDeg) * a;
    for (float t : {0.0f, 0.2f, 0.5f, 0.9f, 1.0f}) {
      const glm::quat r = blend(a, b, t);
      EXPECT_NEAR(glm::length(r), 1.0f, 1e-5f);
      EXPECT_LT(degrees_between(r, glm::slerp(a, b, t)), 3e-3f) << "angle " << angle << " t " << t;
    }
  }
}

TEST(Blend, EndsAndShortWay) {
  const glm::quat a = rot_z(10.0f);
  const glm::quat b = rot_z(80.0f);
  EXPECT_EQ(blend(a, b, 0.0f), a);
  EXPECT_LT(degrees_between(blend(a, b, 1.0f), b), 1e-4f);
  EXPECT_LT(degrees_between(blend(glm::quat(1.0f, 0.0f, 0.0f, 0.0f), rot_z(350.0f), 0.5f), rot_z(-5.0f)),
            1e-3f);
  // Either sign of the target is the same rotation.
  EXPECT_LT(degrees_between(blend(a, -b, 0.5f), rot_z(45.0f)), 1e-3f);
}

TEST(AngleBetween, IsTheRotationAngle) {
  EXPECT_NEAR(degrees_between(rot_z(10.0f), rot_z(70.0f)), 60.0f, 1e-3f);
  EXPECT_NEAR(degrees_between(rot_z(10.0f), -rot_z(70.0f)), 60.0f, 1e-3f);
  EXPECT_NEAR(degrees_between(glm::quat(1.0f, 0.0f, 0.0f, 0.0f), rot_z(350.0f)), 10.0f, 1e-3f);
}

TEST(Euler, TurnsAboutXThenYThenZ) {
  // 90° about X takes +Y to +Z.
  const glm::vec3 v = from_euler_degrees({90.0f, 0.0f, 0.0f}) * glm::vec3(0.0f, 1.0f, 0.0f);
  EXPECT_NEAR(v.z, 1.0f, 1e-6f);
  // X first, then Y, then Z, about fixed axes: qZ·qY·qX.
  const glm::vec3 e(20.0f, -35.0f, 50.0f);
  const glm::quat expected = from_axis_angle({0, 0, 1}, e.z * kDeg) * from_axis_angle({0, 1, 0}, e.y * kDeg) *
                             from_axis_angle({1, 0, 0}, e.x * kDeg);
  EXPECT_LT(degrees_between(from_euler_degrees(e), expected), 1e-4f);
  EXPECT_LT(degrees_between(from_euler_degrees(e), glm::quat(e * kDeg)), 1e-3f);  // glm's own convention
}

}  // namespace
}  // namespace rhp::motion
