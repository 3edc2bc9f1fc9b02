// rhp::symbol — what a site sends (paper 3.2): the recognisers' symbols under
// the transfer rules in force. Only the labels and parameters the situation
// names get through; every start that got through is released exactly once,
// also when the situation changes under a held gesture.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "rhp/core/fixed_vector.h"
#include "rhp/symbol/recognizer.h"
#include "rhp/symbol/transfer_rules.h"

namespace rhp::symbol {

class Symbolizer {
 public:
  explicit Symbolizer(RecognizerOptions options = {});

  Status set_view(std::span<const ViewTarget> targets) { return recognizer_.set_view(targets); }
  // The situation in force (nullptr: everything recognised is sent; the rules
  // must outlive the symbolizer). Releases, at `t_us`, every sent gesture the
  // new situation would filter differently; a gesture still held is sent again
  // when it is next recognised.
  void set_situation(const Situation* situation, std::int64_t t_us, std::vector<Recognized>& out);
  const Situation* situation() const { return situation_; }

  // Appends the sent edges this frame decides. No allocation once warmed up.
  void on_frame(const body::BodyFrame& frame, std::vector<Recognized>& out);
  // Releases everything sent and still held (the source went away).
  void release_all(std::int64_t t_us, std::vector<Recognized>& out);

  const Recognizer& recognizer() const { return recognizer_; }
  // Recognised edges the situation kept back (for the bandwidth figures).
  std::uint64_t withheld() const { return withheld_; }

 private:
  struct Held {
    Symbol recognised;  // the recogniser's start
    Symbol sent;        // what went out for it
  };
  static constexpr std::size_t kMaxHeld = 16;
  void filter(const Recognized& r, std::vector<Recognized>& out);

  Recognizer recognizer_;
  const Situation* situation_ = nullptr;
  FixedVector<Held, kMaxHeld> held_;
  std::vector<Recognized> scratch_;
  std::uint64_t withheld_ = 0;
};

}  // namespace rhp::symbol
