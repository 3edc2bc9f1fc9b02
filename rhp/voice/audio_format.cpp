#include "rhp/voice/audio_format.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rhp/core/assert.h"

namespace rhp::voice {

double level_dbfs(std::span<const Sample> samples) {
  if (samples.empty()) return kSilenceDb;
  double sum = 0.0;
  for (const Sample s : samples) sum += static_cast<double>(s) * s;
  const double rms = std::sqrt(sum / static_cast<double>(samples.size())) / 32768.0;
  if (rms <= 0.0) return kSilenceDb;
  return std::max(kSilenceDb, 20.0 * std::log10(rms));
}

void mix_into(std::span<Sample> into, std::span<const Sample> add) {
  RHP_ASSERT(into.size() == add.size(), "voice::mix_into: the spans differ in size");
  constexpr int kLow = std::numeric_limits<Sample>::min();
  constexpr int kHigh = std::numeric_limits<Sample>::max();
  // Summed in int so an overflow clips instead of wrapping round to the other sign.
  for (std::size_t i = 0; i < into.size(); ++i)
    into[i] = static_cast<Sample>(std::clamp(into[i] + add[i], kLow, kHigh));
}

}  // namespace rhp::voice
