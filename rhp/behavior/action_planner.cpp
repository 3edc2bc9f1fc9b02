#include "rhp/behavior/action_planner.h"

#include <vector>

namespace rhp::behavior {
namespace {

constexpr std::uint32_t kStateMagic = 0x41504852;  // "RHPA"
constexpr std::uint8_t kStateVersion = 1;

// Walking's parameters are a running state (where the person is, how fast),
// not a target: a new walking symbol while walking updates the walk instead of
// stopping and starting again. Every other label's parameters name a target,
// and a new target replans (homeward + outward, fused by the motion layer).
bool parameters_are_running_state(symbol::Label l) { return l == symbol::Label::walking; }

std::uint16_t hold_ticks(const Action& a, bool from_symbol) {
  return from_symbol ? a.durations.hold : a.spontaneous->hold;
}

bool open_hold(const Action& a, bool from_symbol) { return from_symbol && a.durations.hold == 0; }

void push(ActionEvents& out, const ActionEvent& e) {
  // Bounded by construction: each tick has at most one homeward per slot that
  // existed before it and one outward per slot planned on it, all disjoint.
  const bool pushed = out.push_back(e);
  RHP_ASSERT(pushed, "ActionPlanner: more events in a tick than kMaxEventsPerTick");
}

}  // namespace

ActionPlanner::ActionPlanner(const BehaviorModel& model, std::uint64_t seed) : model_(&model), rng_(seed) {
  RHP_ASSERT(model.mental_parameters().size() <= kMaxMentalParameters,
             "ActionPlanner: model has too many mental parameters");
  RHP_ASSERT(!model.actions().empty() && model.actions().size() <= kMaxActions,
             "ActionPlanner: model not built");
  for (std::size_t i = 0; i < model.mental_parameters().size(); ++i)
    mental_[i] = model.mental_parameters()[i].initial;
}

Fixed ActionPlanner::mental(std::size_t parameter) const {
  RHP_ASSERT(parameter < model_->mental_parameters().size(), "ActionPlanner::mental: no such parameter");
  return mental_[parameter];
}

void ActionPlanner::set_mental(std::size_t parameter, Fixed value) {
  RHP_ASSERT(parameter < model_->mental_parameters().size(), "ActionPlanner::set_mental: no such parameter");
  mental_[parameter] = value;
}

std::optional<ActionId> ActionPlanner::holder(body::BodyPart part) const {
  for (const Slot& s : slots_) {
    if (s.parts.contains(part)) return s.action;
  }
  return std::nullopt;
}

std::int32_t ActionPlanner::importance(const Slot& s) const {
  const Action& a = model_->action(s.action);
  return s.from_symbol ? a.importance : a.spontaneous->importance;
}

void ActionPlanner::advance(std::int32_t tick, std::span<const symbol::Symbol> symbols, ActionEvents& out) {
  RHP_ASSERT(symbols.size() <= kMaxSymbolsPerTick,
             "ActionPlanner::advance: more than kMaxSymbolsPerTick symbols");
  RHP_ASSERT(!started_ || std::int64_t{tick} == std::int64_t{last_tick_} + 1,
             "ActionPlanner::advance: ticks must follow each other");
  if (!started_) {
    started_ = true;
    // Idle time counts from the first tick the planner sees.
    last_symbol_tick_ = tick;
  }
  last_tick_ = tick;
  out.clear();
  for (Slot& s : slots_) s.fresh = false;

  finish_phases(out);
  for (const symbol::Symbol& s : symbols) {
    // The codec refuses invalid symbols; one that slips through is ignored, not trusted.
    if (!symbol::validate(s).ok()) continue;
    if (!model_->action_for(s)) continue;
    last_symbol_tick_ = tick;
    if (s.edge == symbol::Edge::start) {
      plan_symbol(tick, s, out);
    } else {
      release_symbol(tick, s, out);
    }
  }
  plan_spontaneous(tick, out);
}

void ActionPlanner::start_homeward(std::int32_t tick, Slot& s, ActionEvents& out) const {
  const Action& a = model_->action(s.action);
  s.phase = SlotPhase::homeward;
  s.remaining = a.durations.homeward;
  s.released = false;
  ActionEvent e;
  e.tick = tick;
  e.action = s.action;
  e.phase = Phase::homeward;
  e.parts = s.parts;
  e.duration_ticks = a.durations.homeward;
  e.from_symbol = s.from_symbol;
  e.symbol = s.symbol;
  push(out, e);
}

void ActionPlanner::start_outward(std::int32_t tick, ActionId action, bool from_symbol,
                                  const symbol::Symbol& sym, ActionEvents& out) {
  const Action& a = model_->action(action);
  Slot s;
  s.action = action;
  s.phase = SlotPhase::outward;
  s.from_symbol = from_symbol;
  s.remaining = a.durations.outward;
  s.parts = a.parts;
  s.symbol = from_symbol ? sym : symbol::Symbol{};
  s.fresh = true;
  const bool pushed = slots_.push_back(s);
  // The parts were freed first and every slot owns at least one part.
  RHP_ASSERT(pushed, "ActionPlanner: more slots than body parts");
  ActionEvent e;
  e.tick = tick;
  e.action = action;
  e.phase = Phase::outward;
  e.parts = a.parts;
  e.duration_ticks = a.durations.outward;
  e.from_symbol = from_symbol;
  e.symbol = s.symbol;
  push(out, e);
}

void ActionPlanner::finish_phases(ActionEvents& out) {
  const std::int32_t tick = last_tick_;
  for (std::size_t i = 0; i < slots_.size();) {
    Slot& s = slots_[i];
    const Action& a = model_->action(s.action);
    if (s.remaining == 0) {  // open hold: only a release ends it
      ++i;
      continue;
    }
    if (--s.remaining > 0) {
      ++i;
      continue;
    }
    switch (s.phase) {
      case SlotPhase::outward:
        if (open_hold(a, s.from_symbol)) {
          if (s.released) {
            start_homeward(tick, s, out);
          } else {
            s.phase = SlotPhase::hold;
            s.remaining = 0;
          }
        } else {
          s.phase = SlotPhase::hold;
          s.remaining = hold_ticks(a, s.from_symbol);
        }
        ++i;
        break;
      case SlotPhase::hold:
        start_homeward(tick, s, out);
        ++i;
        break;
      case SlotPhase::homeward:
        slots_.erase(i);  // back at the neutral posture
        break;
    }
  }
}

void ActionPlanner::plan_symbol(std::int32_t tick, const symbol::Symbol& sym, ActionEvents& out) {
  const ActionId id = *model_->action_for(sym);
  const Action& a = model_->action(id);

  // Pass 1: decide, changing nothing. Slots in outward or hold hold their parts;
  // homeward slots never stand in the way (paper 4.1.1).
  for (Slot& s : slots_) {
    if (!s.parts.intersects(a.parts) || s.phase == SlotPhase::homeward) continue;
    if (s.action == id) {
      // A slot of this action owns exactly its parts, so it is the only one here.
      if (!s.from_symbol) {
        // The spontaneous habit becomes the participant's intention: keep the
        // posture, take the symbol's importance and hold rule.
        s.from_symbol = true;
        s.symbol = sym;
        s.released = false;
        if (s.phase == SlotPhase::hold) s.remaining = a.durations.hold;  // 0 = open hold
        return;
      }
      if (s.symbol == sym || parameters_are_running_state(sym.label)) {
        // The same request again: keep holding (a finite hold starts over).
        s.symbol = sym;
        s.released = false;
        if (s.phase == SlotPhase::hold && a.durations.hold > 0) s.remaining = a.durations.hold;
        return;
      }
      continue;  // a new target for the same action: equal importance, replanned below
    }
    if (importance(s) > a.importance) return;  // lower importance than what holds the parts: ignored
  }

  // Pass 2: what holds the parts goes homeward first (paper 4.1.2), in slot order.
  for (std::size_t i = 0; i < slots_.size();) {
    Slot& s = slots_[i];
    if (!s.parts.intersects(a.parts)) {
      ++i;
      continue;
    }
    if (s.phase != SlotPhase::homeward && s.fresh) {
      // Planned earlier on this very tick: it never started, so its outward is
      // withdrawn instead of being followed by a homeward on the same tick.
      for (std::size_t k = 0; k < out.size(); ++k) {
        if (out[k].phase == Phase::outward && out[k].action == s.action && out[k].parts == s.parts) {
          out.erase(k);
          break;
        }
      }
      slots_.erase(i);
      continue;
    }
    if (s.phase != SlotPhase::homeward) start_homeward(tick, s, out);
    // The new outward takes the parts over; the motion layer fuses the two.
    s.parts = s.parts.without(a.parts);
    if (s.parts.empty()) {
      slots_.erase(i);
    } else {
      ++i;
    }
  }
  start_outward(tick, id, true, sym, out);
}

void ActionPlanner::release_symbol(std::int32_t tick, const symbol::Symbol& sym, ActionEvents& out) {
  const ActionId id = *model_->action_for(sym);
  const Action& a = model_->action(id);
  // A finite hold is the action's own length; only an open hold waits for the release.
  if (a.durations.hold != 0) return;
  for (Slot& s : slots_) {
    if (s.action != id || !s.from_symbol) continue;
    if (s.phase == SlotPhase::hold) {
      start_homeward(tick, s, out);
    } else if (s.phase == SlotPhase::outward) {
      s.released = true;
    }
    return;
  }
}

void ActionPlanner::plan_spontaneous(std::int32_t tick, ActionEvents& out) {
  if (std::int64_t{tick} - last_symbol_tick_ < model_->idle_ticks()) return;
  for (const Slot& s : slots_) {
    if (s.from_symbol) return;  // the participant is doing something: no habits over it
  }
  const Fixed chance = model_->spontaneous_chance();
  if (chance == Fixed()) return;
  if (static_cast<std::int64_t>(rng_.below(static_cast<std::uint32_t>(Fixed::kOne))) >= chance.raw()) return;

  body::PartMask busy;
  for (const Slot& s : slots_) busy = busy | s.parts;
  std::array<std::int64_t, kMaxActions> weights{};
  std::int64_t total = 0;
  const auto actions = model_->actions();
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const Action& a = actions[i];
    if (!a.spontaneous || a.parts.intersects(busy)) continue;
    Fixed w = a.spontaneous->base_weight;
    for (const MentalWeight& mw : a.spontaneous->mental_weights) w += mw.weight * mental_[mw.parameter];
    weights[i] = w < Fixed() ? 0 : w.raw();
    total += weights[i];
  }
  if (total == 0) return;
  // Two draws make 64 bits; the bias of the modulo is below 2^-26 at the
  // largest possible total and the same on every site.
  const std::uint64_t draw = (std::uint64_t{rng_.next()} << 32) | rng_.next();
  std::int64_t pick = static_cast<std::int64_t>(draw % static_cast<std::uint64_t>(total));
  for (std::size_t i = 0; i < actions.size(); ++i) {
    if (pick < weights[i]) {
      start_outward(tick, static_cast<ActionId>(i), false, symbol::Symbol{}, out);
      return;
    }
    pick -= weights[i];
  }
}

