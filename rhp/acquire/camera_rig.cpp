#include "rhp/acquire/camera_rig.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <numbers>
#include <set>

#include "rhp/acquire/triangulate.h"
#include "rhp/acquire/two_bone_ik.h"

namespace rhp::acquire {

namespace {

using body::Joint;

// Segment lengths and offsets of the default 1.7 m humanoid (rhp/body/pose.cpp's
// rest offsets), from the rig's points to the joints it solves.
constexpr double kUpperArm = 0.28, kForearm = 0.25, kThigh = 0.42, kShin = 0.41;
constexpr double kShoulderUp = 0.17, kShoulderOut = 0.15;  // from the torso point
constexpr double kHipDown = 0.05, kHipOut = 0.09;          // from the hips point
constexpr double kHandCentre = 0.07;                       // wrist → centre of the hand
constexpr double kAnkleUp = 0.025;                         // centre of the shoe → ankle
constexpr double kHeadWidth = 0.17;                        // the head blob's width
// The face features (eyes and pupils) sit a little below the head's centre and
// in front of it; the skin blob's centroid sits below the centre, pulled down by
// the neck; the shirt's thickest point is above the chest.
constexpr double kFaceForward = 0.075, kFaceDown = 0.02, kEyeApart = 0.03;
constexpr double kEyeVisibleCos = 0.6;  // the whites barely stand out: seen up to about 53° off axis
constexpr double kHeadBlobBelowCentre = 0.025;
constexpr double kTorsoCoreAboveChest = 0.05;
constexpr double kHeadCentreOfHeight = 1.63 / 1.7;  // head centre height / body height

constexpr std::int64_t kLostAfterUs = 500'000;
// A foot whose triangulated point is lower than this above its standing height
// is standing (blob triangulation puts a standing shoe below the floor).
constexpr double kFootLiftedM = 0.10;
constexpr double kLimbSlack = 0.05;
constexpr double kFeetApartM = 0.08;  // feet this far apart give the body's sideways axis

std::string camera_label(const CameraModel& c, int i) {
  return "camera " + std::to_string(i) + (c.name.empty() ? "" : " (" + c.name + ")");
}

struct Track {
  glm::dvec3 position{0.0};
  glm::dvec3 velocity{0.0};
  std::int64_t seen_us = 0;
  bool tracked = false;
  bool ever_seen = false;
  std::int64_t triangulated_us = -1;  // when two or more cameras last agreed on it
  OneEuroFilter filter;
};

double dist2(glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 d = a - b;
  return glm::dot(d, d);
}

}  // namespace

glm::dvec3 rest_point(RigPoint p, const BodyDimensions& body) {
  const double s = body.scale();
  switch (p) {
    case RigPoint::head:
      return {0.0, 1.63 * s, 0.005 * s};
    case RigPoint::left_hand:
      return {(0.68 + kHandCentre) * s, 1.39 * s, 0.0};
    case RigPoint::right_hand:
      return {-(0.68 + kHandCentre) * s, 1.39 * s, 0.0};
    case RigPoint::torso:
      return {0.0, 1.22 * s, 0.0};
    case RigPoint::hips:
      return {0.0, 0.95 * s, 0.0};
    case RigPoint::left_foot:
      return {0.09 * s, 0.045 * s, 0.025 * s};
    case RigPoint::right_foot:
      return {-0.09 * s, 0.045 * s, 0.025 * s};
  }
  return {};
}

struct CameraRig::State {
  std::vector<CameraModel> cameras;
  std::vector<glm::dmat3x4> projections;  // K[R|t], 3 rows x 4 columns
  std::vector<glm::dvec3> centres;
  std::vector<BlobTracker> trackers;
  std::vector<CameraBlobs> blobs;
  ColourModel colours;
  BodyDimensions body;
  RigOptions options;
  std::array<Track, kRigPointCount> tracks{};
  Track facing;
  RigFrameStats stats;
  // Per camera, per point: the observed pixel (distorted) and whether there is one.
  std::vector<std::array<std::optional<glm::dvec2>, kRigPointCount>> seen;
  std::vector<std::optional<glm::dvec2>> head_width_px;
  std::vector<std::optional<glm::dvec2>> face_px;
  std::vector<ViewObservation> observations;

