#include "rhp/symbol/symbolizer.h"

#include <algorithm>

#include "rhp/core/assert.h"

namespace rhp::symbol {

Symbolizer::Symbolizer(RecognizerOptions options) : recognizer_(options) { scratch_.reserve(kMaxHeld); }

void Symbolizer::filter(const Recognized& r, std::vector<Recognized>& out) {
  if (r.symbol.edge == Edge::start) {
    const std::optional<Symbol> sent =
        situation_ ? apply(*situation_, r.symbol) : std::optional<Symbol>(r.symbol);
    if (!sent) {
      ++withheld_;
      return;
    }
    if (held_.size() == held_.capacity()) {
      // More gestures at once than a person makes: the recogniser is broken;
      // drop the start rather than lose the pairing of the ones held.
      ++withheld_;
      return;
    }
    (void)held_.push_back(Held{r.symbol, *sent});
    Recognized o = r;
    o.symbol = *sent;
    out.push_back(o);
    return;
  }
  const Symbol start = [&] {
    Symbol s = r.symbol;
    s.edge = Edge::start;
    return s;
  }();
  for (std::size_t i = 0; i < held_.size(); ++i) {
    if (held_[i].recognised == start) {
      Recognized o = r;
      o.symbol = held_[i].sent.released();
      out.push_back(o);
      held_.erase(i);
      return;
    }
  }
  ++withheld_;  // its start was never sent
}

void Symbolizer::set_situation(const Situation* situation, std::int64_t t_us, std::vector<Recognized>& out) {
  if (situation == situation_) return;
  situation_ = situation;
  for (std::size_t i = held_.size(); i-- > 0;) {
    const std::optional<Symbol> now =
        situation_ ? apply(*situation_, held_[i].recognised) : std::optional<Symbol>(held_[i].recognised);
    if (now && *now == held_[i].sent) continue;
    out.push_back(Recognized{held_[i].sent.released(), t_us, 1.0f});
    held_.erase(i);
  }
}

void Symbolizer::on_frame(const body::BodyFrame& frame, std::vector<Recognized>& out) {
  scratch_.clear();
  recognizer_.on_frame(frame, scratch_);
  for (const Recognized& r : scratch_) filter(r, out);
}

void Symbolizer::release_all(std::int64_t t_us, std::vector<Recognized>& out) {
  scratch_.clear();
  recognizer_.release_all(t_us, scratch_);
  for (const Recognized& r : scratch_) filter(r, out);
  for (std::size_t i = held_.size(); i-- > 0;)
    out.push_back(Recognized{held_[i].sent.released(), t_us, 1.0f});
  held_.clear();
}

}  // namespace rhp::symbol
