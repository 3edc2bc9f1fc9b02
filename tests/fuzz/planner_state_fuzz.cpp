// Fuzz target for ActionPlanner::load (rhp/behavior/action_planner.h): planner
// states arrive from the network when a site joins. Arbitrary bytes must be
// refused with a message, leaving the planner as it was, or load a state that
// saves back to exactly the bytes read (one encoding per state) and that the
// planner can keep advancing from. Any mismatch aborts.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "rhp/behavior/action_planner.h"

namespace {

[[noreturn]] void mismatch(const char* what) {
  std::fprintf(stderr, "planner_state_fuzz: %s\n", what);
  std::abort();
}

// A fixed copy of assets/behavior/default.json: a state is bound to its model's
// checksum, so the seeds in corpus/planner_state/ stay deep when the asset changes.
constexpr const char* kModel = R"({"format":"rhp.behavior","version":1,
  "mental_parameters":[{"name":"arousal","initial":0.5},{"name":"boredom","initial":0.5},{"name":"fatigue","initial":0.2}],
  "spontaneous":{"idle_ticks":60,"chance_per_tick":0.03},
  "actions":[
    {"name":"pointing","parts":["right_arm","right_hand"],"importance":100,"trigger":{"symbol":"pointing"},
     "ticks":{"outward":9,"hold":0,"homeward":9}},
    {"name":"hands_up","parts":["left_arm","right_arm","left_hand","right_hand"],"importance":100,
     "trigger":{"symbol":"hands_up"},"ticks":{"outward":12,"hold":0,"homeward":12}},
    {"name":"raise_left_hand","parts":["left_arm","left_hand"],"importance":100,
     "trigger":{"symbol":"raise_hand","side":"left"},"ticks":{"outward":12,"hold":0,"homeward":12}},
    {"name":"raise_right_hand","parts":["right_arm","right_hand"],"importance":100,
     "trigger":{"symbol":"raise_hand","side":"right"},"ticks":{"outward":12,"hold":0,"homeward":12}},
    {"name":"head_turn","parts":["head"],"importance":100,"trigger":{"symbol":"head_turn"},
     "ticks":{"outward":9,"hold":0,"homeward":9}},
    {"name":"walking","parts":["left_leg","right_leg"],"importance":100,"trigger":{"symbol":"walking"},
     "ticks":{"outward":12,"hold":0,"homeward":12}},
    {"name":"folding_arms","parts":["left_arm","right_arm","left_hand","right_hand"],"importance":100,
     "trigger":{"symbol":"folding_arms"},
     "spontaneous":{"importance":10,"weight":0.2,"mental":{"boredom":1.0,"arousal":-0.5},"hold":90},
     "ticks":{"outward":15,"hold":0,"homeward":15}},
    {"name":"left_hand_to_waist","parts":["left_arm","left_hand"],"importance":100,
     "trigger":{"symbol":"hand_to_waist","side":"left"},
     "spontaneous":{"importance":10,"weight":0.1,"mental":{"fatigue":0.5,"boredom":0.25},"hold":120},
     "ticks":{"outward":12,"hold":0,"homeward":12}},
    {"name":"right_hand_to_waist","parts":["right_arm","right_hand"],"importance":100,
     "trigger":{"symbol":"hand_to_waist","side":"right"},
     "spontaneous":{"importance":10,"weight":0.1,"mental":{"fatigue":0.5,"boredom":0.25},"hold":120},
     "ticks":{"outward":12,"hold":0,"homeward":12}},
    {"name":"look_around","parts":["head"],
     "spontaneous":{"importance":5,"weight":0.3,"mental":{"arousal":0.5,"boredom":0.5},"hold":45},
     "ticks":{"outward":15,"homeward":15}}]})";

const rhp::behavior::BehaviorModel& model() {
  static const rhp::behavior::BehaviorModel kModelBuilt = [] {
    auto raw = rhp::behavior::parse_behavior_model(kModel, "fuzz model");
    if (!raw) mismatch("the fuzz model does not parse");
    auto m = rhp::behavior::build(*raw);
    if (!m) mismatch("the fuzz model does not build");
    return std::move(m).value();
  }();
  return kModelBuilt;
}

std::vector<std::uint8_t> saved(const rhp::behavior::ActionPlanner& p) {
  std::vector<std::uint8_t> bytes;
  rhp::BinaryWriter w(bytes);
  p.save(w);
  return bytes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using rhp::symbol::Symbol;
  rhp::behavior::ActionPlanner planner(model(), 99);
  const auto before = saved(planner);
  rhp::BinaryReader r({data, size}, "planner state");
  const rhp::Status s = planner.load(r);
  if (!s.ok()) {
    if (s.error().message.rfind("planner state: ", 0) != 0) mismatch("refusal does not name the data");
    if (saved(planner) != before) mismatch("a refused state changed the planner");
    return 0;
  }
  const std::vector<std::uint8_t> read(data, data + r.offset());
  if (saved(planner) != read) mismatch("a loaded state does not save back to the same bytes");

  // Keep going from where the state was. Its ticks sit at fixed offsets (see write_state).
  const bool started = data[29] != 0;
  const auto last_tick =
      static_cast<std::int32_t>(std::uint32_t{data[30]} | std::uint32_t{data[31]} << 8 |
                                std::uint32_t{data[32]} << 16 | std::uint32_t{data[33]} << 24);
  if (started && last_tick > std::numeric_limits<std::int32_t>::max() - 200) return 0;
  std::int32_t tick = started ? last_tick + 1 : 0;
  const std::vector<Symbol> symbols = {Symbol::pointing_at(3), Symbol::hands_up(),
                                       Symbol::walking(5, 5, 5, 5), Symbol::folding_arms().released(),
                                       Symbol::pointing_at(3).released()};
  rhp::behavior::ActionEvents out;
  for (int k = 0; k < 200; ++k, ++tick) {
    std::span<const Symbol> in;
    if (k % 9 == 0)
      in = std::span<const Symbol>(symbols).subspan(static_cast<std::size_t>(k / 9) % symbols.size(), 1);
    planner.advance(tick, in, out);
  }
  rhp::behavior::ActionPlanner copy(model(), 1);
  const auto after = saved(planner);
  rhp::BinaryReader r2(after, "planner state");
  if (!copy.load(r2).ok() || !r2.at_end() || copy.checksum() != planner.checksum()) {
    mismatch("an advanced state does not round-trip");
  }
  return 0;
}
