#include "game/render/scene_layout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>

namespace game::render {
namespace {

glm::vec3 position(const glm::mat4& m) { return glm::vec3(m[3]); }
glm::vec3 facing(const glm::mat4& m) { return glm::vec3(m * glm::vec4(0, 0, 1, 0)); }

TEST(StagePlacements, StandOnACircleFacingItsCentre) {
  for (std::size_t n : {1u, 2u, 5u, 12u, 40u}) {
    const std::vector<glm::mat4> p = stage_placements(n);
    ASSERT_EQ(p.size(), n);
    for (const glm::mat4& m : p) {
      const glm::vec3 at = position(m);
      EXPECT_NEAR(at.y, 0.0f, 1e-6f);
      EXPECT_NEAR(glm::length(at), stage_radius(n), 1e-4f);
      EXPECT_NEAR(glm::dot(facing(m), -glm::normalize(at)), 1.0f, 1e-5f) << "n=" << n;
    }
  }
}

TEST(StagePlacements, RadiusGrowsWithTheCount) {
  EXPECT_FLOAT_EQ(stage_radius(2), 1.5f);
  EXPECT_GT(stage_radius(40), stage_radius(12));
  // About a metre of arc each.
  EXPECT_NEAR(2.0f * 3.14159265f * stage_radius(40) / 40.0f, 1.0f, 1e-3f);
}

TEST(ClassroomPlacements, TeacherFacesTheStudentsWhoFaceTheFront) {
  const std::vector<glm::mat4> p = classroom_placements(40);
  ASSERT_EQ(p.size(), 40u);
  EXPECT_EQ(position(p[0]), glm::vec3(0.0f, 0.0f, kClassroomTeacherZ));
  EXPECT_NEAR(facing(p[0]).z, 1.0f, 1e-6f);
  for (std::size_t i = 1; i < p.size(); ++i) {
    EXPECT_NEAR(facing(p[i]).z, -1.0f, 1e-6f);
    EXPECT_GT(position(p[i]).z, kClassroomTeacherZ + 1.0f);
    for (std::size_t j = 1; j < i; ++j) EXPECT_GT(glm::length(position(p[i]) - position(p[j])), 1.0f);
  }
  // 39 students: 4 full rows of 8 and 7 in the fifth.
  EXPECT_NEAR(position(p[39]).z, kClassroomFirstRowZ + 4 * kClassroomRowSpacing, 1e-5f);
}

TEST(ClassroomPlacements, EmptyAndTeacherOnly) {
  EXPECT_TRUE(classroom_placements(0).empty());
  ASSERT_EQ(classroom_placements(1).size(), 1u);
}

TEST(Overview, SeesEveryPlacementHeadAndFeet) {
  for (SceneKind kind : {SceneKind::stage, SceneKind::classroom}) {
    for (std::size_t n : {1u, 6u, 40u}) {
      const Camera cam = overview(kind, n);
      const std::vector<glm::mat4> p =
          kind == SceneKind::stage ? stage_placements(n) : classroom_placements(n);
      for (const glm::mat4& m : p) {
        for (float y : {0.0f, 1.9f}) {
          const auto px = to_pixels(cam, 1280, 720, position(m) + glm::vec3(0, y, 0));
          ASSERT_TRUE(px.has_value());
          EXPECT_GT(px->x, 0.0f);
          EXPECT_LT(px->x, 1280.0f);
          EXPECT_GT(px->y, 0.0f);
          EXPECT_LT(px->y, 720.0f);
        }
      }
    }
  }
}

TEST(ParticipantView, EyeAtHeadHeightLookingAlongThePlacement) {
  const std::vector<glm::mat4> p = stage_placements(4);
  const Camera cam = participant_view(p[0]);
  EXPECT_NEAR(cam.eye.y, kHeadHeight, 1e-5f);
  // Looking toward the circle's centre: the centre projects near the middle column.
  const auto centre = to_pixels(cam, 1280, 720, glm::vec3(0, 1.0f, 0));
  ASSERT_TRUE(centre.has_value());
  EXPECT_NEAR(centre->x, 640.0f, 1.0f);
  // The participant opposite is on screen.
  const auto other = to_pixels(cam, 1280, 720, position(p[2]) + glm::vec3(0, 1.0f, 0));
  ASSERT_TRUE(other.has_value());
  EXPECT_GT(other->y, 0.0f);
  EXPECT_LT(other->y, 720.0f);
}

TEST(ToPixels, CentreOfViewIsTheImageCentreAndBehindIsNothing) {
  Camera cam;
  cam.eye = {0, 1, 5};
  cam.target = {0, 1, 0};
  const auto c = to_pixels(cam, 200, 100, {0, 1, 0});
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->x, 100.0f, 1e-3f);
  EXPECT_NEAR(c->y, 50.0f, 1e-3f);
  const auto up = to_pixels(cam, 200, 100, {0, 2, 0});
  ASSERT_TRUE(up.has_value());
  EXPECT_LT(up->y, 50.0f);  // higher in the world, nearer the top row
  EXPECT_FALSE(to_pixels(cam, 200, 100, {0, 1, 10}).has_value());
}

}  // namespace
}  // namespace game::render
