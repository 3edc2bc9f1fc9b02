#include "rhp/motion/motion_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <utility>

#include "rhp/json/json_reader.h"

namespace rhp::motion {
namespace {

using json::Json;
using json::kOptional;
using json::kRequired;

constexpr int kFormatVersion = 1;
constexpr std::string_view kFormatName = "rhp.motion";
// A humanoid motion model is some tens of kilobytes; the caps keep a hostile
// file from costing more than a bounded parse.
constexpr std::size_t kMaxModelBytes = 4 << 20;
constexpr std::string_view kFileKind = "motion model";  // as messages name it: "... for a motion model"
constexpr std::size_t kMaxJsonDepth = 16;
constexpr std::size_t kMaxBonesPerKey = body::kBoneCount;
// A hold's first key must continue the outward's last, and its last key must
// close the loop; a few degrees of authoring slack show as no visible pop.
constexpr float kLoopToleranceDegrees = 2.0f;
constexpr double kMaxMentalOffset = 1.0;
constexpr float kRadToDeg = 57.2957795f;

std::string in_quotes(std::string_view s) { return "\"" + std::string(s) + "\""; }

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// --- parse -----------------------------------------------------------------

// An array of exactly N numbers.
template <std::size_t N>
bool numbers(json::Reader& p, const Json& j, const std::string& where, std::array<double, N>& out) {
  if (!j.is_array() || j.size() != N) {
    return p.error_at(where, "must be an array of " + std::to_string(N) + " numbers");
  }
  for (std::size_t i = 0; i < N; ++i) {
    if (!p.number(j[i], p.child(where, i), out[i])) return false;
  }
  return true;
}

// A rotation is [x, y, z, w], {"axis": [x, y, z], "deg": a} or {"euler_deg": [x, y, z]}.
bool parse_rotation(json::Reader& p, const Json& j, const std::string& where, std::array<double, 4>& out) {
  if (j.is_array()) return numbers<4>(p, j, where, out);
  if (!j.is_object()) {
    return p.error_at(where,
                      "must be a quaternion [x, y, z, w], {\"axis\": [x, y, z], \"deg\": a} or "
                      "{\"euler_deg\": [x, y, z]}");
  }
  if (j.contains("euler_deg")) {
    if (!p.only_keys(j, where, {"euler_deg"})) return false;
    std::array<double, 3> e{};
    if (!numbers<3>(p, j["euler_deg"], where + "/euler_deg", e)) return false;
    for (std::size_t i = 0; i < 3; ++i) {
      if (!std::isfinite(e[i]) || std::fabs(e[i]) > 3600.0) {
        return p.error_at(where + "/euler_deg/" + std::to_string(i),
                          "angle must be finite, within +-3600 degrees");
      }
    }
    const glm::quat q = from_euler_degrees(
        glm::vec3(static_cast<float>(e[0]), static_cast<float>(e[1]), static_cast<float>(e[2])));
    out = {q.x, q.y, q.z, q.w};
    return true;
  }
  if (!p.only_keys(j, where, {"axis", "deg"})) return false;
  const Json* axis = p.member(j, "axis", where, kRequired);
  const Json* deg = p.member(j, "deg", where, kRequired);
  if (axis == nullptr || deg == nullptr) return false;
  std::array<double, 3> a{};
  double d = 0.0;
  if (!numbers<3>(p, *axis, where + "/axis", a) || !p.number(*deg, where + "/deg", d)) return false;
  const double len = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  if (!std::isfinite(len) || len < 1e-9)
    return p.error_at(where + "/axis", "axis must be finite and non-zero");
  if (!std::isfinite(d) || std::fabs(d) > 3600.0) {
    return p.error_at(where + "/deg", "angle must be finite, within +-3600 degrees");
  }
  const double half = 0.5 * d * 3.14159265358979323846 / 180.0;
  const double s = std::sin(half) / len;
  out = {a[0] * s, a[1] * s, a[2] * s, std::cos(half)};
  return true;
}

bool parse_bones(json::Reader& p, const Json& j, const std::string& where, std::vector<RawRotation>& out) {
  if (!p.object(j, where)) return false;
  if (j.size() > kMaxBonesPerKey) {
    return p.error_at(where, std::to_string(j.size()) + " bones, but a humanoid has only " +
                                 std::to_string(body::kBoneCount));
  }
  // nlohmann's object is a std::map: bones come out sorted by name.
  for (auto it = j.begin(); it != j.end(); ++it) {
    RawRotation r;
    r.where = p.child(where, it.key());
    r.bone = it.key();
    if (!parse_rotation(p, it.value(), r.where, r.xyzw)) return false;
    out.push_back(std::move(r));
  }
  return true;
}

bool parse_timing(json::Reader& p, const Json& j, const std::string& where, std::array<double, 4>& out) {
  if (j.is_string()) {
    const std::string& name = j.get_ref<const std::string&>();
    struct Named {
      std::string_view name;
      Bezier curve;
    };
    constexpr Named kNamed[] = {{"linear", Bezier::linear()},
                                {"ease", Bezier::ease()},
                                {"ease-in", Bezier::ease_in()},
                                {"ease-out", Bezier::ease_out()},
                                {"ease-in-out", Bezier::ease_in_out()}};
    for (const Named& n : kNamed) {
      if (n.name == name) {
        out = {n.curve.x1, n.curve.y1, n.curve.x2, n.curve.y2};
        return true;
      }
    }
    return p.error_at(where, "unknown timing " + in_quotes(name) +
                                 " (linear, ease, ease-in, ease-out, ease-in-out, or [x1, y1, x2, y2])");
  }
  return numbers<4>(p, j, where, out);
}

bool parse_motion(json::Reader& p, const Json& j, const std::string& where, RawMotionModel::RawMotion& m) {
  m.where = where;
  m.present = true;
  if (!p.object(j, where) || !p.only_keys(j, where, {"frames", "timing", "keys"})) return false;
  const Json* frames = p.member(j, "frames", where, kRequired);
  if (frames == nullptr || !p.integer(*frames, where + "/frames", m.frames)) return false;
  m.timing_where = where + "/timing";
  if (const Json* t = p.member(j, "timing", where, kOptional)) {
    if (!parse_timing(p, *t, m.timing_where, m.timing)) return false;
  }
  const Json* keys = p.member(j, "keys", where, kRequired);
  if (keys == nullptr || !p.array(*keys, where + "/keys")) return false;
  if (keys->size() > kMaxKeysPerMotion) {
    return p.error_at(where + "/keys", std::to_string(keys->size()) + " keys, over the limit of " +
                                           std::to_string(kMaxKeysPerMotion));
  }
  for (std::size_t i = 0; i < keys->size(); ++i) {
    const Json& k = (*keys)[i];
    RawMotionModel::RawKey key;
    key.where = where + "/keys/" + std::to_string(i);
    if (!p.object(k, key.where) || !p.only_keys(k, key.where, {"frame", "bones"})) return false;
    const Json* frame = p.member(k, "frame", key.where, kRequired);
    if (frame == nullptr || !p.integer(*frame, key.where + "/frame", key.frame)) return false;
    if (const Json* bones = p.member(k, "bones", key.where, kOptional)) {
      if (!parse_bones(p, *bones, key.where + "/bones", key.bones)) return false;
    }
    m.keys.push_back(std::move(key));
  }
  return !p.failed();
}

bool parse_aim(json::Reader& p, const Json& j, const std::string& where, RawMotionModel::RawAim& a) {
  a.where = where;
  if (!p.object(j, where) || !p.only_keys(j, where, {"point", "look"})) return false;
  if (j.size() != 1) return p.error_at(where, "must have exactly one of \"point\" or \"look\"");
  if (const Json* pt = p.member(j, "point", where, kOptional)) {
    const std::string w = where + "/point";
    a.kind = "point";
    if (!p.object(*pt, w) || !p.only_keys(*pt, w, {"bone", "elbow", "tip"})) return false;
    return p.string_member(*pt, "bone", w, a.bone, kRequired) &&
           p.string_member(*pt, "elbow", w, a.elbow, kOptional) &&
           p.string_member(*pt, "tip", w, a.tip, kRequired);
  }
  const Json& look = j["look"];
  const std::string w = where + "/look";
  a.kind = "look";
  if (!p.object(look, w) || !p.only_keys(look, w, {"neck", "head", "neck_share"})) return false;
  return p.string_member(look, "neck", w, a.neck, kOptional) &&
         p.string_member(look, "head", w, a.head, kRequired) &&
         p.number_member(look, "neck_share", w, a.neck_share, kOptional);
}

bool parse_action(json::Reader& p, const Json& j, const std::string& where, RawMotionModel::RawAction& a) {
  a.where = where;
  if (!p.object(j, where) || !p.only_keys(j, where, {"outward", "homeward", "hold", "aim"})) return false;
  if (const Json* m = p.member(j, "outward", where, kRequired)) {
    if (!parse_motion(p, *m, where + "/outward", a.outward)) return false;
  } else {
    return false;
  }
  if (const Json* m = p.member(j, "homeward", where, kRequired)) {
    if (!parse_motion(p, *m, where + "/homeward", a.homeward)) return false;
  } else {
    return false;
  }
  if (const Json* m = p.member(j, "hold", where, kOptional)) {
    if (!parse_motion(p, *m, where + "/hold", a.hold)) return false;
  }
  if (const Json* m = p.member(j, "aim", where, kOptional)) {
    a.aim.emplace();
    if (!parse_aim(p, *m, where + "/aim", *a.aim)) return false;
  }
  return !p.failed();
}

Expected<RawMotionModel> parse_document(const Json& doc, std::string_view source) {
  json::Reader p(source);
  RawMotionModel raw;
  raw.source = std::string(source);
  if (!p.object(doc, "")) return p.error();
  if (!p.only_keys(doc, "", {"format", "version", "neutral", "mental_timing", "fusion_timing", "actions"})) {
    return p.error();
  }

  // The version is checked here as well as in build(): another version may be
  // shaped differently, and "unsupported version" says more than the first
  // unknown key would.
  if (!p.format_and_version(doc, kFormatName, kFormatVersion, raw.version)) return p.error();

  if (const Json* n = p.member(doc, "neutral", "", kOptional)) {
    if (!parse_bones(p, *n, "/neutral", raw.neutral)) return p.error();
  }
  if (const Json* mt = p.member(doc, "mental_timing", "", kOptional)) {
    if (!p.object(*mt, "/mental_timing")) return p.error();
    if (mt->size() > behavior::kMaxMentalParameters) {
      p.error_at("/mental_timing", std::to_string(mt->size()) + " parameters, over the limit of " +
                                       std::to_string(behavior::kMaxMentalParameters));
      return p.error();
    }
    for (auto it = mt->begin(); it != mt->end(); ++it) {
      RawMotionModel::RawMentalTiming t;
      t.where = p.child("/mental_timing", it.key());
      t.parameter = it.key();
      if (!numbers<4>(p, it.value(), t.where, t.offset)) return p.error();
      raw.mental_timing.push_back(std::move(t));
    }
  }
  raw.fusion_timing_where = "/fusion_timing";
  if (const Json* ft = p.member(doc, "fusion_timing", "", kOptional)) {
    if (!parse_timing(p, *ft, raw.fusion_timing_where, raw.fusion_timing)) return p.error();
  }
  const Json* actions = p.member(doc, "actions", "", kRequired);
  if (actions == nullptr || !p.object(*actions, "/actions")) return p.error();
  if (actions->size() > behavior::kMaxActions) {
    p.error_at("/actions", std::to_string(actions->size()) + " actions, over the limit of " +
                               std::to_string(behavior::kMaxActions));
    return p.error();
  }
  for (auto it = actions->begin(); it != actions->end(); ++it) {
    RawMotionModel::RawAction a;
    a.name = it.key();
    if (!parse_action(p, it.value(), p.child("/actions", it.key()), a)) return p.error();
    raw.actions.push_back(std::move(a));
  }
  return raw;
}

}  // namespace

// --- runtime -----------------------------------------------------------------

glm::quat sample_keys(std::span<const Key> keys, float u) {
  const std::size_t n = keys.size();
  if (!(u > keys[0].frame)) return keys[0].segment.start;  // NaN too
  if (u >= keys[n - 1].frame) return keys[n - 1].segment.start;
  std::size_t k = 0;
  while (keys[k + 1].frame <= u) ++k;  // stops before n-1: u < the last frame
  return rotate_along(keys[k].segment, (u - keys[k].frame) * keys[k].inv_span);
}

const BoneChannel* MotionClip::channel(body::Bone b) const {
  if ((bones_ & body::bone_bit(b)) == 0) return nullptr;
  for (const BoneChannel& c : channels_) {
    if (c.bone == b) return &c;
  }
  return nullptr;
}

glm::quat MotionClip::sample(body::Bone b, float u) const {
  const BoneChannel* c = channel(b);
  RHP_ASSERT(c != nullptr, "MotionClip::sample: the motion does not drive this bone");
  return sample_keys(keys(*c), u);
}

const ActionMotion& MotionModel::action(behavior::ActionId id) const {
  RHP_ASSERT(id < actions_.size(), "MotionModel::action: id out of range");
  return actions_[id];
}

std::optional<behavior::ActionId> MotionModel::find(std::string_view name) const {
  for (std::size_t i = 0; i < actions_.size(); ++i) {
    if (actions_[i].name == name) return static_cast<behavior::ActionId>(i);
  }
  return std::nullopt;
}

// --- build -------------------------------------------------------------------

enum class Role : std::uint8_t { outward, homeward, hold };

class MotionModelBuilder {
 public:
  MotionModelBuilder(const RawMotionModel& raw, const behavior::BehaviorModel& behavior)
      : raw_(raw), behavior_(behavior) {}

