// rhp::voice — voice activity detection, so that silence costs nothing: the
// sender sends frames only while speech is on, and the keyword spotter decodes
// only utterances. Loudness against an adaptive noise floor, with an onset
// count, a hangover and a pre-roll for the soft start of words.
#pragma once

#include <span>

#include "rhp/voice/audio_format.h"

namespace rhp::voice {

struct VadConfig {
  double min_speech_dbfs = -50.0;  // never speech below this, however quiet the room
  double above_noise_db = 10.0;    // speech is this far above the noise floor
  int onset_frames = 2;            // consecutive loud frames before speech turns on (a click is one frame)
  int hangover_frames = 15;        // quiet frames (300 ms) before it turns off: pauses inside a phrase
  int pre_roll_frames = 3;         // frames before the onset the sender also sends (word starts are soft)
};

class VoiceActivity {
 public:
  explicit VoiceActivity(VadConfig c = {});

  // Classifies one kFrameSamples frame (RHP_ASSERT on another size); true
  // while speech is on (from the onset through the hangover). The noise floor
  // starts at the first frame's level, follows quieter frames down fast and
  // louder ones up slowly (more slowly still while speech is on, so speech
  // does not raise its own threshold); the threshold is the larger of
  // min_speech_dbfs and floor + above_noise_db.
  bool update(std::span<const Sample> frame);

  bool speaking() const { return speaking_; }
  bool just_started() const { return just_started_; }  // the last update() turned speech on
  double noise_floor_dbfs() const { return floor_dbfs_; }
  double threshold_dbfs() const;
  int pre_roll_frames() const { return config_.pre_roll_frames; }
  // Frames the onset needed: the utterance began this many frames before the
  // frame that turned speech on (plus pre_roll_frames for the soft start).
  int onset_frames() const { return config_.onset_frames; }

 private:
  VadConfig config_;
  double floor_dbfs_ = kSilenceDb;
  bool have_floor_ = false;
  bool speaking_ = false;
  bool just_started_ = false;
  int loud_run_ = 0;   // consecutive frames above the threshold
  int quiet_run_ = 0;  // consecutive frames below it while speaking
};

}  // namespace rhp::voice
