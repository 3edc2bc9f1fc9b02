#include "rhp/voice/audio_format.h"

#include <algorithm>
#include <cmath>

namespace rhp::voice {

double level_dbfs(std::span<const Sample> samples) {
  if (samples.empty()) return kSilenceDb;
  double sum = 0.0;
  for (const Sample s : samples) sum += static_cast<double>(s) * s;
  const double rms = std::sqrt(sum / static_cast<double>(samples.size())) / 32768.0;
  if (rms <= 0.0) return kSilenceDb;
  return std::max(kSilenceDb, 20.0 * std::log10(rms));
}

}  // namespace rhp::voice
