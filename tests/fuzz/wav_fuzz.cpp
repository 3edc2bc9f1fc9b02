// Fuzz target for WAV input (rhp/voice/wav_file.h): arbitrary bytes must be
// refused with a message naming the source, or give at most kMaxWavSeconds of
// samples that the voice activity and the mouth then run over frame by frame
// without fault, the mouth staying within 0..1. Any violation aborts.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include "rhp/voice/mouth.h"
#include "rhp/voice/voice_activity.h"
#include "rhp/voice/wav_file.h"

namespace {

[[noreturn]] void violated(const char* what) {
  std::fprintf(stderr, "wav_fuzz: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rhp::voice;
  auto samples = read_wav_bytes(std::span<const std::uint8_t>(data, size), "fuzz.wav");
  if (!samples.ok()) {
    if (samples.error().message.rfind("fuzz.wav: ", 0) != 0)
      violated("an error that does not name the source");
    return 0;
  }
  const std::vector<Sample>& s = samples.value();
  if (static_cast<double>(s.size()) > kMaxWavSeconds * kSampleRate)
    violated("more than kMaxWavSeconds of samples");
  VoiceActivity vad;
  MouthFromLoudness mouth;
  for (std::size_t at = 0; at + kFrameSamples <= s.size(); at += kFrameSamples) {
    const std::span<const Sample> frame(s.data() + at, kFrameSamples);
    vad.update(frame);
    const float open = mouth.update(frame);
    if (!(open >= 0.0F && open <= 1.0F)) violated("mouth openness outside 0..1");
    if (vad.just_started() && !vad.speaking()) violated("speech just started but is not on");
  }
  return 0;
}
