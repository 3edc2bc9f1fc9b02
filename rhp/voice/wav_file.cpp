#include "rhp/voice/wav_file.h"

#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

namespace rhp::voice {

namespace {

struct SndfileCloser {
  void operator()(SNDFILE* f) const { sf_close(f); }
};
using SndfilePtr = std::unique_ptr<SNDFILE, SndfileCloser>;

// Checks the format libsndfile found and reads every frame as int16.
Expected<std::vector<Sample>> read_open(SNDFILE* file, const SF_INFO& info, const std::string& name) {
  if (info.samplerate != kSampleRate)
    return fail(name + ": " + std::to_string(info.samplerate) +
                " Hz; RHP's voice is 16000 Hz mono — convert it, e.g. sox " + name + " -r 16000 -c 1 y.wav");
  if (info.channels != 1)
    return fail(name + ": " + std::to_string(info.channels) +
                " channels; RHP's voice is 16000 Hz mono — convert it, e.g. sox " + name +
                " -r 16000 -c 1 y.wav");
  if (info.frames < 0) return fail(name + ": libsndfile reports a negative length");
  const auto max_frames = static_cast<sf_count_t>(kMaxWavSeconds * kSampleRate);
  if (info.frames > max_frames)
    return fail(name + ": " + std::to_string(static_cast<double>(info.frames) / kSampleRate) +
                " s long; at most " + std::to_string(static_cast<int>(kMaxWavSeconds)) + " s");
  std::vector<Sample> samples(static_cast<std::size_t>(info.frames));
  sf_count_t got = 0;
  const int subtype = info.format & SF_FORMAT_SUBMASK;
  if (subtype == SF_FORMAT_FLOAT || subtype == SF_FORMAT_DOUBLE) {
    // libsndfile's float → short either leaves values unscaled (0.25 → 0) or
    // normalises by the file's peak; full scale 1.0 = 32767, clipped, is what is meant.
    std::vector<float> f(samples.size());
    got = sf_readf_float(file, f.data(), info.frames);
    for (sf_count_t i = 0; i < got; ++i)
      samples[static_cast<std::size_t>(i)] = static_cast<Sample>(std::lround(
          std::clamp(static_cast<double>(f[static_cast<std::size_t>(i)]) * 32767.0, -32768.0, 32767.0)));
  } else {
    got = sf_readf_short(file, samples.data(), info.frames);
  }
  if (got < 0) return fail(name + ": " + sf_strerror(file));
  // A truncated data chunk reads short; keep what is there (libsndfile already
  // said how long it believed the file to be).
  samples.resize(static_cast<std::size_t>(got));
  return samples;
}

// A read-only view of caller bytes for sf_open_virtual.
struct MemoryFile {
  std::span<const std::uint8_t> bytes;
  sf_count_t pos = 0;
};

sf_count_t mem_length(void* user) {
  return static_cast<sf_count_t>(static_cast<MemoryFile*>(user)->bytes.size());
}
sf_count_t mem_seek(sf_count_t offset, int whence, void* user) {
  auto* m = static_cast<MemoryFile*>(user);
  const auto size = static_cast<sf_count_t>(m->bytes.size());
  sf_count_t base = 0;
  if (whence == SEEK_CUR) base = m->pos;
  if (whence == SEEK_END) base = size;
  const sf_count_t to = base + offset;
  if (to < 0) return -1;
  m->pos = std::min(to, size);
  return m->pos;
}
sf_count_t mem_read(void* ptr, sf_count_t count, void* user) {
  auto* m = static_cast<MemoryFile*>(user);
  const auto size = static_cast<sf_count_t>(m->bytes.size());
  const sf_count_t n = std::max<sf_count_t>(0, std::min(count, size - m->pos));
  if (n > 0) std::memcpy(ptr, m->bytes.data() + m->pos, static_cast<std::size_t>(n));
  m->pos += n;
  return n;
}
sf_count_t mem_write(const void*, sf_count_t, void*) { return 0; }
sf_count_t mem_tell(void* user) { return static_cast<MemoryFile*>(user)->pos; }

}  // namespace

Expected<std::vector<Sample>> read_wav(const std::string& path) {
  SF_INFO info{};
  SndfilePtr file(sf_open(path.c_str(), SFM_READ, &info));
  if (!file) return fail(path + ": " + sf_strerror(nullptr));
  return read_open(file.get(), info, path);
}

Expected<std::vector<Sample>> read_wav_bytes(std::span<const std::uint8_t> bytes, const std::string& name) {
  MemoryFile memory{bytes, 0};
  SF_VIRTUAL_IO io{mem_length, mem_seek, mem_read, mem_write, mem_tell};
  SF_INFO info{};
  SndfilePtr file(sf_open_virtual(&io, SFM_READ, &info, &memory));
  if (!file) return fail(name + ": " + sf_strerror(nullptr));
  return read_open(file.get(), info, name);
}

Status write_wav(const std::string& path, std::span<const Sample> samples) {
  SF_INFO info{};
  info.samplerate = kSampleRate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SndfilePtr file(sf_open(path.c_str(), SFM_WRITE, &info));
  if (!file) return fail(path + ": cannot write: " + sf_strerror(nullptr));
  const auto n = static_cast<sf_count_t>(samples.size());
  if (sf_writef_short(file.get(), samples.data(), n) != n)
    return fail(path + ": writing failed: " + sf_strerror(file.get()));
  // sf_close writes the final header sizes; its error is the last chance to see a full disk.
  if (sf_close(file.release()) != 0) return fail(path + ": closing failed (disk full?)");
  return {};
}

}  // namespace rhp::voice