  Expected<MotionModel> run() {
    MotionModel m;
    m.source_ = raw_.source;
    m.behavior_checksum_ = behavior_.checksum();
    if (raw_.version != kFormatVersion) {
      return err("/version", json::unsupported_version(raw_.version, kFormatVersion));
    }

    // Neutral posture.
    body::BoneMask seen = 0;
    for (const RawRotation& r : raw_.neutral) {
      const auto bone = body::bone_from_vrm_name(r.bone);
      if (!bone)
        return err(r.where,
                   "unknown bone " + in_quotes(r.bone) + " (VRM humanoid names, e.g. \"rightUpperArm\")");
      if ((seen & body::bone_bit(*bone)) != 0)
        return err(r.where, "bone " + in_quotes(r.bone) + " given twice");
      seen |= body::bone_bit(*bone);
      glm::quat q;
      if (!rotation(r, q)) return error_;
      m.neutral_[*bone] = q;
    }
    neutral_ = &m.neutral_;

    // Mental timing, indexed like the behavior model's parameters.
    const auto params = behavior_.mental_parameters();
    m.mental_timing_.assign(params.size(), BezierOffset{});
    std::vector<bool> timed(params.size(), false);
    for (const auto& t : raw_.mental_timing) {
      std::size_t k = 0;
      while (k < params.size() && params[k].name != t.parameter) ++k;
      if (k == params.size()) {
        return err(t.where, "mental parameter " + in_quotes(t.parameter) + " is not in the behavior model " +
                                in_quotes(behavior_.source()));
      }
      if (timed[k]) return err(t.where, "mental parameter " + in_quotes(t.parameter) + " given twice");
      timed[k] = true;
      for (std::size_t i = 0; i < 4; ++i) {
        if (!(std::fabs(t.offset[i]) <= kMaxMentalOffset)) {
          return err(
              t.where + "/" + std::to_string(i),
              "offset " + number_text(t.offset[i]) + " is outside -1..1 (a control point lives in 0..1)");
        }
      }
      m.mental_timing_[k] = {static_cast<float>(t.offset[0]), static_cast<float>(t.offset[1]),
                             static_cast<float>(t.offset[2]), static_cast<float>(t.offset[3])};
    }

    if (!bezier(raw_.fusion_timing, raw_.fusion_timing_where, m.fusion_timing_)) return error_;

    // Actions, indexed like the behavior model's.
    const auto actions = behavior_.actions();
    std::vector<const RawMotionModel::RawAction*> by_id(actions.size(), nullptr);
    for (const auto& a : raw_.actions) {
      std::size_t id = 0;
      while (id < actions.size() && actions[id].name != a.name) ++id;
      if (id == actions.size()) {
        return err(a.where, "action " + in_quotes(a.name) + " is not in the behavior model " +
                                in_quotes(behavior_.source()));
      }
      if (by_id[id] != nullptr) return err(a.where, "action " + in_quotes(a.name) + " given twice");
      by_id[id] = &a;
    }
    for (std::size_t id = 0; id < actions.size(); ++id) {
      if (by_id[id] == nullptr) {
        return fail(raw_.source + ": action " + in_quotes(actions[id].name) +
                    " is in the behavior model but has no motion");
      }
    }
    m.actions_.resize(actions.size());
    for (std::size_t id = 0; id < actions.size(); ++id) {
      if (!build_action(*by_id[id], actions[id], m.actions_[id])) return error_;
    }
    return m;
  }

