// rhp::acquire — sources of BodyFrames: a calibrated camera rig, a BVH file, a
// VMC (OSC) stream. They share one small interface so the game can fall back
// from one to the next when a source fails (a camera is unplugged, a tracker
// stops sending) without knowing which kind it holds.
#pragma once

#include <string>
#include <vector>

#include "rhp/body/body_frame.h"
#include "rhp/core/expected.h"

namespace rhp::acquire {

class BodySource {
 public:
  virtual ~BodySource() = default;

  // Appends the frames captured since the last call to `out`, oldest first,
  // with timestamps on the source's own clock (microseconds). Never blocks. An
  // error means the source has failed and will give no more frames (unplugged
  // camera, closed socket, unreadable file); its message names the source and
  // what happened. Frames appended before the failure are kept in `out`.
  virtual Status poll(std::vector<body::BodyFrame>& out) = 0;

  // What this source is, for logs and the HUD: "bvh: walk.bvh", "vmc: udp 39539".
  virtual std::string name() const = 0;
};

}  // namespace rhp::acquire
