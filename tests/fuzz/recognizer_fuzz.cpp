// Fuzz target for the recogniser (rhp/symbol/recognizer.h). The bytes are a
// view layout and a stream of BodyFrames (positions as millimetres or as raw
// floats, so NaN and infinity appear, timestamps that repeat or go back).
// Every emitted symbol must be valid with a confidence in 0..1, every release
// must match an open start, and release_all must close everything. Any
// mismatch aborts.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "rhp/symbol/recognizer.h"

namespace {

[[noreturn]] void mismatch(const char* what) {
  std::fprintf(stderr, "recognizer_fuzz: %s\n", what);
  std::abort();
}

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool more() const { return pos_ < size_; }
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::int16_t i16() {
    const auto lo = byte();
    const auto hi = byte();
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(lo | (hi << 8)));
  }
  float raw_float() {
    std::uint8_t b[4] = {byte(), byte(), byte(), byte()};
    float f = 0.0f;
    std::memcpy(&f, b, sizeof f);
    return f;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

void check(const std::vector<rhp::symbol::Recognized>& out, std::size_t from,
           std::vector<rhp::symbol::Symbol>& open) {
  for (std::size_t i = from; i < out.size(); ++i) {
    const auto& r = out[i];
    if (!rhp::symbol::validate(r.symbol).ok()) mismatch("emitted an invalid symbol");
    if (!(r.confidence >= 0.0f && r.confidence <= 1.0f)) mismatch("confidence outside 0..1");
    rhp::symbol::Symbol as_start = r.symbol;
    as_start.edge = rhp::symbol::Edge::start;
    const auto it = std::find(open.begin(), open.end(), as_start);
    if (r.symbol.edge == rhp::symbol::Edge::start) {
      if (it != open.end()) mismatch("a symbol started twice");
      open.push_back(as_start);
    } else {
      if (it == open.end()) mismatch("a release without its start");
      open.erase(it);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader in(data, size);
  rhp::symbol::RecognizerOptions options;
  const std::uint8_t flags = in.byte();
  options.early_pointing = (flags & 1) != 0;
  rhp::symbol::Recognizer recognizer(options);

  std::vector<rhp::symbol::ViewTarget> view(in.byte() % 8);
  for (auto& v : view) {
    v.participant = in.byte();
    v.direction = {static_cast<float>(static_cast<std::int8_t>(in.byte())),
                   static_cast<float>(static_cast<std::int8_t>(in.byte())),
                   static_cast<float>(static_cast<std::int8_t>(in.byte()))};
  }
  (void)recognizer.set_view(view);  // may be refused; the recogniser then has no targets

  std::vector<rhp::symbol::Recognized> out;
  std::vector<rhp::symbol::Symbol> open;
  std::int64_t t_us = 0;
  int frames = 0;
  while (in.more() && frames < 4096) {
    ++frames;
    const std::uint8_t mode = in.byte();
    // Mostly forward steps of 0..255 ms; mode bit 1 steps back instead.
    const std::int64_t step_us = std::int64_t{in.byte()} * 1000;
    t_us += (mode & 2) != 0 ? -step_us : step_us;
    rhp::body::BodyFrame f;
    f.timestamp_us = t_us;
    for (auto& j : f.joints) {
      if ((mode & 1) != 0) {
        j.position = {in.raw_float(), in.raw_float(), in.raw_float()};
      } else {
        j.position = {in.i16() / 1000.0f, in.i16() / 1000.0f, in.i16() / 1000.0f};
      }
      j.confidence = static_cast<float>(in.byte()) / 200.0f;  // up to 1.275: over-confident sources too
    }
    f.facing = {static_cast<float>(static_cast<std::int8_t>(in.byte())),
                static_cast<float>(static_cast<std::int8_t>(in.byte())),
                static_cast<float>(static_cast<std::int8_t>(in.byte()))};
    f.facing_confidence = (mode & 4) != 0 ? in.raw_float() : static_cast<float>(in.byte()) / 255.0f;
    const std::size_t before = out.size();
    recognizer.on_frame(f, out);
    check(out, before, open);
    if ((mode & 8) != 0 && (mode & 16) != 0) {
      const std::size_t b = out.size();
      recognizer.release_all(t_us, out);
      check(out, b, open);
      if (!open.empty()) mismatch("release_all left a symbol open");
    }
  }
  const std::size_t before = out.size();
  recognizer.release_all(t_us, out);
  check(out, before, open);
  if (!open.empty()) mismatch("release_all left a symbol open");
  return 0;
}