  // Where a point should be now: its track moved on by its velocity (for at
  // most 0.2 s); a lost point is searched for where it was last seen, one never
  // seen where the rest pose has it.
  glm::dvec3 predicted(RigPoint p, std::int64_t t_us) const {
    const Track& tr = tracks[static_cast<int>(p)];
    if (!tr.tracked) return tr.ever_seen ? tr.position : rest_point(p, body);
    const double dt = std::clamp(static_cast<double>(t_us - tr.seen_us) * 1e-6, 0.0, 0.2);
    return tr.position + tr.velocity * dt;
  }
  // Camera i's ray through a (distorted) pixel: its centre and a unit direction, world frame.
  std::pair<glm::dvec3, glm::dvec3> ray(int i, const glm::dvec2& px) const {
    const CameraModel& cam = cameras[static_cast<std::size_t>(i)];
    const glm::dvec2 ideal = undistort_pixel(cam, px);
    const glm::dvec3 ray_cam =
        glm::normalize(glm::dvec3((ideal.x - cam.cx) / cam.fx, (ideal.y - cam.cy) / cam.fy, 1.0));
    return {centres[static_cast<std::size_t>(i)], glm::transpose(cam.rotation) * ray_cam};
  }
  // How far along a single camera's ray (from `origin`, unit `dir`) a point
  // lies, from the body (the head's depth comes from its size instead):
  // - torso and hips stand under the head (or the torso): the ray's point
  //   nearest that vertical line;
  // - a foot seen looking down stands on the floor: where the ray meets it
  //   (the shoe's blob is mostly its lower edge and the toe; measured on the
  //   closed loop, this lands within 3 cm where the shoe-centre height lands
  //   9 cm short);
  // - a hand is within arm's reach of its shoulder: where the ray meets the
  //   reach sphere, the crossing nearer the hand's prediction (one camera
  //   cannot tell a bent arm from a straight one, so arms read as extended);
  // - otherwise (nothing to hang from yet) the prediction's depth.
  // A point triangulated within the last kLostAfterUs (a second camera lost it
  // for a moment) keeps its prediction's depth: that is better than any of these.
  double one_view_depth(RigPoint p, const glm::dvec3& origin, const glm::dvec3& dir,
                        std::int64_t t_us) const {
    const double sc = body.scale();
    const double from_prediction = std::max(0.1, glm::dot(predicted(p, t_us) - origin, dir));
    const Track& self = tracks[static_cast<int>(p)];
    if (self.tracked && self.triangulated_us >= 0 && t_us - self.triangulated_us <= kLostAfterUs)
      return from_prediction;
    const Track& head = tracks[static_cast<int>(RigPoint::head)];
    const Track& torso = tracks[static_cast<int>(RigPoint::torso)];
    const auto under = [&](const glm::dvec3& above) {
      const glm::dvec2 d(dir.x, dir.z), w(above.x - origin.x, above.z - origin.z);
      const double dd = glm::dot(d, d);
      return dd > 1e-6 ? std::max(0.1, glm::dot(d, w) / dd) : from_prediction;
    };
    switch (p) {
      case RigPoint::head:
        return from_prediction;
      case RigPoint::torso:
        return head.tracked ? under(head.position) : from_prediction;
      case RigPoint::hips:
        return torso.tracked ? under(torso.position) : head.tracked ? under(head.position) : from_prediction;
      case RigPoint::left_foot:
      case RigPoint::right_foot: {
        if (dir.y < -0.05 && origin.y > 0.0) return -origin.y / dir.y;
        return torso.tracked ? under(torso.position) : from_prediction;
      }
      case RigPoint::left_hand:
      case RigPoint::right_hand: {
        if (!head.tracked || !torso.tracked) return from_prediction;
        const glm::dvec3 axis = head.position - torso.position;
        if (glm::length(axis) < 0.05) return from_prediction;
        const glm::dvec3 up = glm::normalize(axis);
        glm::dvec3 forward = facing.tracked ? facing.position : glm::dvec3(0.0, 0.0, 1.0);
        forward -= up * glm::dot(forward, up);
        forward = glm::length(forward) > 1e-6 ? glm::normalize(forward) : glm::dvec3(0.0, 0.0, 1.0);
        const double side = p == RigPoint::left_hand ? 1.0 : -1.0;
        const glm::dvec3 shoulder = torso.position + up * (kShoulderUp * sc) +
                                    glm::normalize(glm::cross(up, forward)) * (side * kShoulderOut * sc);
        const double reach = (kUpperArm + kForearm + kHandCentre) * sc;
        // |origin + t·dir − shoulder| = reach: t = b ± √(b² − c).
        const glm::dvec3 m = origin - shoulder;
        const double b = -glm::dot(m, dir);
        const double disc = b * b - (glm::dot(m, m) - reach * reach);
        if (disc < 0.0) return std::max(0.1, b);  // the ray passes beyond reach: its nearest point
        const double near = b - std::sqrt(disc), far = b + std::sqrt(disc);
        const double t = std::abs(near - from_prediction) <= std::abs(far - from_prediction) ? near : far;
        return std::max(0.1, t);
      }
    }
    return from_prediction;
  }
  // Hands move fastest (a hand thrown up crosses a metre in a third of a
  // second), so their gate is wider.
  double gate(RigPoint p) const {
    if (!tracks[static_cast<int>(p)].tracked) return options.acquire_gate_px;
    return p == RigPoint::left_hand || p == RigPoint::right_hand ? options.hand_gate_px : options.gate_px;
  }

