// game::app — the site's microphone and speakers through PortAudio (ALSA on
// Debian), at RHP's one format: 16 kHz mono 16-bit. The device runs on
// PortAudio's own thread; the game loop reads what was captured and writes
// what to play through two bounded rings, so the loop never blocks on audio.
// A machine with no sound card is not an error for the game: open() says what
// is missing and the caller carries on without hearing or being heard.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>

#include "rhp/core/expected.h"
#include "rhp/voice/audio_format.h"

namespace rhp::app {

class AudioDevice {
 public:
  // Opens the default input (capture) and/or output (playback) device. The
  // error names what is missing ("no audio input device") or what PortAudio said.
  static Expected<std::unique_ptr<AudioDevice>> open(bool capture, bool playback);
  ~AudioDevice();
  AudioDevice(const AudioDevice&) = delete;
  AudioDevice& operator=(const AudioDevice&) = delete;

  // Captured samples not yet read, up to out.size(); returns how many were written.
  std::size_t read(std::span<voice::Sample> out);
  // Queues samples to play; what does not fit in the ring (over ~0.5 s ahead) is dropped and counted.
  void write(std::span<const voice::Sample> samples);
  // From a sample written to the speaker, in ms (PortAudio's estimate plus what is queued).
  double output_latency_ms() const;
  std::size_t dropped() const;
  const std::string& description() const { return description_; }

  struct State;

 private:
  AudioDevice() = default;
  std::unique_ptr<State> state_;
  std::string description_;
};

}  // namespace rhp::app
