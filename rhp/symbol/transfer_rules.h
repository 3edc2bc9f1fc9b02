// rhp::symbol — transfer rules (paper 3.2): for each communication situation
// ("seated", "standing", "dance_lesson"), which symbols are sent, which of their
// parameters, and which body parts travel raw instead of being synthesised.
// JSON text → RawTransferRules → build() → immutable TransferRules; every site
// loads the same file and compares checksum() at join.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rhp/body/humanoid.h"
#include "rhp/core/binary.h"
#include "rhp/core/expected.h"
#include "rhp/symbol/symbol.h"

namespace rhp::symbol {

// The parameters a situation may withhold. Only details are withholdable: the
// side of raise_hand / hand_to_waist and the token of say name *which* gesture
// or utterance it is (the behavior model triggers on them), so they always travel.
//   pointing : participant (form participant), direction (form direction)
//   head_turn: participant (form participant), yaw, pitch (form direction)
//   walking  : position (p_x, p_y), velocity (v_x, v_y)
enum class Parameter : std::uint8_t { participant, direction, yaw, pitch, position, velocity };
inline constexpr int kParameterCount = 6;
using ParameterMask = std::uint8_t;  // bit i = Parameter i

std::string_view parameter_name(Parameter p);
std::optional<Parameter> parameter_from_name(std::string_view name);
// Whether `p` is one of label `l`'s withholdable parameters (the table above).
bool has_parameter(Label l, Parameter p);
constexpr ParameterMask parameter_bit(Parameter p) {
  return static_cast<ParameterMask>(1u << static_cast<int>(p));
}

inline constexpr int kTransferRulesVersion = 1;
inline constexpr std::size_t kMaxSituations = 32;
inline constexpr std::size_t kMaxSituationNameLength = 32;
// Raw parts are sent every N ticks; 60 ticks is two seconds at 30 Hz, already
// too coarse to be worth sending raw.
inline constexpr int kMaxRawRateDivisor = 60;
inline constexpr std::size_t kMaxTransferRulesFileBytes = std::size_t{1} << 20;

class Situation {
 public:
  const std::string& name() const { return name_; }
  bool sends(Label l) const { return (sent_labels_ & label_bit(l)) != 0; }
  bool sends(Label l, Parameter p) const {
    return sends(l) && (parameters_[index(l)] & parameter_bit(p)) != 0;
  }
  ParameterMask parameters(Label l) const { return parameters_[index(l)]; }
  // Body parts whose captured motion travels raw (paper: dance training sends legs raw).
  body::PartMask raw_parts() const { return raw_parts_; }
  // Raw parts are sent on ticks divisible by this (1 = every tick).
  int raw_rate_divisor() const { return raw_rate_divisor_; }

  friend bool operator==(const Situation&, const Situation&) = default;

 private:
  friend class TransferRulesBuilder;
  static int index(Label l) { return static_cast<int>(l); }
  static std::uint8_t label_bit(Label l) { return static_cast<std::uint8_t>(1u << index(l)); }

  std::string name_;
  std::uint8_t sent_labels_ = 0;  // bit i = Label i
  std::array<ParameterMask, kLabelCount> parameters_{};
  body::PartMask raw_parts_;
  int raw_rate_divisor_ = 1;
};
static_assert(kLabelCount <= 8, "Situation keeps the sent labels in one byte");

// What `situation` sends of `s`: nullopt when the label is not sent; otherwise
// `s` with withheld parameters zeroed, and a pointing / head_turn whose target
// is withheld entirely turned into form none. A valid symbol gives a valid
// symbol. Releases are filtered like starts: the symbolizer, not this, must
// release what it started when the situation changes. No allocation.
std::optional<Symbol> apply(const Situation& situation, const Symbol& s);

// Plain parsed data: JSON shapes checked, meaning not yet (build() does that).
struct RawTransferRules {
  std::string source;  // file name, for messages
  std::int64_t version = 0;
  struct RawSymbolRule {
    std::string label;
    std::vector<std::string> parameters;
  };
  struct RawSituation {
    std::string where;  // JSON pointer of the situation, for messages ("/situations/1")
    std::string name;
    std::vector<RawSymbolRule> symbols;
    std::vector<std::string> raw_parts;
    std::int64_t raw_rate_divisor = 1;
  };
  std::vector<RawSituation> situations;
};

class TransferRules {
 public:
  const std::string& source() const { return source_; }
  // Sorted by name: the order is canonical, not the file's.
  std::span<const Situation> situations() const { return situations_; }
  // nullptr when there is no such situation. The pointer lives as long as the rules.
  const Situation* situation(std::string_view name) const;
  // The canonical binary form (format version, situations by name, per label the
  // sent flag and parameter mask, raw parts and divisor); checksum() hashes it,
  // so two files that mean the same rules give the same checksum.
  void write_canonical(BinaryWriter& w) const;
  std::uint64_t checksum() const { return checksum_; }

 private:
  friend class TransferRulesBuilder;
  std::string source_;
  std::vector<Situation> situations_;
  std::uint64_t checksum_ = 0;
};

// Parses JSON text (format: assets/transfer_rules/README.md). `source` names the
// file in every message: "default.json: /situations/1: missing \"symbols\"".
// Unknown keys and duplicate keys are refused, so a typo is never ignored.
Expected<RawTransferRules> parse_transfer_rules(std::string_view json_text, std::string_view source);
// Validates: version, situation count, names (1..32 of a-z 0-9 _) and unique,
// labels, parameters of each label and body parts known and listed once, raw
// parts non-empty when given, rate divisor 1..60, and no withheld-vs-raw
// contradiction (walking's velocity synthesises the legs, so it cannot be sent
// while a leg travels raw). Messages name the file and the JSON pointer.
Expected<TransferRules> build(const RawTransferRules& raw);
// Reads a file (at most kMaxTransferRulesFileBytes) and does both.
Expected<TransferRules> load_transfer_rules(const std::string& path);
// Canonical JSON text of the rules (situations by name, labels and parameters
// in order); parsing it back gives rules with the same checksum.
std::string to_json(const TransferRules& rules);

}  // namespace rhp::symbol