  // Assigns up to blobs.count blobs to `points`, each blob to at most one point,
  // minimising the summed pixel distance; an unassigned point costs its gate.
  template <std::size_t N>
  void associate(int cam, const std::array<RigPoint, N>& points, const CameraBlobs::ClassBlobs& cls,
                 std::int64_t t_us, std::array<int, N>& chosen) const {
    std::array<std::optional<glm::dvec2>, N> expect{};
    for (std::size_t i = 0; i < N; ++i) expect[i] = project(cameras[cam], predicted(points[i], t_us));
    double best = std::numeric_limits<double>::infinity();
    std::array<int, N> pick{};
    pick.fill(-1);
    chosen.fill(-1);
    // N <= 3 points and <= 4 blobs: at most 5^3 combinations.
    const int options_per_point = cls.count + 1;
    int combos = 1;
    for (std::size_t i = 0; i < N; ++i) combos *= options_per_point;
    for (int code = 0; code < combos; ++code) {
      int c = code;
      double cost = 0.0;
      bool ok = true;
      unsigned used = 0;
      for (std::size_t i = 0; i < N && ok; ++i) {
        const int b = c % options_per_point - 1;
        c /= options_per_point;
        pick[i] = b;
        const double g = gate(points[i]);
        if (b < 0) {
          cost += g;
          continue;
        }
        if ((used & (1u << b)) != 0 || !expect[i]) {
          ok = false;
          break;
        }
        used |= 1u << b;
        const double d =
            std::sqrt(dist2(*expect[i], glm::dvec2(cls.blobs[static_cast<std::size_t>(b)].centroid)));
        if (d > g) ok = false;
        cost += d;
      }
      if (ok && cost < best) {
        best = cost;
        chosen = pick;
      }
    }
  }
};

CameraRig::CameraRig(std::unique_ptr<State> state) : s_(std::move(state)) {}
CameraRig::CameraRig(CameraRig&&) noexcept = default;
CameraRig& CameraRig::operator=(CameraRig&&) noexcept = default;
CameraRig::~CameraRig() = default;

Expected<CameraRig> CameraRig::create(std::vector<CameraModel> cameras, ColourModel colours,
                                      BodyDimensions body, RigOptions options) {
  if (cameras.empty() || cameras.size() > static_cast<std::size_t>(kMaxRigCameras)) {
    return fail("acquire: a camera rig needs 1 to " + std::to_string(kMaxRigCameras) + " cameras, not " +
                std::to_string(cameras.size()));
  }
  if (!(body.height_m > 0.5 && body.height_m < 2.5)) {
    return fail("acquire: a body height of " + std::to_string(body.height_m) + " m is outside 0.5..2.5 m");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const CameraModel& c = cameras[i];
    if (c.width <= 0 || c.height <= 0 || !(c.fx > 0.0) || !(c.fy > 0.0)) {
      return fail("acquire: " + camera_label(c, static_cast<int>(i)) + " has no image size or focal length");
    }
    if (!c.name.empty() && !names.insert(c.name).second) {
      return fail("acquire: two cameras of the rig are both called \"" + c.name + "\"");
    }
  }
  auto s = std::make_unique<State>();
  s->colours = colours;
  s->body = body;
  s->options = options;
  for (const CameraModel& c : cameras) {
    s->projections.push_back(projection_matrix(c));
    s->centres.push_back(camera_centre(c));
    s->trackers.emplace_back(colours);
  }
  s->cameras = std::move(cameras);
  const std::size_t n = s->cameras.size();
  s->blobs.resize(n);
  s->seen.resize(n);
  s->head_width_px.resize(n);
  s->face_px.resize(n);
  s->observations.reserve(n);
  for (Track& t : s->tracks) t.filter = OneEuroFilter(options.filter);
  s->facing.filter = OneEuroFilter(options.filter);
  return CameraRig(std::move(s));
}

const std::vector<CameraModel>& CameraRig::cameras() const { return s_->cameras; }
const ColourModel& CameraRig::colours() const { return s_->colours; }
const BodyDimensions& CameraRig::body() const { return s_->body; }
const RigFrameStats& CameraRig::last_stats() const { return s_->stats; }
const CameraBlobs& CameraRig::last_blobs(int i) const { return s_->blobs[static_cast<std::size_t>(i)]; }

void CameraRig::reset() {
  for (Track& t : s_->tracks) {
    t.tracked = false;
    t.ever_seen = false;
    t.filter.reset();
  }
  s_->facing.tracked = false;
  s_->facing.filter.reset();
}

Status CameraRig::process(std::span<const ImageView> images, std::int64_t t_us, body::BodyFrame& out) {
  State& s = *s_;
  const int n = static_cast<int>(s.cameras.size());
  if (static_cast<int>(images.size()) != n) {
    return fail("acquire: the rig has " + std::to_string(n) + " cameras but was given " +
                std::to_string(images.size()) + " images");
  }
  for (int i = 0; i < n; ++i) {
    const CameraModel& c = s.cameras[static_cast<std::size_t>(i)];
    if (images[static_cast<std::size_t>(i)].width != c.width ||
        images[static_cast<std::size_t>(i)].height != c.height) {
      return fail("acquire: " + camera_label(c, i) + ": a " +
                  std::to_string(images[static_cast<std::size_t>(i)].width) + "x" +
                  std::to_string(images[static_cast<std::size_t>(i)].height) + " frame from a " +
                  std::to_string(c.width) + "x" + std::to_string(c.height) + " camera");
    }
  }
  // Where to look: round every point's predicted pixel, with room for a
  // hand thrown up or out; the whole frame until every point is tracked.
  bool all_tracked = true;
  for (const Track& t : s.tracks) all_tracked = all_tracked && t.tracked;
  for (int i = 0; i < n; ++i) {
    std::optional<PixelRect> region;
    if (all_tracked && s.options.search_margin_px > 0.0) {
      glm::dvec2 lo(1e9), hi(-1e9);
      bool ok = true;
      for (int p = 0; p < kRigPointCount && ok; ++p) {
        const auto e =
            project(s.cameras[static_cast<std::size_t>(i)], s.predicted(static_cast<RigPoint>(p), t_us));
        ok = e.has_value();
        if (e) {
          lo = glm::min(lo, *e);
          hi = glm::max(hi, *e);
        }
      }
      if (ok) {
        const double m = s.options.search_margin_px;
        const int x0 = static_cast<int>(std::floor(lo.x - m)), y0 = static_cast<int>(std::floor(lo.y - m));
        const int x1 = static_cast<int>(std::ceil(hi.x + m)), y1 = static_cast<int>(std::ceil(hi.y + m));
        region = PixelRect{x0, y0, x1 - x0, y1 - y0};
      }
    }
    if (Status st = s.trackers[static_cast<std::size_t>(i)].detect(
            images[static_cast<std::size_t>(i)], camera_label(s.cameras[static_cast<std::size_t>(i)], i),
            s.blobs[static_cast<std::size_t>(i)], region);
        !st.ok())
      return st;
  }

  // Associate blobs with points, camera by camera.
  constexpr std::array<RigPoint, 3> kSkinPoints = {RigPoint::head, RigPoint::left_hand, RigPoint::right_hand};
  constexpr std::array<RigPoint, 2> kShoePoints = {RigPoint::left_foot, RigPoint::right_foot};
  for (int i = 0; i < n; ++i) {
    const auto ci = static_cast<std::size_t>(i);
    auto& seen = s.seen[ci];
    seen.fill(std::nullopt);
    s.head_width_px[ci].reset();
    s.face_px[ci].reset();
    const CameraBlobs& b = s.blobs[ci];
    std::array<int, 3> skin{};
    s.associate(i, kSkinPoints, b[BlobClass::skin], t_us, skin);
    for (std::size_t k = 0; k < 3; ++k) {
      if (skin[k] < 0) continue;
      const Blob& blob = b[BlobClass::skin].blobs[static_cast<std::size_t>(skin[k])];
      seen[static_cast<int>(kSkinPoints[k])] = glm::dvec2(blob.centroid);
      if (kSkinPoints[k] == RigPoint::head) {
        s.head_width_px[ci] = glm::dvec2(blob.box.width, blob.box.height);
        if (b.face_feature_area[static_cast<std::size_t>(skin[k])] > 0.0f) {
          s.face_px[ci] = glm::dvec2(b.face_features[static_cast<std::size_t>(skin[k])]);
        }
      }
    }
    std::array<int, 2> shoes{};
    s.associate(i, kShoePoints, b[BlobClass::shoes], t_us, shoes);
    for (std::size_t k = 0; k < 2; ++k) {
      if (shoes[k] >= 0)
        seen[static_cast<int>(kShoePoints[k])] =
            glm::dvec2(b[BlobClass::shoes].blobs[static_cast<std::size_t>(shoes[k])].centroid);
    }
    auto core = [&](RigPoint p, bool has, glm::vec2 px) {
      if (!has) return;
      const auto e = project(s.cameras[ci], s.predicted(p, t_us));
      if (e && std::sqrt(dist2(*e, glm::dvec2(px))) <= s.gate(p)) seen[static_cast<int>(p)] = glm::dvec2(px);
    };
    core(RigPoint::torso, b.has_torso_core, b.torso_core);
    core(RigPoint::hips, b.has_hips_core, b.hips_core);
  }

  // Triangulate (or place on one ray) and filter every point.
  s.stats = RigFrameStats{};
  s.stats.cameras = n;
  std::array<double, kRigPointCount> confidence{};
  std::array<int, kRigPointCount> views{};
  // The head first, then what hangs from it, so a point seen by one camera
  // only can be placed against the points already placed this frame.
  constexpr std::array<RigPoint, kRigPointCount> kOrder = {
      RigPoint::head,       RigPoint::torso,     RigPoint::hips,      RigPoint::left_foot,
      RigPoint::right_foot, RigPoint::left_hand, RigPoint::right_hand};
  for (const RigPoint point : kOrder) {
    const int p = static_cast<int>(point);
    s.observations.clear();
    int single = -1;
    for (int i = 0; i < n; ++i) {
      const auto& px = s.seen[static_cast<std::size_t>(i)][static_cast<std::size_t>(p)];
      if (!px) continue;
      s.observations.push_back(ViewObservation{s.projections[static_cast<std::size_t>(i)],
                                               undistort_pixel(s.cameras[static_cast<std::size_t>(i)], *px),
                                               1.0});
      single = i;
    }
    views[static_cast<std::size_t>(p)] = static_cast<int>(s.observations.size());
    std::optional<glm::dvec3> measured;
    if (s.observations.size() >= 2) {
      if (auto tri = triangulate_robust(s.observations, s.options.outlier_px)) {
        measured = tri->point;
        confidence[static_cast<std::size_t>(p)] = 1.0;
        s.tracks[static_cast<std::size_t>(p)].triangulated_us = t_us;
      }
    }
    // A shoe on the floor (not triangulated, or triangulated low): where each
    // camera's ray through its blob meets the floor, averaged. Blob centroids
    // of a shoe seen from above and from the front are not one point, so
    // triangulating them lands centimetres behind and below the shoe; the
    // floor crossing of each ray lands on it.
    if ((point == RigPoint::left_foot || point == RigPoint::right_foot) &&
        (!measured || measured->y < rest_point(point, s.body).y + kFootLiftedM)) {
      glm::dvec3 sum(0.0);
      int crossings = 0;
      for (int i = 0; i < n; ++i) {
        const auto& px = s.seen[static_cast<std::size_t>(i)][static_cast<std::size_t>(p)];
        if (!px) continue;
        const auto [origin, dir] = s.ray(i, *px);
        if (dir.y < -0.05 && origin.y > 0.0) {
          sum += origin + dir * (-origin.y / dir.y);
          ++crossings;
        }
      }
      if (crossings > 0) {
        measured = sum / static_cast<double>(crossings);
        confidence[static_cast<std::size_t>(p)] = crossings >= 2 ? 1.0 : 0.5;
      }
    }
    if (!measured && single >= 0) {
      // One view: the point lies on this ray; its depth comes from the body.
      const CameraModel& cam = s.cameras[static_cast<std::size_t>(single)];
      const auto [origin, dir] =
          s.ray(single, *s.seen[static_cast<std::size_t>(single)][static_cast<std::size_t>(p)]);
      // The head's size gives its distance along the optical axis; the ray's
      // camera-frame z turns that into a distance along the ray.
      const auto& wh = s.head_width_px[static_cast<std::size_t>(single)];
      const std::optional<double> head_depth =
          point == RigPoint::head && wh && wh->x > 2.0
              ? std::optional<double>(cam.fx * kHeadWidth * s.body.scale() / wh->x / (cam.rotation * dir).z)
              : std::nullopt;
      measured = origin + dir * (head_depth ? *head_depth : s.one_view_depth(point, origin, dir, t_us));
      confidence[static_cast<std::size_t>(p)] = 0.5;
    }
    Track& tr = s.tracks[static_cast<std::size_t>(p)];
    if (measured) {
      glm::dvec3 x = *measured;
      // From where the blobs are to the points the rig reports (rest_point).
      if (point == RigPoint::head) x.y += kHeadBlobBelowCentre * s.body.scale();
      if (point == RigPoint::torso) x.y -= kTorsoCoreAboveChest * s.body.scale();
      // Shoes stand on the floor, not in it: a shoe's centre is never lower
      // than it is standing (blob centroids of a shoe seen from above and
      // from the front triangulate below the floor).
      if (point == RigPoint::left_foot || point == RigPoint::right_foot)
        x.y = std::max(x.y, rest_point(point, s.body).y);
      if (s.options.filter_joints) x = tr.filter.filter(x, t_us);
      if (tr.tracked && t_us > tr.seen_us) {
        const double dt = static_cast<double>(t_us - tr.seen_us) * 1e-6;
        tr.velocity = 0.5 * tr.velocity + 0.5 * (x - tr.position) / dt;
      } else {
        tr.velocity = glm::dvec3(0.0);
      }
      tr.position = x;
      tr.seen_us = t_us;
      tr.tracked = true;
      tr.ever_seen = true;
    } else if (tr.tracked && t_us - tr.seen_us > kLostAfterUs) {
      tr.tracked = false;
      tr.filter.reset();
    }
  }

  // Facing: the yaw whose face point best explains the face features each camera saw.
  const glm::dvec3 head = s.tracks[static_cast<int>(RigPoint::head)].position;
  int face_views = 0;
  for (int i = 0; i < n; ++i) face_views += s.face_px[static_cast<std::size_t>(i)] ? 1 : 0;
  std::optional<glm::dvec3> facing;
  if (face_views > 0 && s.tracks[static_cast<int>(RigPoint::head)].tracked) {
    // Each eye sits on the front of the head; a camera sees the whites of the
    // eyes that face it, so a turned head shows one eye to a side camera and
    // the centroid moves less than the face does.
    const double sc = s.body.scale();
    const std::array<glm::dvec3, 2> eyes = {glm::dvec3(kEyeApart * sc, -kFaceDown * sc, kFaceForward * sc),
                                            glm::dvec3(-kEyeApart * sc, -kFaceDown * sc, kFaceForward * sc)};
    auto cost = [&](double yaw) {
      const double cy = std::cos(yaw), sy = std::sin(yaw);
      const auto turn = [&](glm::dvec3 v) {
        return glm::dvec3(v.x * cy + v.z * sy, v.y, -v.x * sy + v.z * cy);
      };
      double c = 0.0;
      for (int i = 0; i < n; ++i) {
        const auto ci = static_cast<std::size_t>(i);
        if (!s.face_px[ci]) continue;
        glm::dvec3 sum(0.0);
        int visible = 0;
        for (const glm::dvec3& e : eyes) {
          const glm::dvec3 at = head + turn(e);
          const glm::dvec3 normal = glm::normalize(turn(glm::dvec3(e.x, 0.0, e.z)));
          if (glm::dot(normal, glm::normalize(s.centres[ci] - at)) > kEyeVisibleCos) {
            sum += at;
            ++visible;
          }
        }
        if (visible == 0) {
          c += 1e5;  // this camera sees eyes, so the face cannot be turned away from it
          continue;
        }
        const auto px = project(s.cameras[ci], sum / static_cast<double>(visible));
        c += px ? dist2(*px, *s.face_px[ci]) : 1e6;
      }
      return c;
    };
    constexpr double kDeg = std::numbers::pi / 180.0;
    double best_yaw = 0.0, best = std::numeric_limits<double>::infinity();
    for (int d = -180; d < 180; d += 4) {
      const double c = cost(d * kDeg);
      if (c < best) {
        best = c;
        best_yaw = d * kDeg;
      }
    }
    for (double d = -4.0; d <= 4.0; d += 0.5) {
      const double c = cost(best_yaw + d * kDeg);
      if (c < best) {
        best = c;
        best_yaw += d * kDeg;
        d = -4.0;  // re-centre the fine search on the better yaw
      }
    }
    facing = glm::dvec3(std::sin(best_yaw), 0.0, std::cos(best_yaw));
  }
  double facing_conf = 0.0;
  if (facing) {
    glm::dvec3 f = s.options.filter_joints ? s.facing.filter.filter(*facing, t_us) : *facing;
    if (glm::length(f) > 1e-6) f = glm::normalize(f);
    s.facing.position = f;
    s.facing.seen_us = t_us;
    s.facing.tracked = true;
    facing_conf = face_views >= 2 ? 1.0 : 0.7;
  } else if (s.facing.tracked && t_us - s.facing.seen_us > kLostAfterUs) {
    s.facing.tracked = false;
    s.facing.filter.reset();
  }

  // The joints the rig solves: shoulders and hips from the torso and pelvis,
  // elbows and knees by two-bone IK.
  const double sc = s.body.scale();
  const auto pos = [&](RigPoint p) { return s.tracks[static_cast<int>(p)].position; };
  const auto ok = [&](RigPoint p) { return s.tracks[static_cast<int>(p)].tracked; };
  glm::dvec3 up(0.0, 1.0, 0.0);
  if (ok(RigPoint::head) && ok(RigPoint::torso) &&
      glm::length(pos(RigPoint::head) - pos(RigPoint::torso)) > 0.05)
    up = glm::normalize(pos(RigPoint::head) - pos(RigPoint::torso));
  // The body's own axes: sideways from the feet when they stand apart (the
  // head turns without the hips), else from the facing.
  glm::dvec3 forward = s.facing.tracked ? s.facing.position : glm::dvec3(0.0, 0.0, 1.0);
  forward = forward - up * glm::dot(forward, up);
  forward = glm::length(forward) > 1e-6 ? glm::normalize(forward) : glm::dvec3(0.0, 0.0, 1.0);
  glm::dvec3 left = glm::normalize(glm::cross(up, forward));
  if (ok(RigPoint::left_foot) && ok(RigPoint::right_foot)) {
    glm::dvec3 feet = pos(RigPoint::left_foot) - pos(RigPoint::right_foot);
    feet -= up * glm::dot(feet, up);
    if (glm::length(feet) > kFeetApartM * sc) {
      left = glm::normalize(feet);
      forward = glm::normalize(glm::cross(left, up));
    }
  }
  // Two-bone IK near full extension turns centimetres of error in the
  // measured reach into a knee or elbow thrown a decimetre out, and the ends
  // are blob centroids, good to a few centimetres. So a limb whose reach is
  // within kLimbSlack of its length is taken as straight, and a shorter one
  // bends as if its bones were that much shorter (continuous at the edge).
  const auto middle = [](const glm::dvec3& root, const glm::dvec3& end, double upper, double lower,
                         const glm::dvec3& hint) {
    const double chord = glm::length(end - root);
    const double scale = std::min(1.0, std::max(chord / (upper + lower), 1.0 - kLimbSlack));
    return solve_middle_joint(root, end, upper * scale, lower * scale, hint);
  };

  out = body::BodyFrame{};
  out.timestamp_us = t_us;
  auto put = [&](Joint j, RigPoint p) {
    if (!ok(p)) return;
    out[j].position = glm::vec3(pos(p));
    out[j].confidence =
        static_cast<float>(views[static_cast<int>(p)] > 0 ? confidence[static_cast<int>(p)] : 0.25);
    s.stats.views[static_cast<int>(j)] = views[static_cast<int>(p)];
  };
  put(Joint::head, RigPoint::head);
  put(Joint::torso, RigPoint::torso);
  put(Joint::left_hand, RigPoint::left_hand);
  put(Joint::right_hand, RigPoint::right_hand);
  put(Joint::left_foot, RigPoint::left_foot);
  put(Joint::right_foot, RigPoint::right_foot);
  for (int side = 0; side < 2; ++side) {
    const double sx = side == 0 ? 1.0 : -1.0;
    const RigPoint hand = side == 0 ? RigPoint::left_hand : RigPoint::right_hand;
    const RigPoint foot = side == 0 ? RigPoint::left_foot : RigPoint::right_foot;
    if (ok(RigPoint::torso) && ok(hand)) {
      const glm::dvec3 shoulder =
          pos(RigPoint::torso) + up * (kShoulderUp * sc) + left * (sx * kShoulderOut * sc);
      const glm::dvec3 reach = pos(hand) - shoulder;
      const glm::dvec3 wrist = glm::length(reach) > kHandCentre * sc
                                   ? pos(hand) - glm::normalize(reach) * (kHandCentre * sc)
                                   : pos(hand);
      // Elbows hang down and a little out and back.
      const glm::dvec3 hint = -up + left * (0.5 * sx) - forward * 0.3;
      const Joint elbow = side == 0 ? Joint::left_elbow : Joint::right_elbow;
      out[elbow].position = glm::vec3(middle(shoulder, wrist, kUpperArm * sc, kForearm * sc, hint));
      // A solved joint is as sure as the points it is solved from.
      out[elbow].confidence = std::min(out[Joint::torso].confidence,
                                       out[side == 0 ? Joint::left_hand : Joint::right_hand].confidence);
    }
    if (ok(RigPoint::hips) && ok(foot)) {
      const glm::dvec3 hip = pos(RigPoint::hips) - up * (kHipDown * sc) + left * (sx * kHipOut * sc);
      const glm::dvec3 ankle = pos(foot) + up * (kAnkleUp * sc);
      const Joint knee = side == 0 ? Joint::left_knee : Joint::right_knee;
      out[knee].position = glm::vec3(middle(hip, ankle, kThigh * sc, kShin * sc, forward));
      out[knee].confidence = std::min(out[Joint::torso].confidence > 0.0f ? 1.0f : 0.5f,
                                      out[side == 0 ? Joint::left_foot : Joint::right_foot].confidence);
    }
  }
  if (s.facing.tracked) {
    out.facing = glm::vec3(s.facing.position);
    out.facing_confidence = static_cast<float>(facing ? facing_conf : 0.25);
  }
  s.stats.facing_views = face_views;
  return {};
}

Status CameraRig::learn_from_calibration_pose(std::span<const ImageView> images, glm::dvec3 feet_at,
                                              bool keep_skin) {
  State& s = *s_;
  const int n = static_cast<int>(s.cameras.size());
  if (static_cast<int>(images.size()) != n) {
    return fail("acquire: the rig has " + std::to_string(n) + " cameras but the calibration pose has " +
                std::to_string(images.size()) + " images");
  }
  // First the height, from the head as the current colours see it (skin is
  // the default's, which fits most people), so the colours are sampled where
  // this person's body is.
  reset();
  body::BodyFrame frame;
  for (int k = 0; k < 3; ++k) {
    if (Status st = process(images, k, frame); !st.ok()) return st;
  }
  reset();
  if (frame[Joint::head].confidence < 1.0f) {
    return fail(
        "acquire: the calibration pose: fewer than two cameras see the head, so the height is unknown");
  }
  const double height = (frame[Joint::head].position.y - feet_at.y) / kHeadCentreOfHeight;
  if (!(height > 0.5 && height < 2.5)) {
    return fail("acquire: the calibration pose gives a height of " + std::to_string(height) +
                " m; is the person standing at the given spot?");
  }
  s.body.height_m = height;

  // Where to sample each colour on the T-posed default body: the middle of the
  // chest, the thighs, the shoes; the forehead and the backs of the hands.
  struct Spot {
    BlobClass cls;
    glm::dvec3 at;
    double half_m;
  };
  const double sc = s.body.scale();
  const std::array<Spot, 9> spots = {{
      {BlobClass::shirt, {0.0, 1.22 * sc, 0.10 * sc}, 0.05 * sc},
      {BlobClass::trousers, {0.09 * sc, 0.70 * sc, 0.07 * sc}, 0.025 * sc},
      {BlobClass::trousers, {-0.09 * sc, 0.70 * sc, 0.07 * sc}, 0.025 * sc},
      {BlobClass::shoes, {0.09 * sc, 0.05 * sc, 0.10 * sc}, 0.02 * sc},
      {BlobClass::shoes, {-0.09 * sc, 0.05 * sc, 0.10 * sc}, 0.02 * sc},
      {BlobClass::skin, {0.0, 1.69 * sc, 0.08 * sc}, 0.015 * sc},
      {BlobClass::skin, {0.0, 1.57 * sc, 0.085 * sc}, 0.012 * sc},
      {BlobClass::skin, {0.74 * sc, 1.40 * sc, 0.0}, 0.015 * sc},
      {BlobClass::skin, {-0.74 * sc, 1.40 * sc, 0.0}, 0.015 * sc},
  }};
  std::array<std::vector<HsvSample>, kBlobClassCount> samples;
  for (int i = 0; i < n; ++i) {
    const CameraModel& cam = s.cameras[static_cast<std::size_t>(i)];
    for (const Spot& spot : spots) {
      const glm::dvec3 world = spot.at + feet_at;
      const auto px = project(cam, world);
      if (!px) continue;
      const double depth = glm::length(world - s.centres[static_cast<std::size_t>(i)]);
      const int half = std::max(1, static_cast<int>(cam.fx * spot.half_m / depth));
      sample_hsv(images[static_cast<std::size_t>(i)], glm::vec2(*px), half,
                 samples[static_cast<std::size_t>(spot.cls)]);
    }
  }
  ColourModel learned = s.colours;
  for (int c = 0; c < kBlobClassCount; ++c) {
    const auto cls = static_cast<BlobClass>(c);
    if (cls == BlobClass::skin && keep_skin) continue;
    auto r = learn_range(samples[static_cast<std::size_t>(c)], blob_class_name(cls));
    if (!r.ok()) return r.error();
    learned[cls] = r.value();
  }
  s.colours = learned;
  for (BlobTracker& t : s.trackers) t.set_colours(learned);
  reset();
  return {};
}

}  // namespace rhp::acquire
