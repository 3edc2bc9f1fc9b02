// game::app — the local person's body as the game's input: an ordered chain of
// body sources (a camera rig, a VMC stream, a BVH file) whose frames are
// symbolised under the transfer rules in force. When the source in use fails
// (a camera unplugged, a socket error) the chain says so
// once, releases what that source held and falls back to the next; with none
// left, the keyboard and gamepad — which always work alongside — are the input.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <glm/vec2.hpp>
#include <memory>
#include <string>
#include <vector>

#include "rhp/acquire/body_source.h"
#include "rhp/core/expected.h"
#include "rhp/symbol/symbolizer.h"

namespace rhp::app {

// One link of the chain, as the command line names it:
//   camera:SRC[+SRC...]@cameras.yaml  cameras or video files and their calibration
//   vmc:PORT                          a VMC (OSC) stream on 127.0.0.1:PORT
//   bvh:FILE                          a BVH file played on the clock
// The message of a bad spec names it and shows the forms.
Expected<std::unique_ptr<acquire::BodySource>> open_body_source(const std::string& spec,
                                                                std::function<std::int64_t()> clock_us);

// Where each participant appears to a person sitting in front of a screen
// showing them at these pixels: the direction from the eye, 0.65 m from a
// 0.53 x 0.30 m screen (a 24" monitor), in the site frame.
std::vector<symbol::ViewTarget> screen_view(
    const std::vector<std::pair<symbol::ParticipantId, glm::vec2>>& pixels, int width, int height);

class BodyInput {
 public:
  // Opens every spec in order; one that cannot be opened is reported on
  // `log` (stderr) and left out, the rest still open. `situation` may be null.
  static BodyInput open(const std::vector<std::string>& specs, std::function<std::int64_t()> clock_us,
                        const symbol::Situation* situation, const std::vector<symbol::ViewTarget>& view,
                        std::FILE* log = stderr);
  // The same chain over sources already open, in order (what open() builds).
  static BodyInput over(std::vector<std::unique_ptr<acquire::BodySource>> sources,
                        const symbol::Situation* situation, const std::vector<symbol::ViewTarget>& view,
                        std::FILE* log = stderr);

  // Appends the symbols recognised since the last poll.
  void poll(std::vector<symbol::Symbol>& out);
  // The source in use ("none" when the chain is exhausted or empty).
  std::string source() const;
  bool active() const { return current_ < sources_.size(); }
  // How many sources failed and were left behind.
  int failures() const { return failures_; }

 private:
  BodyInput() = default;
  std::vector<std::unique_ptr<acquire::BodySource>> sources_;
  std::size_t current_ = 0;
  std::unique_ptr<symbol::Symbolizer> symbolizer_;
  std::vector<body::BodyFrame> frames_;
  std::vector<symbol::Recognized> edges_;
  std::int64_t last_us_ = 0;
  int failures_ = 0;
  std::FILE* log_ = stderr;
};

}  // namespace rhp::app