// --- save / load -----------------------------------------------------------

void ActionPlanner::write_state(BinaryWriter& w) const {
  w.u32(kStateMagic);
  w.u8(kStateVersion);
  w.u64(model_->checksum());
  const Pcg32::State rng = rng_.save();
  w.u64(rng.state);
  w.u64(rng.increment);
  w.boolean(started_);
  w.i32(last_tick_);
  w.i32(last_symbol_tick_);
  const std::size_t mental_count = model_->mental_parameters().size();
  w.varuint(mental_count);
  for (std::size_t i = 0; i < mental_count; ++i) w.fixed(mental_[i]);
  w.varuint(slots_.size());
  for (const Slot& s : slots_) {
    w.u16(s.action);
    w.u8(static_cast<std::uint8_t>(s.phase));
    w.boolean(s.from_symbol);
    w.boolean(s.released);
    w.u16(s.remaining);
    w.u16(s.parts.bits());
    w.u8(static_cast<std::uint8_t>(s.symbol.label));
    w.u8(static_cast<std::uint8_t>(s.symbol.edge));
    w.u8(static_cast<std::uint8_t>(s.symbol.form));
    for (std::int16_t p : s.symbol.param) w.i16(p);
  }
}

void ActionPlanner::save(BinaryWriter& w) const { write_state(w); }

