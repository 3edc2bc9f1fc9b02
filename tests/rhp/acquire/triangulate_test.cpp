#include "rhp/acquire/triangulate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <random>
#include <vector>

namespace rhp::acquire {
namespace {

constexpr double kFx = 800.0, kFy = 780.0, kCx = 320.0, kCy = 240.0;

// A camera at `centre` looking at `target`, OpenCV axes (x right, y down, z
// forward), with the site's +Y as up.
glm::dmat3x4 look_at(glm::dvec3 centre, glm::dvec3 target) {
  const glm::dvec3 z = glm::normalize(target - centre);
  const glm::dvec3 down(0.0, -1.0, 0.0);
  const glm::dvec3 y = glm::normalize(down - glm::dot(down, z) * z);
  const glm::dvec3 x = glm::cross(y, z);
  const glm::dmat3 r = glm::transpose(glm::dmat3(x, y, z));  // rows are the camera axes
  return make_projection(kFx, kFy, kCx, kCy, r, -(r * centre));
}

// Cameras on a ring of radius 3 m around the subject, at 1.2–2.2 m high.
std::vector<glm::dmat3x4> ring(int n) {
  std::vector<glm::dmat3x4> cams;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * glm::pi<double>() * i / n + 0.3;
    cams.push_back(look_at({3.0 * std::sin(a), 1.2 + 0.25 * i, 3.0 * std::cos(a)}, {0.0, 1.0, 0.0}));
  }
  return cams;
}

std::vector<ViewObservation> observe(const std::vector<glm::dmat3x4>& cams, glm::dvec3 point) {
  std::vector<ViewObservation> obs;
  for (const auto& p : cams) {
    auto px = project_point(p, point);
    EXPECT_TRUE(px.has_value());
    obs.push_back({p, px.value_or(glm::dvec2(0.0)), 1.0});
  }
  return obs;
}

TEST(MakeProjection, MatchesAHandComputedPinhole) {
  // Identity rotation, camera 2 m behind the origin along -z.
  const glm::dmat3x4 p = make_projection(kFx, kFy, kCx, kCy, glm::dmat3(1.0), {0.0, 0.0, 2.0});
  auto px = project_point(p, {0.5, -0.25, 2.0});  // camera frame (0.5, -0.25, 4)
  ASSERT_TRUE(px.has_value());
  EXPECT_DOUBLE_EQ(px->x, kCx + kFx * 0.5 / 4.0);
  EXPECT_DOUBLE_EQ(px->y, kCy + kFy * -0.25 / 4.0);
  EXPECT_FALSE(project_point(p, {0.0, 0.0, -3.0}).has_value());  // behind the camera
}

TEST(TriangulateDlt, RecoversAKnownPointExactlyFrom2And3And5Views) {
  const glm::dvec3 truth(0.12, 1.37, -0.21);
  for (int n : {2, 3, 5}) {
    SCOPED_TRACE(n);
    const auto obs = observe(ring(n), truth);
    auto t = triangulate_dlt(obs);
    ASSERT_TRUE(t.has_value());
    EXPECT_LT(glm::length(t->point - truth), 1e-9);
    EXPECT_EQ(t->views_used, n);
    EXPECT_LT(t->rms_reprojection_px, 1e-6);
  }
}

TEST(TriangulateDlt, RecoversAPointFromANarrowBaseline) {
  // Two cameras 10 cm apart, 3 m from the point: poorly conditioned, still exact
  // to well under a micrometre (AᵀA squares the condition number).
  const glm::dvec3 truth(0.05, 1.1, 0.0);
  const std::vector<glm::dmat3x4> cams = {look_at({-0.05, 1.2, 3.0}, {0.0, 1.0, 0.0}),
                                          look_at({0.05, 1.2, 3.0}, {0.0, 1.0, 0.0})};
  auto t = triangulate_dlt(observe(cams, truth));
  ASSERT_TRUE(t.has_value());
  EXPECT_LT(glm::length(t->point - truth), 1e-9);
}

TEST(TriangulateDlt, HalfPixelNoiseGivesMillimetreErrors) {
  std::mt19937 rng(1234);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::uniform_real_distribution<double> offset(-0.5, 0.5);
  const auto cams = ring(4);
  double max_err = 0.0, sum_sq = 0.0;
  constexpr int kTrials = 200;
  for (int i = 0; i < kTrials; ++i) {
    const glm::dvec3 truth(offset(rng), 1.0 + offset(rng), offset(rng));
    auto obs = observe(cams, truth);
    for (auto& o : obs) o.pixel += glm::dvec2(noise(rng), noise(rng));
    auto t = triangulate_dlt(obs);
    ASSERT_TRUE(t.has_value());
    const double e = glm::length(t->point - truth);
    max_err = std::max(max_err, e);
    sum_sq += e * e;
    EXPECT_LT(t->rms_reprojection_px, 2.0);
  }
  // 1 px is about 3.8 mm at 3 m with fx = 800; four views average it down.
  EXPECT_LT(std::sqrt(sum_sq / kTrials), 0.003);
  EXPECT_LT(max_err, 0.008);
}

TEST(TriangulateDlt, IgnoresViewsOfZeroWeight) {
  const glm::dvec3 truth(0.0, 1.1, 0.1);
  auto obs = observe(ring(3), truth);
  obs[1].pixel += glm::dvec2(300.0, -200.0);
  obs[1].weight = 0.0;
  auto t = triangulate_dlt(obs);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->views_used, 2);
  EXPECT_LT(glm::length(t->point - truth), 1e-9);
}

