// Fuzz target for the raw body-part decoder (rhp/symbol/raw_motion.h).
// Arbitrary bytes must be refused cleanly (nothing left in the frame, a message
// naming the data) or decode to a frame that re-encodes to the very same bytes
// (the format has one encoding per rotation) and decodes back to the same
// rotations, each a unit quaternion. Any mismatch aborts.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include "rhp/symbol/raw_motion.h"

namespace {

[[noreturn]] void mismatch(const char* what) {
  std::fprintf(stderr, "raw_motion_fuzz: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  rhp::symbol::RawPartFrame frame;
  const rhp::Status st = rhp::symbol::decode_raw(bytes, frame);
  if (!st.ok()) {
    if (!frame.bones.empty() || !frame.parts.empty()) mismatch("a refused message left a frame behind");
    if (st.error().message.rfind("raw motion message: ", 0) != 0)
      mismatch("error message does not name the data");
    return 0;
  }
  if (frame.bones.size() != rhp::symbol::raw_bone_count(frame.parts))
    mismatch("decoded the wrong bone count");
  for (const auto& b : frame.bones) {
    const glm::quat& q = b.rotation;
    const float n = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
    if (!(std::fabs(n - 1.0f) < 1e-5f)) mismatch("decoded a rotation that is not unit length");
  }
  if (size != rhp::symbol::raw_message_size(frame.parts)) mismatch("decoded a message of the wrong size");

  std::vector<std::uint8_t> again;
  rhp::BinaryWriter w(again);
  rhp::symbol::encode_raw(frame, w);
  if (again.size() != size || !std::equal(again.begin(), again.end(), bytes.begin())) {
    mismatch("re-encoding gave different bytes");
  }
  rhp::symbol::RawPartFrame back;
  if (!rhp::symbol::decode_raw(again, back).ok()) mismatch("re-encoded bytes do not decode");
  if (!(back.parts == frame.parts) || back.bones.size() != frame.bones.size())
    mismatch("re-decoded other parts");
  for (std::size_t i = 0; i < frame.bones.size(); ++i) {
    if (!(back.bones[i] == frame.bones[i])) mismatch("re-decoded a different rotation");
  }
  return 0;
}
