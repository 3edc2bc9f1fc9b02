// rhp::voice — the one audio format inside RHP: 16 kHz mono 16-bit PCM in
// 20 ms frames. Speech recognition wants 16 kHz, Opus codes it as wideband,
// and one rate everywhere means no resampling between capture, codec,
// recogniser and playback (devices and files at other rates are refused or
// opened at this rate).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace rhp::voice {

inline constexpr int kSampleRate = 16'000;
inline constexpr int kFrameMs = 20;
inline constexpr std::size_t kFrameSamples = kSampleRate / 1000 * kFrameMs;  // 320

using Sample = std::int16_t;

// Root-mean-square level of `samples` in dB relative to full scale (a full
// scale square wave is 0 dB). Silence (all zero, or empty) is kSilenceDb.
inline constexpr double kSilenceDb = -120.0;
double level_dbfs(std::span<const Sample> samples);

// Adds `add` sample by sample into `into`, clamped to the int16 range (voices
// mixed for the speakers or for a WAV). The spans must have the same size
// (asserted): the caller owns both buffers and sizes them to one frame.
void mix_into(std::span<Sample> into, std::span<const Sample> add);

}  // namespace rhp::voice
