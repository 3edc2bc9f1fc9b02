#include "rhp/voice/mouth.h"

#include <algorithm>
#include <cmath>

#include "rhp/core/assert.h"

namespace rhp::voice {

namespace {
// First-order step toward `target` over `dt_s` with time constant `tau_ms`.
double ease(double from, double target, double dt_s, double tau_ms) {
  if (dt_s <= 0.0) return from;
  const double a = 1.0 - std::exp(-dt_s * 1000.0 / tau_ms);
  return from + (target - from) * a;
}
}  // namespace

MouthFromLoudness::MouthFromLoudness(MouthConfig c) : config_(c) {
  RHP_ASSERT(c.open_dbfs > c.closed_dbfs, "MouthConfig: open_dbfs must be above closed_dbfs");
  RHP_ASSERT(c.attack_ms > 0.0 && c.release_ms > 0.0, "MouthConfig: attack and release must be positive");
}

double MouthFromLoudness::target_of(double dbfs) const {
  return std::clamp((dbfs - config_.closed_dbfs) / (config_.open_dbfs - config_.closed_dbfs), 0.0, 1.0);
}

float MouthFromLoudness::update(std::span<const Sample> frame) {
  RHP_ASSERT(frame.size() == kFrameSamples, "MouthFromLoudness::update takes one 20 ms frame (320 samples)");
  target_ = target_of(level_dbfs(frame));
  openness_ = at(kFrameMs / 1000.0);
  return openness_;
}

float MouthFromLoudness::at(double dt_s) const {
  const double tau = target_ > openness_ ? config_.attack_ms : config_.release_ms;
  return static_cast<float>(std::clamp(ease(openness_, target_, dt_s, tau), 0.0, 1.0));
}

}  // namespace rhp::voice