 private:
  Error err(const std::string& where, const std::string& what) {
    error_ = json::MessageStyle{}.error_at(raw_.source, where, what);
    return error_;
  }
  bool err_false(const std::string& where, const std::string& what) {
    err(where, what);
    return false;
  }

  bool rotation(const RawRotation& r, glm::quat& out) {
    double scale = 0.0;
    for (double c : r.xyzw) {
      scale = std::max(scale, std::fabs(c));
      if (!std::isfinite(c)) {
        return err_false(r.where, "quaternion [" + number_text(r.xyzw[0]) + ", " + number_text(r.xyzw[1]) +
                                      ", " + number_text(r.xyzw[2]) + ", " + number_text(r.xyzw[3]) +
                                      "] is not finite");
      }
    }
    if (!(scale > 1e-6)) return err_false(r.where, "quaternion is zero (or too short to normalise)");
    // Scaled first, so huge components neither overflow the length nor lose the direction.
    std::array<double, 4> v{};
    for (std::size_t i = 0; i < 4; ++i) v[i] = r.xyzw[i] / scale;
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
    out = glm::quat(static_cast<float>(v[3] / len), static_cast<float>(v[0] / len),
                    static_cast<float>(v[1] / len), static_cast<float>(v[2] / len));
    return true;
  }

