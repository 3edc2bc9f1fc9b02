#include "game/app/audio_device.h"

#include <alsa/asoundlib.h>
#include <fcntl.h>
#include <portaudio.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <vector>

namespace rhp::app {

namespace {

constexpr std::size_t kRingSamples = voice::kSampleRate / 2;  // half a second each way

// ALSA prints every probe it tries (no card, no PCM "rear"...) to stderr; the
// one message that matters is the error open() returns.
void quiet_alsa(const char*, int, const char*, int, const char*, ...) {}

// PortAudio probes every host API it was built with as it starts, and Debian's
// build includes JACK, whose client library prints to stderr when no JACK
// server runs ("Cannot connect to server socket", "jack server is not
// running"). Neither library can be told to be quiet, so stderr is pointed at
// /dev/null for the probe and restored after it.
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = dup(STDERR_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      dup2(null, STDERR_FILENO);
      close(null);
    }
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      dup2(saved_, STDERR_FILENO);
      close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

// A bounded ring of samples shared with PortAudio's callback thread.
class Ring {
 public:
  Ring() : data_(kRingSamples) {}
  std::size_t put(std::span<const voice::Sample> s) {
    std::lock_guard lock(mutex_);
    const std::size_t n = std::min(s.size(), data_.size() - size_);
    for (std::size_t i = 0; i < n; ++i) data_[(head_ + size_ + i) % data_.size()] = s[i];
    size_ += n;
    return n;
  }
  std::size_t take(std::span<voice::Sample> out) {
    std::lock_guard lock(mutex_);
    const std::size_t n = std::min(out.size(), size_);
    for (std::size_t i = 0; i < n; ++i) out[i] = data_[(head_ + i) % data_.size()];
    head_ = (head_ + n) % data_.size();
    size_ -= n;
    return n;
  }
  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return size_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<voice::Sample> data_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace

struct AudioDevice::State {
  PaStream* stream = nullptr;
  bool initialised = false;
  Ring captured;
  Ring to_play;
  std::size_t dropped = 0;
  double device_latency_ms = 0.0;
};

namespace {

int callback(const void* input, void* output, unsigned long frames, const PaStreamCallbackTimeInfo*,
             PaStreamCallbackFlags, void* user) {
  auto* st = static_cast<AudioDevice::State*>(user);
  if (input != nullptr) st->captured.put({static_cast<const voice::Sample*>(input), frames});
  if (output != nullptr) {
    auto* out = static_cast<voice::Sample*>(output);
    const std::size_t got = st->to_play.take({out, frames});
    std::fill(out + got, out + frames, voice::Sample{0});  // an underrun plays silence
  }
  return paContinue;
}

}  // namespace

Expected<std::unique_ptr<AudioDevice>> AudioDevice::open(bool capture, bool playback) {
  snd_lib_error_set_handler(quiet_alsa);
  std::unique_ptr<AudioDevice> d(new AudioDevice());
  d->state_ = std::make_unique<State>();
  PaError init = paNoError;
  {
    QuietStderr quiet;
    init = Pa_Initialize();
  }
  if (init != paNoError)
    return fail(std::string("audio: PortAudio does not start: ") + Pa_GetErrorText(init));
  d->state_->initialised = true;
  PaStreamParameters in{}, out{};
  if (capture) {
    in.device = Pa_GetDefaultInputDevice();
    if (in.device == paNoDevice) return fail("audio: no audio input device (microphone)");
    in.channelCount = 1;
    in.sampleFormat = paInt16;
    in.suggestedLatency = Pa_GetDeviceInfo(in.device)->defaultLowInputLatency;
  }
  if (playback) {
    out.device = Pa_GetDefaultOutputDevice();
    if (out.device == paNoDevice) return fail("audio: no audio output device (speakers)");
    out.channelCount = 1;
    out.sampleFormat = paInt16;
    out.suggestedLatency = Pa_GetDeviceInfo(out.device)->defaultLowOutputLatency;
  }
  PaError e = Pa_OpenStream(&d->state_->stream, capture ? &in : nullptr, playback ? &out : nullptr,
                            voice::kSampleRate, voice::kFrameSamples, paNoFlag, callback, d->state_.get());
  if (e != paNoError)
    return fail(std::string("audio: cannot open the device at 16 kHz mono: ") + Pa_GetErrorText(e));
  if (e = Pa_StartStream(d->state_->stream); e != paNoError)
    return fail(std::string("audio: the device does not start: ") + Pa_GetErrorText(e));
  if (const PaStreamInfo* info = Pa_GetStreamInfo(d->state_->stream))
    d->state_->device_latency_ms = info->outputLatency * 1000.0;
  d->description_ = std::string(capture ? Pa_GetDeviceInfo(in.device)->name : "no microphone") + " / " +
                    (playback ? Pa_GetDeviceInfo(out.device)->name : "no speakers");
  return d;
}

AudioDevice::~AudioDevice() {
  if (state_ && state_->stream != nullptr) {
    Pa_StopStream(state_->stream);
    Pa_CloseStream(state_->stream);
  }
  if (state_ && state_->initialised) {
    QuietStderr quiet;  // JACK's client says goodbye on stderr too
    Pa_Terminate();
  }
}

std::size_t AudioDevice::read(std::span<voice::Sample> out) { return state_->captured.take(out); }

void AudioDevice::write(std::span<const voice::Sample> samples) {
  state_->dropped += samples.size() - state_->to_play.put(samples);
}

double AudioDevice::output_latency_ms() const {
  return state_->device_latency_ms +
         static_cast<double>(state_->to_play.size()) * 1000.0 / static_cast<double>(voice::kSampleRate);
}

std::size_t AudioDevice::dropped() const { return state_->dropped; }

}  // namespace rhp::app
