// Fuzz target for the voice packet (rhp/voice/voice_packet.h) and what a
// receiver does with one: arbitrary bytes must be refused with a message that
// names the source, or decode to a packet that re-encodes to the same bytes;
// its Opus payload goes through a VoiceDecoder (refused or 320 samples, never
// a crash), and it and a follower are pushed into a JitterBuffer and played,
// so FEC, PLC, refusal and re-alignment all see fuzzed payloads and ticks.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include "rhp/voice/jitter_buffer.h"
#include "rhp/voice/opus_codec.h"
#include "rhp/voice/voice_packet.h"

namespace {

[[noreturn]] void mismatch(const char* what) {
  std::fprintf(stderr, "voice_packet_fuzz: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rhp::voice;
  const std::span<const std::uint8_t> bytes(data, size);
  VoicePacket packet;
  const rhp::Status st = decode_voice_packet(bytes, packet, "fuzz seat");
  if (!st.ok()) {
    if (st.error().message.rfind("fuzz seat: ", 0) != 0) mismatch("error message does not name the source");
    if (!packet.opus.empty() || packet.sequence != 0) mismatch("a refused packet changed its output");
    return 0;
  }
  std::vector<std::uint8_t> again;
  encode_voice_packet(packet, again);
  if (again.size() != size || !std::equal(again.begin(), again.end(), bytes.begin()))
    mismatch("re-encoding gave different bytes");

  std::vector<Sample> pcm(kFrameSamples);
  {
    auto decoder = VoiceDecoder::create();
    if (!decoder) mismatch("no Opus decoder");
    const rhp::Status decoded = decoder->decode(packet.opus, pcm);
    if (!decoded.ok() && decoded.error().message.find("Opus packet") == std::string::npos)
      mismatch("Opus refusal does not say what it refused");
    decoder->conceal(pcm, packet.opus);
    decoder->conceal(pcm);
  }

  auto jb = JitterBuffer::create();
  if (!jb) mismatch("no jitter buffer");
  const double spoken = packet.spoken_at();
  // The packet, a follower (so the first's turn can be concealed from its FEC),
  // and the packet again (a duplicate or late).
  VoicePacket follower = packet;
  follower.sequence = static_cast<std::uint16_t>(packet.sequence + 2);
  follower.flags = 0;
  jb->push(packet, spoken - 3.0);
  jb->push(follower, spoken - 3.0);
  const double frame = kFrameMs / (1000.0 / 30.0);
  int voice = 0;
  for (int i = 0; i < 8; ++i) {
    if (jb->pull(spoken - frame + i * frame, pcm) == FrameKind::voice) ++voice;
    if (i == 2) jb->push(packet, spoken + i * frame);
  }
  const JitterStats stats = jb->stats();
  if (stats.received != 3) mismatch("jitter buffer lost count of pushes");
  if (stats.played != static_cast<std::uint64_t>(voice)) mismatch("played count differs from voice frames");
  return 0;
}
