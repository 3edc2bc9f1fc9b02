#include "rhp/symbol/codec.h"

#include <array>
#include <string>

namespace rhp::symbol {
namespace {

constexpr std::uint8_t kLabelMask = 0x0f;
constexpr std::uint8_t kReleaseBit = 0x10;
constexpr int kFormShift = 5;
constexpr std::uint8_t kFormMask = 0x03;
constexpr std::uint8_t kReservedBit = 0x80;

// The parameter layout of one label/form: how many fields, and each one's width.
enum class Width : std::uint8_t { u8, i8, i16, u16 };
struct Layout {
  int count = 0;
  std::array<Width, 4> width{};
};

Layout layout(Label l, TargetForm f) {
  switch (l) {
    case Label::pointing:
      if (f == TargetForm::participant) return {1, {Width::u8}};
      if (f == TargetForm::direction) return {3, {Width::i8, Width::i8, Width::i8}};
      return {};
    case Label::head_turn:
      if (f == TargetForm::participant) return {1, {Width::u8}};
      // Pitch is -90..90, so it fits a byte; yaw's -180..180 does not.
      if (f == TargetForm::direction) return {2, {Width::i16, Width::i8}};
      return {};
    case Label::raise_hand:
    case Label::hand_to_waist:
      return {1, {Width::u8}};
    case Label::walking:
      return {4, {Width::i16, Width::i16, Width::i16, Width::i16}};
    case Label::say:
      return {1, {Width::u16}};
    case Label::hands_up:
    case Label::folding_arms:
      return {};
  }
  return {};
}

std::size_t bytes_of(Width w) { return w == Width::i16 || w == Width::u16 ? 2 : 1; }

void assert_valid(const Symbol& s) {
  const Status st = validate(s);
  RHP_ASSERT(st.ok(), "encode_symbols: invalid symbol " + to_string(s) + ": " + st.error().message);
}

}  // namespace

std::size_t encoded_size(const Symbol& s) {
  assert_valid(s);
  const Layout lay = layout(s.label, s.form);
  std::size_t n = 1;
  for (int i = 0; i < lay.count; ++i) n += bytes_of(lay.width[i]);
  return n;
}

void encode_symbols(std::span<const Symbol> symbols, BinaryWriter& w) {
  RHP_ASSERT(symbols.size() <= kMaxSymbolsPerMessage, "encode_symbols: " + std::to_string(symbols.size()) +
                                                          " symbols, the cap is " +
                                                          std::to_string(kMaxSymbolsPerMessage));
  w.u8(kSymbolCodecVersion);
  w.varuint(symbols.size());
  for (const Symbol& s : symbols) {
    assert_valid(s);
    const auto header = static_cast<std::uint8_t>(static_cast<unsigned>(s.label) |
                                                  (s.edge == Edge::release ? kReleaseBit : 0u) |
                                                  (static_cast<unsigned>(s.form) << kFormShift));
    w.u8(header);
    // validate() has checked every value fits its width, so the casts are exact.
    const Layout lay = layout(s.label, s.form);
    for (int i = 0; i < lay.count; ++i) {
      const std::int16_t v = s.param[i];
      switch (lay.width[i]) {
        case Width::u8:
          w.u8(static_cast<std::uint8_t>(v));
          break;
        case Width::i8:
          w.i8(static_cast<std::int8_t>(v));
          break;
        case Width::i16:
          w.i16(v);
          break;
        case Width::u16:
          w.u16(static_cast<std::uint16_t>(v));
          break;
      }
    }
  }
}

Status decode_symbols(BinaryReader& r, SymbolList& out) {
  out.clear();
  auto refuse = [&] {
    out.clear();
    return Status(fail(r.error_message()));
  };
  const std::uint8_t version = r.u8();
  if (r.ok() && version != kSymbolCodecVersion) {
    r.fail("unsupported version " + std::to_string(version) + " (this build reads version " +
           std::to_string(kSymbolCodecVersion) + ")");
  }
  const std::uint32_t count = r.count(static_cast<std::uint32_t>(kMaxSymbolsPerMessage), "symbol");
  if (!r.ok()) return refuse();
  for (std::uint32_t k = 0; k < count; ++k) {
    // Built only on failure: the steady path does not allocate.
    auto where = [k] { return "symbol " + std::to_string(k) + ": "; };
    const std::uint8_t header = r.u8();
    if (!r.ok()) return refuse();
    if ((header & kReservedBit) != 0) {
      r.fail(where() + "reserved header bit 7 is set");
      return refuse();
    }
    Symbol s;
    s.label = static_cast<Label>(header & kLabelMask);
    s.edge = (header & kReleaseBit) != 0 ? Edge::release : Edge::start;
    s.form = static_cast<TargetForm>((header >> kFormShift) & kFormMask);
    // With the parameters still zero, validate() reports on the label and form alone.
    if (static_cast<int>(s.label) >= kLabelCount || !takes_form(s.label, s.form)) {
      r.fail(where() + validate(s).error().message);
      return refuse();
    }
    const Layout lay = layout(s.label, s.form);
    for (int i = 0; i < lay.count; ++i) {
      switch (lay.width[i]) {
        case Width::u8:
          s.param[i] = r.u8();
          break;
        // Sign extension is the point: direction components are signed bytes.
        case Width::i8:
          s.param[i] = r.i8();
          break;  // NOLINT(bugprone-signed-char-misuse)
        case Width::i16:
          s.param[i] = r.i16();
          break;
        // Out-of-range tokens land negative and validate() refuses them.
        case Width::u16:
          s.param[i] = static_cast<std::int16_t>(r.u16());
          break;
      }
    }
    if (!r.ok()) return refuse();
    if (const Status st = validate(s); !st.ok()) {
      r.fail(where() + st.error().message);
      return refuse();
    }
    const bool pushed = out.push_back(s);
    RHP_ASSERT(pushed, "decode_symbols: count was checked against the capacity");
  }
  return {};
}

Status decode_symbols(std::span<const std::uint8_t> bytes, SymbolList& out) {
  BinaryReader r(bytes, "symbol message");
  if (Status st = decode_symbols(r, out); !st.ok()) return st;
  if (Status st = r.finish(); !st.ok()) {
    out.clear();
    return st;
  }
  return {};
}

}  // namespace rhp::symbol