std::uint64_t ActionPlanner::checksum() const {
  std::vector<std::uint8_t> bytes;
  BinaryWriter w(bytes);
  write_state(w);
  return rhp::checksum(bytes);
}

Status ActionPlanner::load(BinaryReader& r) {
  // Everything is read into locals and checked; the planner changes only at the end.
  auto refuse = [&r](const std::string& reason) {
    r.fail(reason);
    return fail(r.error_message());
  };
  auto failed = [&r]() { return fail(r.error_message()); };

  if (r.u32() != kStateMagic && r.ok()) return refuse("not an action planner state (bad magic)");
  const std::uint8_t version = r.u8();
  if (r.ok() && version != kStateVersion) {
    return refuse("unsupported planner state version " + std::to_string(version) + " (this build reads " +
                  std::to_string(kStateVersion) + ")");
  }
  const std::uint64_t model_checksum = r.u64();
  if (r.ok() && model_checksum != model_->checksum()) {
    return refuse("the state was saved with another behavior model (checksum differs)");
  }
  Pcg32::State rng;
  rng.state = r.u64();
  rng.increment = r.u64();
  if (r.ok() && (rng.increment & 1u) == 0) return refuse("generator increment must be odd");
  const bool started = r.boolean();
  const std::int32_t last_tick = r.i32();
  const std::int32_t last_symbol_tick = r.i32();
  if (!r.ok()) return failed();
  if (!started && (last_tick != 0 || last_symbol_tick != 0))
    return refuse("a planner that never ran has ticks");
  if (last_symbol_tick > last_tick) return refuse("last symbol tick is after the last tick");

  const std::size_t model_mental = model_->mental_parameters().size();
  const std::uint32_t mental_count = r.count(kMaxMentalParameters, "mental parameter");
  if (!r.ok()) return failed();
  if (mental_count != model_mental) {
    return refuse(std::to_string(mental_count) + " mental parameters, the model has " +
                  std::to_string(model_mental));
  }
  std::array<Fixed, kMaxMentalParameters> mental{};
  for (std::size_t i = 0; i < mental_count; ++i) mental[i] = r.fixed();

  const std::uint32_t slot_count = r.count(body::kBodyPartCount, "slot");
  if (!r.ok()) return failed();
  if (!started && slot_count != 0) return refuse("a planner that never ran has planned actions");
  Slots slots;
  body::PartMask owned;
  for (std::uint32_t i = 0; i < slot_count; ++i) {
    const std::string at = "slot " + std::to_string(i) + ": ";
    Slot s;
    s.action = r.u16();
    const std::uint8_t phase = r.u8();
    s.from_symbol = r.boolean();
    s.released = r.boolean();
    s.remaining = r.u16();
    s.parts = body::PartMask(r.u16());
    s.symbol.label = static_cast<symbol::Label>(r.u8());
    s.symbol.edge = static_cast<symbol::Edge>(r.u8());
    s.symbol.form = static_cast<symbol::TargetForm>(r.u8());
    for (std::int16_t& p : s.symbol.param) p = r.i16();
    if (!r.ok()) return failed();

    if (s.action >= model_->actions().size()) {
      return refuse(at + "action " + std::to_string(s.action) + " is not in the model (" +
                    std::to_string(model_->actions().size()) + " actions)");
    }
    if (phase >= kSlotPhaseCount) return refuse(at + "unknown phase " + std::to_string(phase));
    s.phase = static_cast<SlotPhase>(phase);
    const Action& a = model_->action(s.action);
    if (s.parts.empty() || s.parts.without(a.parts) != body::PartMask()) {
      return refuse(at + "parts are not a non-empty subset of " + a.name + "'s");
    }
    if (s.phase != SlotPhase::homeward && s.parts != a.parts) {
      return refuse(at + "an outward or hold must own all of " + a.name + "'s parts");
    }
    if (s.parts.intersects(owned)) return refuse(at + "parts overlap an earlier slot");
    owned = owned | s.parts;
    if (s.from_symbol) {
      if (!a.symbol_trigger) return refuse(at + a.name + " has no symbol trigger");
      if (!symbol::validate(s.symbol).ok() || s.symbol.edge != symbol::Edge::start ||
          model_->action_for(s.symbol) != s.action) {
        return refuse(at + "its symbol does not start " + a.name);
      }
    } else {
      if (!a.spontaneous) return refuse(at + a.name + " is not spontaneous");
      if (!(s.symbol == symbol::Symbol{})) return refuse(at + "a spontaneous action carries a symbol");
    }
    if (s.released && !(s.phase == SlotPhase::outward && open_hold(a, s.from_symbol))) {
      return refuse(at + "released outside an outward that waits for its release");
    }
    std::uint16_t max_remaining = 0;
    std::uint16_t min_remaining = 1;
    switch (s.phase) {
      case SlotPhase::outward:
        max_remaining = a.durations.outward;
        break;
      case SlotPhase::hold:
        if (open_hold(a, s.from_symbol)) min_remaining = 0;
        max_remaining = open_hold(a, s.from_symbol) ? 0 : hold_ticks(a, s.from_symbol);
        break;
      case SlotPhase::homeward:
        max_remaining = a.durations.homeward;
        break;
    }
    if (s.remaining < min_remaining || s.remaining > max_remaining) {
      return refuse(at + std::to_string(s.remaining) + " ticks left is outside " +
                    std::to_string(min_remaining) + ".." + std::to_string(max_remaining));
    }
    const bool pushed = slots.push_back(s);
    RHP_ASSERT(pushed, "slot count was checked against the capacity");
  }

  rng_.load(rng);
  started_ = started;
  last_tick_ = last_tick;
  last_symbol_tick_ = last_symbol_tick;
  mental_ = mental;
  slots_ = slots;
  return {};
}

}  // namespace rhp::behavior
