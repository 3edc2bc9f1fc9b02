#include "rhp/voice/opus_codec.h"

#include <opus.h>

#include <algorithm>
#include <string>

#include "rhp/core/assert.h"
#include "rhp/voice/voice_packet.h"

namespace rhp::voice {
namespace {

std::string opus_reason(int code) { return opus_strerror(code); }

}  // namespace

void VoiceEncoder::Free::operator()(OpusEncoder* e) const { opus_encoder_destroy(e); }
void VoiceDecoder::Free::operator()(OpusDecoder* d) const { opus_decoder_destroy(d); }

Expected<VoiceEncoder> VoiceEncoder::create(const EncoderSettings& s) {
  int err = OPUS_OK;
  OpusEncoder* raw = opus_encoder_create(kSampleRate, 1, OPUS_APPLICATION_VOIP, &err);
  if (err != OPUS_OK || raw == nullptr) return fail("Opus encoder: cannot create (" + opus_reason(err) + ")");
  VoiceEncoder enc(raw);
  struct Setting {
    const char* name;
    int result;
  };
  const Setting settings[] = {
      {"bitrate", opus_encoder_ctl(raw, OPUS_SET_BITRATE(s.bitrate_bps))},
      {"expected loss", opus_encoder_ctl(raw, OPUS_SET_PACKET_LOSS_PERC(s.expected_loss_percent))},
      {"in-band FEC", opus_encoder_ctl(raw, OPUS_SET_INBAND_FEC(s.inband_fec ? 1 : 0))},
      {"complexity", opus_encoder_ctl(raw, OPUS_SET_COMPLEXITY(s.complexity))},
      {"signal", opus_encoder_ctl(raw, OPUS_SET_SIGNAL(OPUS_SIGNAL_VOICE))},
  };
  for (const auto& setting : settings) {
    if (setting.result != OPUS_OK) {
      return fail(std::string("Opus encoder: refused the ") + setting.name + " setting (" +
                  opus_reason(setting.result) + ")");
    }
  }
  return enc;
}

Status VoiceEncoder::encode(std::span<const Sample> frame, std::vector<std::uint8_t>& out) {
  if (frame.size() != kFrameSamples) {
    return fail("Opus encoder: frame of " + std::to_string(frame.size()) + " samples; voice frames are " +
                std::to_string(kFrameSamples) + " (20 ms at 16 kHz)");
  }
  out.resize(kMaxOpusBytes);
  const int n = opus_encode(enc_.get(), frame.data(), static_cast<int>(kFrameSamples), out.data(),
                            static_cast<opus_int32>(kMaxOpusBytes));
  if (n < 0) {
    out.clear();
    return fail("Opus encoder: " + opus_reason(n));
  }
  out.resize(static_cast<std::size_t>(n));
  return {};
}

Status check_voice_opus_packet(std::span<const std::uint8_t> packet) {
  if (packet.empty()) return fail("corrupt Opus packet (empty)");
  if (packet.size() > kMaxOpusBytes) {
    return fail("corrupt Opus packet (" + std::to_string(packet.size()) + " bytes, at most " +
                std::to_string(kMaxOpusBytes) + ")");
  }
  const auto len = static_cast<opus_int32>(packet.size());
  // opus_packet_parse checks the frame count and every frame length against
  // the bytes present: it is what catches a truncated multi-frame packet.
  unsigned char toc = 0;
  const unsigned char* frames[48];
  opus_int16 sizes[48];
  const int count = opus_packet_parse(packet.data(), len, &toc, frames, sizes, nullptr);
  if (count < 0) return fail("corrupt Opus packet (" + opus_reason(count) + ")");
  const int samples = opus_packet_get_nb_samples(packet.data(), len, kSampleRate);
  if (samples < 0) return fail("corrupt Opus packet (" + opus_reason(samples) + ")");
  if (samples != static_cast<int>(kFrameSamples)) {
    // Durations are multiples of 2.5 ms; print "2.5", "40", "120".
    const int tenths = samples * 10000 / kSampleRate;
    std::string ms = std::to_string(tenths / 10);
    if (tenths % 10 != 0) ms += "." + std::to_string(tenths % 10);
    return fail("Opus packet of " + ms + " ms; voice frames are 20 ms");
  }
  return {};
}

Expected<VoiceDecoder> VoiceDecoder::create() {
  int err = OPUS_OK;
  OpusDecoder* raw = opus_decoder_create(kSampleRate, 1, &err);
  if (err != OPUS_OK || raw == nullptr) return fail("Opus decoder: cannot create (" + opus_reason(err) + ")");
  return VoiceDecoder(raw);
}

void VoiceDecoder::plc(std::span<Sample> out) {
  const int n = opus_decode(dec_.get(), nullptr, 0, out.data(), static_cast<int>(kFrameSamples), 0);
  // PLC of a fresh decoder or after an error can still only fail on bad
  // arguments, which are ours; fill silence rather than leave garbage.
  if (n != static_cast<int>(kFrameSamples)) std::fill(out.begin(), out.end(), Sample{0});
}

Status VoiceDecoder::decode(std::span<const std::uint8_t> packet, std::span<Sample> out) {
  RHP_ASSERT(out.size() == kFrameSamples, "VoiceDecoder::decode: out must hold kFrameSamples samples");
  if (Status st = check_voice_opus_packet(packet); !st.ok()) {
    plc(out);
    return st;
  }
  const int n = opus_decode(dec_.get(), packet.data(), static_cast<opus_int32>(packet.size()), out.data(),
                            static_cast<int>(kFrameSamples), 0);
  if (n != static_cast<int>(kFrameSamples)) {
    plc(out);
    if (n < 0) return fail("corrupt Opus packet (" + opus_reason(n) + ")");
    return fail("corrupt Opus packet (decoded " + std::to_string(n) + " samples, not 320)");
  }
  return {};
}

bool VoiceDecoder::conceal(std::span<Sample> out, std::span<const std::uint8_t> next) {
  RHP_ASSERT(out.size() == kFrameSamples, "VoiceDecoder::conceal: out must hold kFrameSamples samples");
  if (!next.empty() && check_voice_opus_packet(next).ok()) {
    const int n = opus_decode(dec_.get(), next.data(), static_cast<opus_int32>(next.size()), out.data(),
                              static_cast<int>(kFrameSamples), 1);
    if (n == static_cast<int>(kFrameSamples)) return true;
  }
  plc(out);
  return false;
}

}  // namespace rhp::voice