  bool bezier(const std::array<double, 4>& c, const std::string& where, Bezier& out) {
    for (std::size_t i = 0; i < 4; ++i) {
      if (!(c[i] >= 0.0 && c[i] <= 1.0)) {
        static constexpr const char* kNames[] = {"x1", "y1", "x2", "y2"};
        return err_false(where, std::string("Bezier control ") + kNames[i] + " = " + number_text(c[i]) +
                                    " is outside 0..1 (f must be monotone from 0 to 1)");
      }
    }
    out = {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]),
           static_cast<float>(c[3])};
    return true;
  }

  bool bone_in(const MotionClip& clip, body::Bone b) const { return (clip.bones() & body::bone_bit(b)) != 0; }

  std::optional<body::Bone> aim_bone(const std::string& name, const std::string& where) {
    const auto b = body::bone_from_vrm_name(name);
    if (!b) err(where, "unknown bone " + in_quotes(name));
    return b;
  }

  static bool is_ancestor(body::Bone ancestor, body::Bone b) {
    for (auto p = body::parent(b); p; p = body::parent(*p)) {
      if (*p == ancestor) return true;
    }
    return false;
  }

  bool build_aim(const RawMotionModel::RawAim& raw, const MotionClip& outward, Aim& aim) {
    const std::string& w = raw.where;
    if (raw.kind == "point") {
      const auto bone = aim_bone(raw.bone, w + "/point/bone");
      if (!bone) return false;
      const auto tip = aim_bone(raw.tip, w + "/point/tip");
      if (!tip) return false;
      if (!bone_in(outward, *bone)) {
        return err_false(w + "/point/bone",
                         "bone " + in_quotes(raw.bone) + " is not driven by the outward motion");
      }
      if (!is_ancestor(*bone, *tip)) {
        return err_false(w + "/point/tip",
                         "bone " + in_quotes(raw.tip) + " is not below " + in_quotes(raw.bone));
      }
      aim.kind = Aim::Kind::point;
      aim.bone = *bone;
      aim.tip = *tip;
      if (!raw.elbow.empty()) {
        const auto elbow = aim_bone(raw.elbow, w + "/point/elbow");
        if (!elbow) return false;
        if (!bone_in(outward, *elbow)) {
          return err_false(w + "/point/elbow",
                           "bone " + in_quotes(raw.elbow) + " is not driven by the outward motion");
        }
        if (!is_ancestor(*bone, *elbow) || !is_ancestor(*elbow, *tip)) {
          return err_false(w + "/point/elbow", "bone " + in_quotes(raw.elbow) + " is not between " +
                                                   in_quotes(raw.bone) + " and " + in_quotes(raw.tip));
        }
        aim.elbow = *elbow;
      }
      return true;
    }
    const auto head = aim_bone(raw.head, w + "/look/head");
    if (!head) return false;
    if (!bone_in(outward, *head)) {
      return err_false(w + "/look/head",
                       "bone " + in_quotes(raw.head) + " is not driven by the outward motion");
    }
    aim.kind = Aim::Kind::look;
    aim.head = *head;
    if (!raw.neck.empty()) {
      const auto neck = aim_bone(raw.neck, w + "/look/neck");
      if (!neck) return false;
      if (body::parent(*head) != neck) {
        return err_false(w + "/look/neck",
                         "bone " + in_quotes(raw.neck) + " is not the parent of " + in_quotes(raw.head));
      }
      if (!bone_in(outward, *neck)) {
        return err_false(w + "/look/neck",
                         "bone " + in_quotes(raw.neck) + " is not driven by the outward motion");
      }
      aim.neck = *neck;
    }
    if (!(raw.neck_share >= 0.0 && raw.neck_share <= 1.0)) {
      return err_false(w + "/look/neck_share",
                       "neck_share " + number_text(raw.neck_share) + " is outside 0..1");
    }
    aim.neck_share = aim.neck ? static_cast<float>(raw.neck_share) : 0.0f;
    return true;
  }

  bool build_action(const RawMotionModel::RawAction& raw, const behavior::Action& action, ActionMotion& out) {
    out.name = raw.name;
    if (!raw.outward.present) return err_false(raw.where, "missing \"outward\"");
    if (!raw.homeward.present) return err_false(raw.where, "missing \"homeward\"");
    if (!build_clip(raw.outward, Role::outward, action, out.outward)) return false;
    if (!build_clip(raw.homeward, Role::homeward, action, out.homeward)) return false;
    if (raw.hold.present) {
      out.hold.emplace();
      if (!build_clip(raw.hold, Role::hold, action, *out.hold)) return false;
      if (!check_loop(raw.hold, out.outward, *out.hold)) return false;
    }
    if (raw.aim && !build_aim(*raw.aim, out.outward, out.aim)) return false;
    return true;
  }

  // A hold plays on from the outward's last posture and loops: it may drive
  // only what the outward drives, must start where the outward ends and end
  // where it starts.
  bool check_loop(const RawMotionModel::RawMotion& raw, const MotionClip& outward, const MotionClip& hold) {
    for (const BoneChannel& c : hold.channels()) {
      const std::string name(body::vrm_name(c.bone));
      const BoneChannel* o = outward.channel(c.bone);
      if (o == nullptr) {
        return err_false(raw.where,
                         "the hold drives bone " + in_quotes(name) + ", which the outward does not");
      }
      const auto hk = hold.keys(c);
      const auto ok = outward.keys(*o);
      const float start_gap = angle_between(ok[ok.size() - 1].segment.start, hk[0].segment.start) * kRadToDeg;
      if (start_gap > kLoopToleranceDegrees) {
        return err_false(raw.where, "bone " + in_quotes(name) + " starts the hold " + number_text(start_gap) +
                                        " degrees from where the outward ends (at most " +
                                        number_text(kLoopToleranceDegrees) + ")");
      }
      const float loop_gap = angle_between(hk[hk.size() - 1].segment.start, hk[0].segment.start) * kRadToDeg;
      if (loop_gap > kLoopToleranceDegrees) {
        return err_false(raw.where, "bone " + in_quotes(name) + " ends the hold loop " +
                                        number_text(loop_gap) + " degrees from where it starts (at most " +
                                        number_text(kLoopToleranceDegrees) + ")");
      }
    }
    return true;
  }

  bool build_clip(const RawMotionModel::RawMotion& raw, Role role, const behavior::Action& action,
                  MotionClip& clip) {
    const std::string& w = raw.where;
    if (raw.frames < 2 || raw.frames > kMaxMotionFrames) {
      return err_false(w + "/frames", "frames " + std::to_string(raw.frames) + " is outside 2.." +
                                          std::to_string(kMaxMotionFrames));
    }
    const auto frames = static_cast<std::uint16_t>(raw.frames);
    Bezier timing;
    if (!bezier(raw.timing, raw.timing_where, timing)) return false;
    if (raw.keys.empty()) return err_false(w + "/keys", "a motion needs at least one key");
    if (raw.keys.size() > kMaxKeysPerMotion) {
      return err_false(w + "/keys", std::to_string(raw.keys.size()) + " keys, over the limit of " +
                                        std::to_string(kMaxKeysPerMotion));
    }
    const std::int64_t last = frames - 1;
    for (std::size_t i = 0; i < raw.keys.size(); ++i) {
      const auto& k = raw.keys[i];
      if (i == 0 && k.frame != 0) {
        return err_false(k.where + "/frame",
                         "the first key is at frame " + std::to_string(k.frame) + "; it must be at frame 0");
      }
      if (i > 0 && k.frame <= raw.keys[i - 1].frame) {
        return err_false(k.where + "/frame",
                         "frame " + std::to_string(k.frame) + " is not after the previous key's " +
                             std::to_string(raw.keys[i - 1].frame) + " (frames must increase strictly)");
      }
      if (k.frame > last) {
        return err_false(k.where + "/frame", "frame " + std::to_string(k.frame) + " is past the last frame " +
                                                 std::to_string(last) + " of a " + std::to_string(frames) +
                                                 "-frame motion");
      }
    }
    if (raw.keys.size() >= 2 && raw.keys.back().frame != last) {
      return err_false(raw.keys.back().where + "/frame",
                       "the last key is at frame " + std::to_string(raw.keys.back().frame) + "; a " +
                           std::to_string(frames) + "-frame motion must end with a key at frame " +
                           std::to_string(last));
    }

    // Gather each bone's authored keys (frame, rotation), in key order.
    struct Given {
      float frame;
      glm::quat q;
    };
    std::array<std::vector<Given>, body::kBoneCount> given;
    const body::BoneMask allowed = body::bones_of(action.parts);
    for (const auto& k : raw.keys) {
      body::BoneMask in_key = 0;
      for (const RawRotation& r : k.bones) {
        const auto bone = body::bone_from_vrm_name(r.bone);
        if (!bone) {
          return err_false(
              r.where, "unknown bone " + in_quotes(r.bone) + " (VRM humanoid names, e.g. \"rightUpperArm\")");
        }
        if ((in_key & body::bone_bit(*bone)) != 0)
          return err_false(r.where, "bone " + in_quotes(r.bone) + " given twice");
        in_key |= body::bone_bit(*bone);
        if ((allowed & body::bone_bit(*bone)) == 0) {
          return err_false(r.where, "bone " + in_quotes(r.bone) + " (" +
                                        std::string(body::part_name(body::part_of(*bone))) +
                                        ") is not in the parts of action " + in_quotes(action.name) + " (" +
                                        body::to_string(action.parts) + ")");
        }
        glm::quat q;
        if (!rotation(r, q)) return false;
        given[body::index(*bone)].push_back({static_cast<float>(k.frame), q});
      }
    }

    clip.frames_ = frames;
    clip.timing_ = timing;
    clip.bones_ = 0;
    const auto& neutral = *neutral_;
    for (int i = 0; i < body::kBoneCount; ++i) {
      const auto bone = static_cast<body::Bone>(i);
      std::vector<Given>& keys = given[i];
      if (keys.empty()) {
        // A homeward brings every bone of its parts back, whatever moved it
        // (an outward, a fused homeward): unnamed bones go straight to neutral.
        if (role != Role::homeward || (allowed & body::bone_bit(bone)) == 0) continue;
        keys.push_back({0.0f, neutral[bone]});
      }
      // Every channel spans 0..M-1. Before its first key: outwards and
      // homewards start from the posture at hand (the runtime puts it into key 0,
      // so neutral is only a placeholder); a hold keeps its first key. After
      // its last key: a homeward ends at neutral, the others hold on.
      if (keys.front().frame != 0.0f) {
        keys.insert(keys.begin(), {0.0f, role == Role::hold ? keys.front().q : neutral[bone]});
      }
      if (keys.back().frame != static_cast<float>(last)) {
        keys.push_back({static_cast<float>(last), role == Role::homeward ? neutral[bone] : keys.back().q});
      }
      BoneChannel ch;
      ch.bone = bone;
      ch.first_key = static_cast<std::uint16_t>(clip.keys_.size());
      ch.key_count = static_cast<std::uint16_t>(keys.size());
      ch.constant = true;
      for (std::size_t k = 1; k < keys.size(); ++k) {
        // Consecutive keys on the same hemisphere: the segment then ends on the
        // next key's own sign, and w of Q_diff is never negative.
        if (glm::dot(keys[k].q, keys[k - 1].q) < 0.0f) keys[k].q = -keys[k].q;
        if (!(keys[k].q == keys[0].q)) ch.constant = false;
      }
      for (std::size_t k = 0; k < keys.size(); ++k) {
        Key key;
        key.frame = keys[k].frame;
        if (k + 1 < keys.size()) {
          key.inv_span = 1.0f / (keys[k + 1].frame - keys[k].frame);
          key.segment = make_segment(keys[k].q, keys[k + 1].q);
        } else {
          key.segment.start = keys[k].q;
        }
        clip.keys_.push_back(key);
      }
      clip.channels_.push_back(ch);
      clip.bones_ |= body::bone_bit(bone);
    }
    return true;
  }

  const RawMotionModel& raw_;
  const behavior::BehaviorModel& behavior_;
  const body::Pose* neutral_ = nullptr;
  Error error_;
};

