#include "rhp/voice/voice_sender.h"

#include <algorithm>
#include <cmath>

namespace rhp::voice {

Expected<VoiceSender> VoiceSender::create(const SenderConfig& config) {
  auto encoder = VoiceEncoder::create(config.encoder);
  if (!encoder.ok()) return encoder.error();
  return VoiceSender(std::move(encoder).value(), config);
}

VoiceSender::VoiceSender(VoiceEncoder encoder, const SenderConfig& config)
    : encoder_(std::move(encoder)), vad_(config.vad) {
  pre_roll_frames_ = static_cast<std::size_t>(std::max(0, vad_.pre_roll_frames()));
  pre_roll_frames_ = std::min(pre_roll_frames_, kMaxPacketsPerPush - 1);
  opus_.reserve(kMaxOpusBytes);
  packet_.opus.reserve(kMaxOpusBytes);
}

Status VoiceSender::send(std::span<const Sample> frame, double spoken_at, bool first, SenderOutput& out) {
  if (auto st = encoder_.encode(frame, opus_); !st.ok()) return st;
  packet_.flags = first ? kTalkspurtStart : 0;
  packet_.sequence = sequence_++;
  const double tick = std::floor(std::max(0.0, spoken_at));
  packet_.tick = static_cast<std::int32_t>(tick);
  packet_.tick_fraction = static_cast<std::uint8_t>(std::min(255.0, std::floor((spoken_at - tick) * 256.0)));
  packet_.opus.assign(opus_.begin(), opus_.end());
  auto& bytes = out.packets[out.count++];
  encode_voice_packet(packet_, bytes);
  ++stats_.packets_sent;
  stats_.bytes_sent += bytes.size();
  return {};
}

Status VoiceSender::push(std::span<const Sample> frame, double spoken_at, SenderOutput& out) {
  out.count = 0;
  if (frame.size() != kFrameSamples)
    return fail("voice: a frame of " + std::to_string(frame.size()) + " samples; frames are " +
                std::to_string(kFrameSamples) + " (20 ms at 16 kHz)");
  ++stats_.frames_in;
  const bool speech = vad_.update(frame);
  const bool allowed = mode_ == TalkMode::open_mic || (mode_ == TalkMode::push_to_talk && talk_key_);
  const bool send_now = speech && allowed;
  if (!send_now) {
    sending_ = false;
    // Keep the newest frames: if speech starts next, they carry its onset.
    if (pre_roll_frames_ > 0) {
      if (pre_roll_size_ == pre_roll_frames_) {
        pre_roll_head_ = (pre_roll_head_ + 1) % pre_roll_frames_;
        --pre_roll_size_;
      }
      Held& h = pre_roll_[(pre_roll_head_ + pre_roll_size_) % pre_roll_frames_];
      ++pre_roll_size_;
      std::copy(frame.begin(), frame.end(), h.samples.begin());
      h.spoken_at = spoken_at;
    }
    return {};
  }
  ++stats_.speaking_frames;
  bool first = !sending_;
  if (first) {
    for (std::size_t i = 0; i < pre_roll_size_; ++i) {
      const Held& h = pre_roll_[(pre_roll_head_ + i) % pre_roll_frames_];
      if (auto st = send(h.samples, h.spoken_at, first, out); !st.ok()) return st;
      first = false;
    }
    pre_roll_head_ = 0;
    pre_roll_size_ = 0;
  }
  sending_ = true;
  return send(frame, spoken_at, first, out);
}

}  // namespace rhp::voice
