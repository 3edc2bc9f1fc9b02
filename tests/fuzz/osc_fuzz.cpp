// Fuzz target for the VMC decoder (rhp/acquire/vmc.h). Each input is fed as a
// whole datagram and then, to reach states left by an earlier datagram, its
// second half (split at a 4-byte boundary, as OSC is aligned) as a second one.
// A refused datagram must name the source and append nothing; an accepted one
// appends at most one frame of finite positions and 0/1 confidences; the
// counters must add up. Any mismatch aborts.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include "rhp/acquire/vmc.h"

namespace {

[[noreturn]] void mismatch(const char* what) {
  std::fprintf(stderr, "osc_fuzz: %s\n", what);
  std::abort();
}

void feed(rhp::acquire::VmcDecoder& decoder, std::span<const std::uint8_t> bytes, std::int64_t us) {
  std::vector<rhp::body::BodyFrame> frames;
  const auto before = decoder.counters();
  const rhp::Status st = decoder.on_datagram(bytes, us, frames);
  const auto& after = decoder.counters();
  if (after.datagrams != before.datagrams + 1) mismatch("datagrams not counted");
  if (!st.ok()) {
    if (!frames.empty()) mismatch("a refused datagram appended a frame");
    if (st.error().message.rfind("vmc fuzz: datagram ", 0) != 0)
      mismatch("error message does not name the source");
    if (after.malformed != before.malformed + 1) mismatch("a refused datagram was not counted as malformed");
    if (after.unknown_addresses != before.unknown_addresses || after.unknown_bones != before.unknown_bones)
      mismatch("a refused datagram changed the unknown counters");
    return;
  }
  if (frames.size() > 1) mismatch("more than one frame from one datagram");
  if (after.frames != before.frames + frames.size()) mismatch("frames not counted");
  for (const auto& f : frames) {
    if (f.timestamp_us != us) mismatch("wrong timestamp");
    for (const auto& j : f.joints) {
      if (!std::isfinite(j.position.x) || !std::isfinite(j.position.y) || !std::isfinite(j.position.z))
        mismatch("non-finite joint position");
      if (j.confidence != 0.0f && j.confidence != 1.0f) mismatch("confidence not 0 or 1");
    }
    if (f.facing_confidence > 0.0f && std::abs(glm::length(f.facing) - 1.0f) > 1e-3f)
      mismatch("facing not unit");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rhp::acquire::VmcDecoder decoder("vmc fuzz");
  const std::span<const std::uint8_t> bytes(data, size);
  feed(decoder, bytes, 0);
  const std::size_t split = (size / 2) & ~std::size_t{3};
  feed(decoder, bytes.subspan(split), 1000);
  return 0;
}
