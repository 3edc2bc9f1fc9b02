// Fuzz target for the symbol message decoder (rhp/symbol/codec.h). Arbitrary
// bytes must be refused cleanly or decode to valid symbols that re-encode to
// the very same bytes (the format has one encoding per symbol list) and decode
// back to the same symbols; transfer rules applied to them must keep them
// encodable. Any mismatch aborts.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include "rhp/symbol/codec.h"
#include "rhp/symbol/transfer_rules.h"

namespace {

[[noreturn]] void mismatch(const char* what) {
  std::fprintf(stderr, "symbol_codec_fuzz: %s\n", what);
  std::abort();
}

const rhp::symbol::TransferRules& rules() {
  static const rhp::symbol::TransferRules kRules = [] {
    auto raw = rhp::symbol::parse_transfer_rules(R"({"version": 1, "situations": [
        {"name": "all", "symbols": {"pointing": ["participant", "direction"], "hands_up": [], "raise_hand": [],
          "head_turn": ["participant", "yaw", "pitch"], "walking": ["position", "velocity"],
          "folding_arms": [], "hand_to_waist": [], "say": []}},
        {"name": "some", "symbols": {"pointing": ["direction"], "head_turn": ["pitch"], "walking": ["velocity"]}},
        {"name": "bare", "symbols": {"pointing": [], "head_turn": [], "walking": [], "say": []}}]})",
                                                 "fuzz rules");
    if (!raw) mismatch("the built-in rules do not parse");
    auto built = rhp::symbol::build(*raw);
    if (!built) mismatch("the built-in rules do not build");
    return std::move(built).value();
  }();
  return kRules;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  rhp::symbol::SymbolList symbols;
  const rhp::Status st = rhp::symbol::decode_symbols(bytes, symbols);
  if (!st.ok()) {
    if (!symbols.empty()) mismatch("a refused message left symbols behind");
    if (st.error().message.rfind("symbol message: ", 0) != 0)
      mismatch("error message does not name the data");
    return 0;
  }
  for (const auto& s : symbols) {
    if (!rhp::symbol::validate(s).ok()) mismatch("decoded an invalid symbol");
    (void)rhp::symbol::to_string(s);
  }

  std::vector<std::uint8_t> again;
  rhp::BinaryWriter w(again);
  rhp::symbol::encode_symbols(symbols.span(), w);
  if (again.size() != size || !std::equal(again.begin(), again.end(), bytes.begin())) {
    mismatch("re-encoding gave different bytes");
  }
  rhp::symbol::SymbolList back;
  if (!rhp::symbol::decode_symbols(again, back).ok()) mismatch("re-encoded bytes do not decode");
  if (back.size() != symbols.size()) mismatch("re-decoded a different count");
  for (std::size_t i = 0; i < symbols.size(); ++i) {
    if (!(back[i] == symbols[i])) mismatch("re-decoded a different symbol");
  }

  for (const auto& situation : rules().situations()) {
    rhp::symbol::SymbolList sent;
    for (const auto& s : symbols) {
      if (auto out = rhp::symbol::apply(situation, s)) {
        if (!rhp::symbol::validate(*out).ok()) mismatch("transfer rules made a symbol invalid");
        if (!sent.push_back(*out)) mismatch("apply made more symbols than it got");
      }
    }
    std::vector<std::uint8_t> filtered;
    rhp::BinaryWriter fw(filtered);
    rhp::symbol::encode_symbols(sent.span(), fw);  // asserts if any is invalid
    rhp::symbol::SymbolList decoded;
    if (!rhp::symbol::decode_symbols(filtered, decoded).ok()) mismatch("filtered symbols do not decode");
    if (decoded.size() != sent.size()) mismatch("filtered symbols decode to a different count");
  }
  return 0;
}
