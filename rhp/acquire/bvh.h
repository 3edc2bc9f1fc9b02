// rhp::acquire — BVH motion replay: a BVH file (CMU, Mixamo, 3ds Max Biped,
// ...) is parsed into a plain RawBvh, built once into an immutable BvhClip
// (units resolved, body joints mapped by name), and replayed as BodyFrames.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rhp/acquire/body_source.h"
#include "rhp/body/body_frame.h"
#include "rhp/core/expected.h"

namespace rhp::acquire {

// Joints include end sites: a CMU skeleton has 31 joints and 5 end sites.
inline constexpr int kMaxBvhJoints = 256;
inline constexpr int kMaxBvhChannelsPerJoint = 6;
// Over nine hours at 30 Hz; longer takes are split by any sane exporter.
inline constexpr int kMaxBvhFrames = 1'000'000;
inline constexpr std::size_t kMaxBvhFileBytes = std::size_t{256} << 20;
inline constexpr std::size_t kMaxBvhJointNameLength = 128;
// A frame time of more than one second is not motion capture; 0 or less is nonsense.
inline constexpr double kMaxBvhFrameTimeS = 1.0;

enum class BvhChannel : std::uint8_t {
  x_position,
  y_position,
  z_position,
  x_rotation,
  y_rotation,
  z_rotation
};

// "Xposition" ... "Zrotation", as written in files.
std::string_view bvh_channel_name(BvhChannel c);

// Plain parsed data, in file units and degrees; build() checks its meaning.
struct RawBvhJoint {
  std::string name;  // an end site is named "<parent>/End Site"
  int parent = -1;   // index into RawBvh::joints; -1 for the root
  glm::vec3 offset{0.0f};
  std::vector<BvhChannel> channels;  // in the file's order, which is the rotation order
  bool end_site = false;
  int line = 0;  // of the ROOT / JOINT / End Site keyword, for messages
};

struct RawBvh {
  std::string source;               // file name, for messages
  std::vector<RawBvhJoint> joints;  // parents before children (the file's order)
  int frame_count = 0;
  double frame_time_s = 0;
  std::vector<float> values;  // frame-major; per frame the sum of every joint's channels
};

// Parses BVH text: HIERARCHY, one ROOT with JOINTs and End Sites (OFFSET,
// CHANNELS n ...), then MOTION, "Frames:", "Frame Time:" and one line of
// values per frame. Keywords are case-sensitive; any whitespace and CRLF are
// fine. Errors name "source:line:" and what was expected; a frame with the
// wrong number of values names the frame (counted from 0, as body_frame() does).
// Every count is capped (kMaxBvh...). Only one ROOT per file: a second is refused.
Expected<RawBvh> parse_bvh(std::string_view text, std::string_view source);

struct BvhOptions {
  // Metres per file unit; 0 = infer from the rest pose height (see BvhClip::build).
  float unit_scale = 0.0f;
};

// Metres per file unit inferred from the rest-pose height H (highest minus
// lowest joint, file units): 1–2.5 metres, 40–100 inches, 100–250 centimetres,
// 10–35 the CMU cgspeed conversion's units (0.056444 m). An error, asking for
// --unit-scale, for any other height. `source` is for the message.
Expected<float> infer_bvh_unit_scale(float rest_height, std::string_view source);

// Axes: BVH is Y-up, and a character that faces +Z has its left at +X — the
// site frame of body_frame.h — so positions are used as they are, only scaled.
class BvhClip {
 public:
  // Validates `raw` (tree shape, caps, value count, frame time, finite numbers),
  // resolves units, and maps body joints by name. A clip without a head or
  // hands still builds; unmapped() says what is missing.
  static Expected<BvhClip> build(const RawBvh& raw, const BvhOptions& options = {});

  int frame_count() const { return frame_count_; }
  double frame_time_s() const { return frame_time_s_; }
  const std::string& source() const { return source_; }
  int joint_count() const { return static_cast<int>(joints_.size()); }
  std::span<const std::string> joint_names() const { return names_; }
  float unit_scale() const { return unit_scale_; }

  // World positions (metres, site frame) of every BVH joint including end sites,
  // in joint_names() order. `out.size()` must be joint_count(); 0 <= frame <
  // frame_count(). No allocation.
  void joint_positions(int frame, std::span<glm::vec3> out) const;

  // The frame as body joints: timestamp_us = frame × frame time; mapped joints
  // confidence 1, unmapped 0; facing = the head's world rotation applied to +Z
  // when a head is mapped (BVH rest poses face +Z, so a head at rest faces +Z).
  // No allocation.
  body::BodyFrame body_frame(int frame) const;

  // Which BVH joint (index into joint_names()) feeds `j`, if any.
  std::optional<int> mapped(body::Joint j) const;
  // Body joints no BVH joint feeds, in body::Joint order.
  std::vector<body::Joint> unmapped() const;

 private:
  struct Joint {
    int parent = -1;
    glm::vec3 offset{0.0f};  // metres
    int first_value = 0;     // index of this joint's first channel within a frame
    int channel_count = 0;
    std::array<BvhChannel, kMaxBvhChannelsPerJoint> channels{};
  };
  // World rotation and position of every joint; both spans joint_count() long.
  void pose(int frame, std::span<glm::quat> rotation, std::span<glm::vec3> position) const;

  std::string source_;
  std::vector<Joint> joints_;
  std::vector<std::string> names_;
  int frame_count_ = 0;
  int values_per_frame_ = 0;
  double frame_time_s_ = 0;
  float unit_scale_ = 1.0f;
  std::vector<float> values_;                     // position channels already in metres
  std::array<int, body::kJointCount> mapping_{};  // BVH joint index, -1 = unmapped
};

// Reads and builds a BVH file; refuses files over kMaxBvhFileBytes. Errors name the path.
Expected<BvhClip> load_bvh(const std::string& path, const BvhOptions& options = {});

// Replays a clip on a clock: the first poll() starts the clip, and each poll
// appends every frame whose time (start + frame × frame time) has come since
// the last one, stamped with that time. A caller that stalls gets at most
// kMaxFramesPerPoll, the newest: replay keeps up with the clock rather than
// falling behind for good. Without looping, the clip ends after its last frame:
// finished() turns true and poll() returns ok with no frames (an ended clip is
// not a failure).
class BvhSource final : public BodySource {
 public:
  static constexpr int kMaxFramesPerPoll = 240;

  BvhSource(BvhClip clip, std::function<std::int64_t()> clock_us, bool loop);

  Status poll(std::vector<body::BodyFrame>& out) override;
  std::string name() const override { return "bvh: " + clip_.source(); }
  bool finished() const { return finished_; }
  const BvhClip& clip() const { return clip_; }

 private:
  BvhClip clip_;
  std::function<std::int64_t()> clock_us_;
  bool loop_ = false;
  bool started_ = false;
  bool finished_ = false;
  std::int64_t start_us_ = 0;
  std::int64_t next_frame_ = 0;  // frames released so far (counting loops)
};

}  // namespace rhp::acquire
