// rhp::voice — WAV files in and out (libsndfile), so tests, bots and
// `rhp symbolize --audio` can speak. Files must already be RHP's one format,
// 16 kHz mono: other rates are refused with the command that converts them.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "rhp/core/expected.h"
#include "rhp/voice/audio_format.h"

namespace rhp::voice {

// Longer files are refused: ten minutes of 16 kHz int16 is 19 MB, far beyond
// any utterance a game or lesson needs.
inline constexpr double kMaxWavSeconds = 600.0;

// Reads a 16 kHz mono WAV (any sample format libsndfile reads: PCM 16/24/32,
// float; floats are clipped to int16). Refuses, naming the file: unreadable or
// not audio (libsndfile's own text), another rate, more than one channel,
// longer than kMaxWavSeconds.
Expected<std::vector<Sample>> read_wav(const std::string& path);

// The same from bytes in memory; `name` names them in messages. For fuzzing and
// tests. The bytes are only read during the call.
Expected<std::vector<Sample>> read_wav_bytes(std::span<const std::uint8_t> bytes, const std::string& name);

// Writes 16 kHz mono 16-bit PCM WAV (replacing the file); the error names it.
Status write_wav(const std::string& path, std::span<const Sample> samples);

}  // namespace rhp::voice