Expected<RawMotionModel> parse_motion_model(std::string_view json_text, std::string_view source) {
  const std::string src(source);
  try {
    if (Status s = json::check_size(src, json_text.size(), kMaxModelBytes, kFileKind); !s) return s.error();
    Json doc;
    if (const auto e = json::parse(json_text, kMaxJsonDepth, doc)) {
      // Syntax errors say their line and column; a refused value (a number
      // overflow) says only what it was, so it gets the byte.
      const bool at_byte = e->kind == json::SyntaxError::Kind::out_of_range;
      return fail(src + ": " + e->message + (at_byte ? " (at byte " + std::to_string(e->byte) + ")" : ""));
    }
    return parse_document(doc, source);
  } catch (const std::exception& e) {
    // Only allocation failure should get here; the edge of the module stops it.
    return fail(src + ": cannot parse the motion model: " + e.what());
  }
}

Expected<MotionModel> build(const RawMotionModel& raw, const behavior::BehaviorModel& behavior) {
  try {
    return MotionModelBuilder(raw, behavior).run();
  } catch (const std::exception& e) {
    return fail(raw.source + ": cannot build the motion model: " + e.what());
  }
}

Expected<MotionModel> motion_model_from_text(std::string_view json_text, std::string_view source,
                                             const behavior::BehaviorModel& behavior) {
  auto raw = parse_motion_model(json_text, source);
  if (!raw) return raw.error();
  return build(*raw, behavior);
}

Expected<MotionModel> load_motion_model(const std::string& path, const behavior::BehaviorModel& behavior) {
  std::string text;
  try {
    if (Status s = json::read_file(path, kMaxModelBytes, kFileKind, text); !s) return s.error();
  } catch (const std::exception& e) {
    return fail(path + ": cannot read the motion model: " + e.what());
  }
  return motion_model_from_text(text, path, behavior);
}

}  // namespace rhp::motion
