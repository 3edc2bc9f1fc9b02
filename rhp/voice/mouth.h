// rhp::voice — how far a speaking avatar opens its mouth, from the loudness of
// the voice as it is played: an envelope of the 20 ms frame level mapped
// between a closed and an open level, quick to open and slower to close.
#pragma once

#include <span>

#include "rhp/voice/audio_format.h"

namespace rhp::voice {

struct MouthConfig {
  double closed_dbfs = -45.0;  // at or below: closed
  double open_dbfs = -15.0;    // at or above: wide open
  double attack_ms = 25.0;     // time constant opening (syllable onsets are fast)
  double release_ms = 90.0;    // time constant closing (a snapping jaw looks mechanical)
};

class MouthFromLoudness {
 public:
  explicit MouthFromLoudness(MouthConfig c = {});

  // Feeds one 20 ms frame (RHP_ASSERT on another size) as it is played;
  // returns the openness 0 (closed) .. 1 (wide) after it.
  float update(std::span<const Sample> frame);
  float openness() const { return openness_; }
  // The openness `dt_s` seconds after the last update(), eased toward the
  // last frame's target with the same attack/release: for 60 fps mouths
  // between 50 Hz audio frames. at(0) == openness().
  float at(double dt_s) const;

  // The target openness of a level: linear in dB between closed and open, clamped.
  double target_of(double dbfs) const;

 private:
  MouthConfig config_;
  float openness_ = 0.0F;
  double target_ = 0.0;
};

}  // namespace rhp::voice
