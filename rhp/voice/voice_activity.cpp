#include "rhp/voice/voice_activity.h"

#include <algorithm>

#include "rhp/core/assert.h"

namespace rhp::voice {

namespace {
// Per-frame smoothing of the noise floor (20 ms frames). Down: half the gap a
// frame, so a pause after a loud room re-arms within ~100 ms. Up: 2 % a frame
// (time constant ~1 s) while quiet, 0.2 % (~10 s) while speech is on.
constexpr double kFloorDown = 0.5;
constexpr double kFloorUpQuiet = 0.02;
constexpr double kFloorUpSpeaking = 0.002;
}  // namespace

VoiceActivity::VoiceActivity(VadConfig c) : config_(c) {
  RHP_ASSERT(c.onset_frames >= 1 && c.hangover_frames >= 0 && c.pre_roll_frames >= 0,
             "VadConfig: onset_frames >= 1, hangover and pre-roll >= 0");
}

double VoiceActivity::threshold_dbfs() const {
  return std::max(config_.min_speech_dbfs, floor_dbfs_ + config_.above_noise_db);
}

bool VoiceActivity::update(std::span<const Sample> frame) {
  RHP_ASSERT(frame.size() == kFrameSamples, "VoiceActivity::update takes one 20 ms frame (320 samples)");
  const double level = level_dbfs(frame);
  just_started_ = false;
  if (!have_floor_) {
    floor_dbfs_ = level;
    have_floor_ = true;
  }
  const bool loud = level > threshold_dbfs();
  if (loud) {
    ++loud_run_;
    quiet_run_ = 0;
    if (!speaking_ && loud_run_ >= config_.onset_frames) {
      speaking_ = true;
      just_started_ = true;
    }
  } else {
    loud_run_ = 0;
    if (speaking_ && ++quiet_run_ > config_.hangover_frames) {
      speaking_ = false;
      quiet_run_ = 0;
    }
  }
  // The floor moves after the decision: this frame is judged against the room before it.
  if (level < floor_dbfs_) {
    floor_dbfs_ += (level - floor_dbfs_) * kFloorDown;
  } else {
    floor_dbfs_ += (level - floor_dbfs_) * (speaking_ ? kFloorUpSpeaking : kFloorUpQuiet);
  }
  floor_dbfs_ = std::max(floor_dbfs_, kSilenceDb);
  return speaking_;
}

}  // namespace rhp::voice