TEST(TriangulateDlt, WeightsDownplayAnUncertainView) {
  const glm::dvec3 truth(0.0, 1.1, 0.1);
  auto obs = observe(ring(4), truth);
  obs[2].pixel += glm::dvec2(20.0, 0.0);
  auto equal = triangulate_dlt(obs);
  obs[2].weight = 0.05;
  auto weighted = triangulate_dlt(obs);
  ASSERT_TRUE(equal.has_value());
  ASSERT_TRUE(weighted.has_value());
  EXPECT_LT(glm::length(weighted->point - truth), 0.25 * glm::length(equal->point - truth));
}

TEST(TriangulateDlt, RefusesFewerThanTwoViews) {
  const auto obs = observe(ring(2), {0.0, 1.0, 0.0});
  EXPECT_FALSE(triangulate_dlt(std::span<const ViewObservation>()).has_value());
  EXPECT_FALSE(triangulate_dlt(std::span(obs).first(1)).has_value());
  auto one_seen = obs;
  one_seen[0].weight = 0.0;
  EXPECT_FALSE(triangulate_dlt(one_seen).has_value());
}

TEST(TriangulateDlt, RefusesParallelRays) {
  // Two cameras with the same orientation, side by side, both seeing the point
  // at the principal point: the rays never meet (a point at infinity).
  const glm::dmat3 r(1.0);
  const std::vector<ViewObservation> obs = {
      {make_projection(kFx, kFy, kCx, kCy, r, {0.0, 0.0, 3.0}), {kCx, kCy}, 1.0},
      {make_projection(kFx, kFy, kCx, kCy, r, {-0.5, 0.0, 3.0}), {kCx, kCy}, 1.0},
  };
  EXPECT_FALSE(triangulate_dlt(obs).has_value());
}

TEST(TriangulateDlt, RefusesTheSameCameraTwice) {
  // One centre gives one ray: the depth along it is unknowable.
  const auto one = observe(ring(1), {0.1, 1.0, 0.0});
  const std::vector<ViewObservation> obs = {one[0], one[0]};
  EXPECT_FALSE(triangulate_dlt(obs).has_value());
}

TEST(TriangulateDlt, RefusesAPointBehindACamera) {
  const glm::dvec3 truth(0.0, 1.0, 0.0);
  auto obs = observe(ring(2), truth);
  // A third camera facing away from the point; its "pixel" is where the ray
  // through the point crosses the image plane from behind (consistent geometry).
  const glm::dmat3x4 away = look_at({0.0, 1.0, -2.0}, {0.0, 1.0, -5.0});
  const glm::dvec3 h = glm::dvec4(truth, 1.0) * away;
  ASSERT_LT(h.z, 0.0);
  obs.push_back({away, {h.x / h.z, h.y / h.z}, 1.0});
  EXPECT_FALSE(triangulate_dlt(obs).has_value());
}

TEST(TriangulateRobust, RejectsAnOutlierView) {
  const glm::dvec3 truth(-0.2, 1.5, 0.3);
  auto obs = observe(ring(4), truth);
  obs[3].pixel += glm::dvec2(40.0, -25.0);  // e.g. the other hand detected
  auto plain = triangulate_dlt(obs);
  ASSERT_TRUE(plain.has_value());
  EXPECT_GT(glm::length(plain->point - truth), 0.01);
  auto robust = triangulate_robust(obs);
  ASSERT_TRUE(robust.has_value());
  EXPECT_EQ(robust->views_used, 3);
  EXPECT_LT(glm::length(robust->point - truth), 1e-9);
  EXPECT_LT(robust->rms_reprojection_px, 1e-6);
}

TEST(TriangulateRobust, KeepsAllViewsWithinTheThreshold) {
  const glm::dvec3 truth(0.0, 1.2, 0.0);
  auto obs = observe(ring(3), truth);
  obs[0].pixel += glm::dvec2(1.0, 0.0);
  auto t = triangulate_robust(obs);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->views_used, 3);
}

TEST(TriangulateRobust, NeverDropsBelowTwoViews) {
  const glm::dvec3 truth(0.0, 1.2, 0.0);
  auto obs = observe(ring(3), truth);
  obs[0].pixel += glm::dvec2(60.0, 0.0);
  obs[1].pixel += glm::dvec2(0.0, 70.0);
  auto t = triangulate_robust(obs, 0.5);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->views_used, 2);
}

TEST(TriangulateRobust, WithTwoViewsIsPlainDlt) {
  const glm::dvec3 truth(0.0, 1.2, 0.0);
  auto obs = observe(ring(2), truth);
  obs[0].pixel += glm::dvec2(30.0, 0.0);
  auto robust = triangulate_robust(obs);
  auto plain = triangulate_dlt(obs);
  ASSERT_TRUE(robust.has_value());
  ASSERT_TRUE(plain.has_value());
  EXPECT_EQ(robust->views_used, 2);
  EXPECT_EQ(robust->point, plain->point);
}

TEST(TriangulateRobust, RecoversWhenAWildViewPutsThePointBehindACamera) {
  const glm::dvec3 truth(0.1, 1.3, 0.0);
  auto obs = observe(ring(4), truth);
  const glm::dmat3x4 away = look_at({0.0, 1.0, -2.0}, {0.0, 1.0, -5.0});
  const glm::dvec3 h = glm::dvec4(truth, 1.0) * away;
  obs.push_back({away, {h.x / h.z, h.y / h.z}, 1.0});
  ASSERT_FALSE(triangulate_dlt(obs).has_value());
  auto t = triangulate_robust(obs);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->views_used, 4);
  EXPECT_LT(glm::length(t->point - truth), 1e-9);
}

TEST(TriangulateDltDeathTest, TooManyViewsAsserts) {
  const std::vector<ViewObservation> obs(kMaxTriangulationViews + 1);
  EXPECT_DEATH((void)triangulate_dlt(obs), "kMaxTriangulationViews");
}

}  // namespace
}  // namespace rhp::acquire
