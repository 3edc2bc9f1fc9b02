// rhp::voice — Opus at 16 kHz mono, one 20 ms frame per packet (Debian's
// libopus). The decoder refuses what is not one of our frames before decoding
// it, and conceals a lost frame from the next packet's in-band FEC or by PLC.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "rhp/core/expected.h"
#include "rhp/voice/audio_format.h"

struct OpusEncoder;
struct OpusDecoder;

namespace rhp::voice {

// Measured with Debian's libopus 1.3.1: at 16 kbps SILK sends no in-band FEC
// at all (LBRR needs about 18.4 kbps at 10 % expected loss), so inband_fec
// only pays off from about 20 kbps (tests/rhp/voice/opus_codec_test.cpp).
struct EncoderSettings {
  int bitrate_bps = 16000;
  int expected_loss_percent = 10;  // makes SILK spend bits on FEC (LBRR) for the previous frame
  bool inband_fec = true;
  int complexity = 5;
};

// Move-only; owns an OpusEncoder (OPUS_APPLICATION_VOIP, 16 kHz mono).
class VoiceEncoder {
 public:
  // Fails with libopus's reason on settings it refuses (e.g. bitrate 0).
  static Expected<VoiceEncoder> create(const EncoderSettings& s = {});

  // One kFrameSamples frame -> one Opus packet in `out` (resized to its
  // length, <= kMaxOpusBytes; no allocation once `out` has that capacity).
  // A frame of the wrong size is an error, not an assert: frames come from
  // devices and files.
  Status encode(std::span<const Sample> frame, std::vector<std::uint8_t>& out);

 private:
  struct Free {
    void operator()(OpusEncoder* e) const;
  };
  explicit VoiceEncoder(OpusEncoder* e) : enc_(e) {}
  std::unique_ptr<OpusEncoder, Free> enc_;
};

// Move-only; owns an OpusDecoder (16 kHz mono).
class VoiceDecoder {
 public:
  static Expected<VoiceDecoder> create();

  // Decodes one packet into exactly kFrameSamples samples of `out` (which must
  // hold kFrameSamples: RHP_ASSERT). Refuses an empty, corrupt or truncated
  // packet ("corrupt Opus packet (...)") and one whose duration is not 20 ms
  // ("Opus packet of 40 ms; voice frames are 20 ms"), checked from its TOC and
  // frame lengths before decoding. Opus carries no checksum, so random bytes
  // that happen to parse as a 20 ms packet decode to noise rather than fail.
  // On refusal `out` holds concealment and the decoder stays usable.
  Status decode(std::span<const std::uint8_t> packet, std::span<Sample> out);

  // A lost frame: with `next` (the following packet, if it has arrived) it is
  // recovered from next's in-band FEC (opus_decode with decode_fec=1), else by
  // packet loss concealment. Returns true when `next` was used (libopus 1.3
  // cannot say whether next really carried FEC data; without it libopus falls
  // back to PLC itself). `next` must still be decoded normally afterwards.
  bool conceal(std::span<Sample> out, std::span<const std::uint8_t> next = {});

 private:
  struct Free {
    void operator()(OpusDecoder* d) const;
  };
  explicit VoiceDecoder(OpusDecoder* d) : dec_(d) {}
  void plc(std::span<Sample> out);
  std::unique_ptr<OpusDecoder, Free> dec_;
};

// Checks that `packet` is a well-formed Opus packet of exactly one 20 ms
// frame's duration; the message is the one VoiceDecoder::decode gives.
Status check_voice_opus_packet(std::span<const std::uint8_t> packet);

}  // namespace rhp::voice
