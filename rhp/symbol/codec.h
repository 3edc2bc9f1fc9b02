// rhp::symbol — the wire form of one participant's symbols for one tick: a
// version byte, a count, and per symbol a header byte plus only the parameters
// its label and form use, each at the smallest width that holds its range.
// net carries these bytes opaquely; the sim decodes them, so decoding refuses
// anything a valid encoder could not have written (one symbol list, one byte string).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "rhp/core/binary.h"
#include "rhp/core/expected.h"
#include "rhp/core/fixed_vector.h"
#include "rhp/symbol/symbol.h"

namespace rhp::symbol {

inline constexpr std::uint8_t kSymbolCodecVersion = 1;
// A person makes a handful of gestures at once; more in one tick is a broken recogniser.
inline constexpr std::size_t kMaxSymbolsPerMessage = 8;
// Header byte + the widest parameters (walking, 4 x i16).
inline constexpr std::size_t kMaxEncodedSymbolBytes = 1 + 8;
// Version + count (one varint byte below 128) + the symbols.
inline constexpr std::size_t kMaxSymbolMessageBytes = 2 + kMaxSymbolsPerMessage * kMaxEncodedSymbolBytes;

using SymbolList = FixedVector<Symbol, kMaxSymbolsPerMessage>;

// Header byte: bits 0-3 label, bit 4 edge (1 = release), bits 5-6 form, bit 7
// reserved (0). Parameters follow, little-endian:
//   pointing participant : u8 P_n           pointing direction : 3 x i8 d
//   head_turn participant: u8 P_n           head_turn direction: i16 yaw, i8 pitch
//   raise_hand, hand_to_waist: u8 side      walking: 4 x i16    say: u16 token
//   hands_up, folding_arms, and form none of pointing/head_turn: nothing
//
// Appends one message to `w`. More than kMaxSymbolsPerMessage symbols, or an
// invalid symbol (see validate), is a programmer error (RHP_ASSERT): the
// recogniser and transfer rules only produce valid symbols.
void encode_symbols(std::span<const Symbol> symbols, BinaryWriter& w);

// The encoded size of one symbol (header + parameters); `s` must be valid.
std::size_t encoded_size(const Symbol& s);

// Reads one message from `r` into `out` (cleared first), leaving `r` after it
// so a message can sit inside a larger payload. Refuses a wrong version, a
// count over the cap, an unknown label or form, a form the label does not
// take, a set reserved bit, out-of-range parameters and truncation; the error
// is r's ("<what>: symbol 1: head_turn: yaw 200 is outside -180..180 at byte 7")
// and `out` is left empty, so no half message is acted on.
Status decode_symbols(BinaryReader& r, SymbolList& out);

// Decodes `bytes` as exactly one message: as above, and trailing bytes are an error.
Status decode_symbols(std::span<const std::uint8_t> bytes, SymbolList& out);

}  // namespace rhp::symbol
