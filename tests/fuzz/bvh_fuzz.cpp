// Fuzz target for the BVH parser and clip builder (rhp/acquire/bvh.h).
// Arbitrary bytes must be refused with a message that names the source, or
// parse into data that builds (with inferred units, else with a unit scale of
// 1 so forward kinematics is always exercised) and poses its first and last
// frame without crashing. Any broken promise aborts.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "rhp/acquire/bvh.h"
#include "rhp/core/log.h"

namespace {

[[noreturn]] void mismatch(const char* what) {
  std::fprintf(stderr, "bvh_fuzz: %s\n", what);
  std::abort();
}

void check_refusal(const rhp::Error& e) {
  if (e.message.rfind("fuzz.bvh", 0) != 0) mismatch("error message does not name the source");
}

void exercise(const rhp::acquire::BvhClip& clip) {
  if (clip.frame_count() < 1) mismatch("a built clip has no frames");
  if (static_cast<int>(clip.joint_names().size()) != clip.joint_count())
    mismatch("joint names and joints differ");
  std::vector<glm::vec3> positions(static_cast<std::size_t>(clip.joint_count()));
  for (int frame : {0, clip.frame_count() - 1}) {
    clip.joint_positions(frame, positions);
    const rhp::body::BodyFrame f = clip.body_frame(frame);
    for (int j = 0; j < rhp::body::kJointCount; ++j) {
      const auto joint = static_cast<rhp::body::Joint>(j);
      const float confidence = f[joint].confidence;
      if (confidence != (clip.mapped(joint) ? 1.0f : 0.0f)) mismatch("confidence disagrees with the mapping");
    }
    if (f.facing_confidence != (clip.mapped(rhp::body::Joint::head) ? 1.0f : 0.0f)) {
      mismatch("facing confidence disagrees with the head mapping");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rhp::set_log_level(rhp::LogLevel::error);  // unmapped-joint warnings would flood the fuzzer's output
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto raw = rhp::acquire::parse_bvh(text, "fuzz.bvh");
  if (!raw) {
    check_refusal(raw.error());
    return 0;
  }
  if (raw->joints.empty() || raw->joints.size() > static_cast<std::size_t>(rhp::acquire::kMaxBvhJoints)) {
    mismatch("parsed a joint count outside the cap");
  }
  auto clip = rhp::acquire::BvhClip::build(*raw);
  if (!clip) {
    check_refusal(clip.error());
    clip = rhp::acquire::BvhClip::build(*raw, {.unit_scale = 1.0f});
    if (!clip) {
      check_refusal(clip.error());
      return 0;
    }
  }
  exercise(*clip);
  return 0;
}
