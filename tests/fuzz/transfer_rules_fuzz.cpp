// Fuzz target for the transfer rules parser and builder
// (rhp/symbol/transfer_rules.h). Arbitrary text must be refused with a message
// naming the source, or build rules whose canonical JSON parses back to the
// same rules (same checksum, same text) and whose apply() keeps every valid
// symbol valid. Any mismatch aborts.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "rhp/symbol/codec.h"
#include "rhp/symbol/transfer_rules.h"

namespace {

[[noreturn]] void mismatch(const char* what) {
  std::fprintf(stderr, "transfer_rules_fuzz: %s\n", what);
  std::abort();
}

bool names_source(const rhp::Error& e) { return e.message.rfind("fuzz.json: ", 0) == 0; }

rhp::symbol::Symbol untargeted(rhp::symbol::Label l) {
  rhp::symbol::Symbol s;
  s.label = l;
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using rhp::symbol::Symbol;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto raw = rhp::symbol::parse_transfer_rules(text, "fuzz.json");
  if (!raw) {
    if (!names_source(raw.error())) mismatch("parse error does not name the source");
    return 0;
  }
  auto rules = rhp::symbol::build(*raw);
  if (!rules) {
    if (!names_source(rules.error())) mismatch("build error does not name the source");
    return 0;
  }

  const std::string canonical = rhp::symbol::to_json(*rules);
  auto raw_again = rhp::symbol::parse_transfer_rules(canonical, "fuzz.json");
  if (!raw_again) mismatch("canonical JSON does not parse");
  auto again = rhp::symbol::build(*raw_again);
  if (!again) mismatch("canonical JSON does not build");
  if (again->checksum() != rules->checksum()) mismatch("canonical JSON has another checksum");
  if (rhp::symbol::to_json(*again) != canonical) mismatch("canonical JSON is not a fixed point");

  const Symbol symbols[] = {
      Symbol::pointing_at(3),
      Symbol::pointing_toward(12, -3, 120),
      untargeted(rhp::symbol::Label::pointing),
      Symbol::hands_up(),
      Symbol::raise_hand(rhp::symbol::Side::right),
      Symbol::head_turn_to(2),
      Symbol::head_turn_by(-180, 90),
      untargeted(rhp::symbol::Label::head_turn),
      Symbol::walking(120, -40, 30, 5),
      Symbol::folding_arms(),
      Symbol::hand_to_waist(rhp::symbol::Side::left),
      Symbol::say(32767),
  };
  for (const auto& situation : rules->situations()) {
    if (rules->situation(situation.name()) != &situation) mismatch("situation lookup by name failed");
    if (situation.raw_rate_divisor() < 1 || situation.raw_rate_divisor() > rhp::symbol::kMaxRawRateDivisor) {
      mismatch("rate divisor out of range");
    }
    for (const Symbol& s : symbols) {
      for (const Symbol& edge : {s, s.released()}) {
        const auto out = rhp::symbol::apply(situation, edge);
        if (out.has_value() != situation.sends(edge.label)) mismatch("apply disagrees with sends()");
        if (out && !rhp::symbol::validate(*out).ok()) mismatch("apply made a symbol invalid");
      }
    }
  }
  return 0;
}
