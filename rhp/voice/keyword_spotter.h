// rhp::voice — spoken words as symbols: CMU PocketSphinx (Debian's 0.8 with
// its en-us model) spots a scenario's tokens — the pointing game's "A" "B"
// "C", a lesson's whole cue lines — in a 16 kHz stream, for say(token).
// Utterances are cut by a VoiceActivity, so silence costs no decoding.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "rhp/core/expected.h"
#include "rhp/voice/audio_format.h"
#include "rhp/voice/voice_activity.h"

namespace rhp::voice {

// Bounds on what a scenario may ask to spot (the phrases come from scripts).
inline constexpr std::size_t kMaxPhrases = 256;
inline constexpr std::size_t kMaxPhraseWords = 32;
inline constexpr std::size_t kMaxNames = 64;
// An utterance longer than this is decided and a new one begun, so a stuck
// voice activity (a loud room) cannot grow the decoder's lattice without bound.
inline constexpr double kMaxUtteranceSeconds = 15.0;

enum class SpotterMode {
  // Per utterance, a JSGF grammar "one or more of the phrases"; decided when
  // the utterance ends (after the VAD's hangover). Measured more accurate on
  // espeak-ng speech (92 % vs 38 %), so the default.
  grammar,
  // PocketSphinx keyphrase search inside each utterance; a phrase is decided
  // as soon as its score passes kws_threshold (lower delay, but measured 38 %
  // right at best on espeak-ng's words: misses and false alarms on one-syllable words).
  keyphrase,
};

struct SpotterConfig {
  std::string model_dir = "";  // "" = Debian's en-us model (RHP_POCKETSPHINX_MODEL)
  SpotterMode mode = SpotterMode::grammar;
  // Keyphrase mode: the detection threshold per phrase (PocketSphinx's
  // /1e-N/). Measured on the 48 espeak-ng words of keyword_spotter_test.cpp:
  // 1e-30 6 %, 1e-20 29 %, 1e-10 38 %, 1e-5 33 %, 1e-1 38 %, 1 27 % — a single
  // letter ("a" is also the schwa AH) fires on anything; far below grammar mode.
  double kws_threshold = 1e-10;
  // Grammar mode: utterances shorter than this are not decoded (a cough, a click).
  double min_utterance_s = 0.12;
  // Grammar mode: words the grammar offers besides the phrases, so that noise,
  // a cough or a hesitation decodes as one of them rather than being forced
  // onto the nearest phrase (measured: without them 3 s of noise gave a
  // spurious "b"). Words of the phrases themselves are left out.
  std::vector<std::string> garbage_words = {"shh", "hmm"};
  // Grammar mode: the first utterance of a stream is decoded again after
  // PocketSphinx's live CMN has adapted to it (measured: a cold decoder hears
  // espeak-ng's first "A" as "b"). Still fragile: a lesson's first line can
  // come out as "shh" (see kWarmUpPasses in the .cpp).
  bool warm_up_first_utterance = true;
  // Grammar mode: every utterance decoded twice, the second time with the
  // CMN adapted to it (twice the CPU). Measured: no change on 115 s of
  // espeak-ng A/B/C, so off.
  bool second_pass = false;
  // Grammar mode: each utterance is decoded once more, whole, with the
  // model's batch CMN (its own cepstral mean), instead of the live CMN
  // carried over from earlier utterances. Measured: the live one hears
  // espeak-ng's "C" after an "A" as "b"; batch hears it as "c".
  bool batch_cmn = true;
  VadConfig vad = {};
};

struct SpottedWord {
  std::size_t token = 0;          // index into the phrases given
  double start_s = 0, end_s = 0;  // in the audio fed so far
  double decided_s = 0;           // audio time at which the spotter decided (for delay figures)
  double confidence = 0;          // PocketSphinx's posterior of the utterance (1 when it has none)
};

class KeywordSpotter {
 public:
  // `phrases`: the tokens' texts, normalised (lower case, punctuation
  // dropped); "{X}" placeholders match any one of `names` (each a few words,
  // e.g. "Mr. Green"). Refuses, naming the phrase and the word, a word not in
  // the dictionary; refuses missing model files ("pocketsphinx-en-us not
  // installed? no <path>"); refuses more than kMaxPhrases / kMaxNames / kMaxPhraseWords.
  static Expected<KeywordSpotter> create(std::span<const std::string> phrases,
                                         std::span<const std::string> names = {},
                                         const SpotterConfig& c = {});

  KeywordSpotter(KeywordSpotter&&) noexcept;
  KeywordSpotter& operator=(KeywordSpotter&&) noexcept;
  ~KeywordSpotter();

  // Feeds samples (any count; 16 kHz); words decided are appended to `out`.
  // A decoder failure is an error naming the audio time.
  Status process(std::span<const Sample> samples, std::vector<SpottedWord>& out);
  // End of input: decides what is pending (a partial last frame is padded with silence).
  Status flush(std::vector<SpottedWord>& out);

  // Seconds of audio fed so far.
  double time_s() const;

  struct Impl;

 private:
  explicit KeywordSpotter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace rhp::voice
