#include "game/sim/sim.h"

#include <algorithm>
#include <array>

#include "rhp/core/assert.h"
#include "rhp/core/binary.h"

namespace game::sim {

namespace {

constexpr std::uint32_t kStateMagic = 0x534d4952;  // "RIMS"
constexpr std::uint16_t kStateVersion = 1;
constexpr std::size_t kMaxTimers = 256;
constexpr std::size_t kMaxEventsPerTick = 1024;  // a script that floods the transcript is cut off

void write_string(rhp::BinaryWriter& w, std::string_view s) {
  w.varuint(s.size());  // counts are varuints: BinaryReader::count reads them
  w.bytes({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
}

std::string read_string(rhp::BinaryReader& r, std::string_view what) {
  const std::uint32_t n = r.count(1u << 16, what);
  const auto b = r.bytes(n);
  return r.ok() ? std::string(reinterpret_cast<const char*>(b.data()), b.size()) : std::string();
}

}  // namespace

std::string_view kind_name(SimEvent::Kind kind) {
  switch (kind) {
    case SimEvent::Kind::show:
      return "show";
    case SimEvent::Kind::bubble:
      return "bubble";
    case SimEvent::Kind::feedback:
      return "feedback";
    case SimEvent::Kind::score:
      return "score";
    case SimEvent::Kind::prompt:
      return "prompt";
    case SimEvent::Kind::finish:
      return "finish";
    case SimEvent::Kind::log:
      return "log";
    case SimEvent::Kind::script_error:
      return "script_error";
    case SimEvent::Kind::dropped:
      return "dropped";
  }
  return "?";
}

Sim::Sim(const SimSetup& setup) : setup_(setup), rng_(setup.seed, 0x5eed) {}

rhp::Expected<std::unique_ptr<Sim>> Sim::create(const SimSetup& setup) {
  if (setup.behavior == nullptr) return rhp::fail("sim: no behavior model");
  const std::size_t n = setup.participants.size();
  if (n == 0 || n > static_cast<std::size_t>(rhp::symbol::kMaxParticipants))
    return rhp::fail("sim: " + std::to_string(n) + " participants; a room holds 1 to " +
                     std::to_string(rhp::symbol::kMaxParticipants));
  std::unique_ptr<Sim> sim(new Sim(setup));
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = setup.participants[i];
    sim->participant_info_.push_back({static_cast<int>(i), p.seat, p.role, p.name});
    // Each planner has its own stream, derived from the room's seed.
    sim->planners_.push_back(std::make_unique<rhp::behavior::ActionPlanner>(
        *setup.behavior, setup.seed * 0x9e3779b97f4a7c15ULL + i));
  }
  sim->action_events_.resize(n);
  sim->scores_.assign(n, 0);
  sim->prompts_.assign(n, {});
  sim->prompt_serials_.assign(n, 0);
  auto scenario = Scenario::load(setup.scenario_source, setup.scenario_name, *sim, setup.limits);
  if (!scenario.ok()) return scenario.error();
  sim->scenario_ = std::move(scenario).value();
  const auto& info = sim->scenario_->info();
  if (static_cast<int>(n) < info.min_players || static_cast<int>(n) > info.max_players)
    return rhp::fail(setup.scenario_name + ": " + info.name + " is for " + std::to_string(info.min_players) +
                     " to " + std::to_string(info.max_players) + " participants, not " + std::to_string(n));
  sim->handle(sim->scenario_->start());
  sim->last_instructions_ = sim->scenario_->last_instructions();
  return sim;
}

void Sim::emit(SimEvent::Kind kind, int who, std::string text, std::int64_t value) {
  if (events_.size() >= kMaxEventsPerTick) return;
  if (events_.size() + 1 == kMaxEventsPerTick) {
    events_.push_back(
        {tick_, SimEvent::Kind::log, -1, "more than 1024 events on one tick; the rest are not shown", 0});
    return;
  }
  events_.push_back({tick_, kind, who, std::move(text), value});
}

void Sim::handle(const rhp::Status& st) {
  if (st.ok()) return;
  emit(SimEvent::Kind::script_error, -1, st.error().message);
  if (scenario_->info().end_on_error && !finished_)
    finish("stopped by a script error: " + st.error().message);
}

void Sim::advance(std::int32_t tick, std::span<const Command> commands) {
  RHP_ASSERT(tick == tick_ + 1,
             "Sim::advance: tick " + std::to_string(tick) + " after " + std::to_string(tick_));
  tick_ = tick;
  events_.clear();
  last_instructions_ = 0;
  const std::size_t n = planners_.size();

  // Order by participant, keeping each participant's own order; cap and check.
  // The buffers are the sim's, reused every tick.
  std::vector<Command>& ordered = ordered_;
  ordered.assign(commands.begin(), commands.end());
  std::stable_sort(ordered.begin(), ordered.end(),
                   [](const Command& a, const Command& b) { return a.who < b.who; });
  std::vector<Command>& accepted = accepted_;
  accepted.clear();
  std::size_t run = 0;
  for (std::size_t i = 0; i < ordered.size(); ++i) {
    const Command& c = ordered[i];
    run = (i > 0 && ordered[i - 1].who == c.who) ? run + 1 : 0;
    if (c.who >= n) {
      emit(SimEvent::Kind::dropped, -1, "command for unknown participant " + std::to_string(c.who));
      continue;
    }
    if (auto st = rhp::symbol::validate(c.symbol); !st.ok()) {
      emit(SimEvent::Kind::dropped, c.who, "invalid symbol: " + st.error().message);
      continue;
    }
    if (run >= kMaxCommandsPerParticipantPerTick) {
      emit(SimEvent::Kind::dropped, c.who, "more than 4 commands on one tick");
      continue;
    }
    accepted.push_back(c);
  }

  // Planners: every participant advances every tick (spontaneous actions go on).
  std::array<rhp::symbol::Symbol, kMaxCommandsPerParticipantPerTick> mine{};
  std::size_t a = 0;
  for (std::size_t p = 0; p < n; ++p) {
    std::size_t k = 0;
    while (a < accepted.size() && accepted[a].who == p) mine[k++] = accepted[a++].symbol;
    planners_[p]->advance(tick, std::span(mine.data(), k), action_events_[p]);
  }

  if (finished_) return;
  // Scenario: symbols in order, then the timers due now (by name), then the tick.
  for (const Command& c : accepted) {
    handle(scenario_->on_symbol(c.who, c.symbol));
    last_instructions_ += scenario_->last_instructions();
    if (finished_) return;
  }
  std::vector<std::string>& due = due_;
  due.clear();
  for (const auto& [name, at] : timers_)
    if (at == tick) due.push_back(name);
  std::erase_if(timers_, [tick](const auto& t) { return t.second == tick; });
  for (const auto& name : due) {
    handle(scenario_->on_timer(name));
    last_instructions_ += scenario_->last_instructions();
    if (finished_) return;
  }
  handle(scenario_->on_tick(tick));
  last_instructions_ += scenario_->last_instructions();
}

// --- the engine side of the script API ----------------------------------------

void Sim::show(std::string_view text) {
  screen_ = std::string(text);
  emit(SimEvent::Kind::show, -1, screen_);
}

void Sim::bubble(int who, std::string_view text) { emit(SimEvent::Kind::bubble, who, std::string(text)); }

void Sim::feedback(int who, std::string_view text) { emit(SimEvent::Kind::feedback, who, std::string(text)); }

void Sim::add_score(int who, std::int64_t delta) {
  auto& s = scores_[static_cast<std::size_t>(who)];
  s += delta;
  emit(SimEvent::Kind::score, who, (delta >= 0 ? "+" : "") + std::to_string(delta), s);
}

std::int64_t Sim::score(int who) const { return scores_[static_cast<std::size_t>(who)]; }

void Sim::set_timer(std::string_view name, std::int32_t ticks) {
  auto it = std::lower_bound(timers_.begin(), timers_.end(), name,
                             [](const auto& t, std::string_view n) { return t.first < n; });
  if (it != timers_.end() && it->first == name) {
    it->second = tick_ + ticks;
    return;
  }
  if (timers_.size() >= kMaxTimers) {
    emit(SimEvent::Kind::script_error, -1,
         "more than 256 timers; timer \"" + std::string(name) + "\" not set");
    return;
  }
  timers_.insert(it, {std::string(name), tick_ + ticks});
}

void Sim::cancel_timer(std::string_view name) {
  std::erase_if(timers_, [name](const auto& t) { return t.first == name; });
}

void Sim::prompt(int who, std::string_view expectation) {
  prompts_[static_cast<std::size_t>(who)] = std::string(expectation);
  ++prompt_serials_[static_cast<std::size_t>(who)];
  emit(SimEvent::Kind::prompt, who, std::string(expectation));
}

void Sim::finish(std::string_view result) {
  if (finished_) return;
  finished_ = true;
  result_ = std::string(result);
  timers_.clear();
  for (auto& p : prompts_) p.clear();  // game over: nobody is expected to do anything
  emit(SimEvent::Kind::finish, -1, result_);
}

void Sim::log(std::string_view text) { emit(SimEvent::Kind::log, -1, std::string(text)); }

std::uint32_t Sim::random_below(std::uint32_t bound) { return rng_.below(bound); }

// --- state ----------------------------------------------------------------------

std::uint64_t Sim::setup_fingerprint() const {
  std::vector<std::uint8_t> bytes;
  rhp::BinaryWriter w(bytes);
  w.u64(setup_.behavior->checksum());
  write_string(w, setup_.scenario_source);
  w.u64(setup_.seed);
  w.varuint(setup_.participants.size());
  for (const auto& p : setup_.participants) {
    write_string(w, p.name);
    write_string(w, p.role);
    w.i32(p.seat);
    write_string(w, p.pack);
  }
  return rhp::checksum(bytes);
}

void Sim::write_state(rhp::BinaryWriter& w) const {
  w.u32(kStateMagic);
  w.u16(kStateVersion);
  w.u64(setup_fingerprint());
  w.i32(tick_);
  const auto rng = rng_.save();
  w.u64(rng.state);
  w.u64(rng.increment);
  w.boolean(finished_);
  write_string(w, result_);
  write_string(w, screen_);
  for (std::size_t p = 0; p < planners_.size(); ++p) {
    planners_[p]->save(w);
    w.i64(scores_[p]);
    write_string(w, prompts_[p]);
    w.u32(prompt_serials_[p]);
  }
  w.varuint(timers_.size());
  for (const auto& [name, at] : timers_) {
    write_string(w, name);
    w.i32(at);
  }
}

rhp::Status Sim::save(std::vector<std::uint8_t>& out) const {
  out.clear();
  rhp::BinaryWriter w(out);
  write_state(w);
  return scenario_->save_state(w);
}

std::uint64_t Sim::checksum() const {
  std::vector<std::uint8_t> bytes;
  if (!save(bytes).ok()) return 0;
  return rhp::checksum(bytes);
}

rhp::Status Sim::load(std::span<const std::uint8_t> bytes) {
  rhp::BinaryReader r(bytes, "sim state");
  if (r.u32() != kStateMagic && r.ok()) return rhp::fail("sim state: not a sim state (bad magic)");
  const std::uint16_t version = r.u16();
  if (r.ok() && version != kStateVersion)
    return rhp::fail("sim state: version " + std::to_string(version) + ", this build reads " +
                     std::to_string(kStateVersion));
  const std::uint64_t fingerprint = r.u64();
  if (r.ok() && fingerprint != setup_fingerprint())
    return rhp::fail(
        "sim state: saved for another setup (scenario, behavior model, seed or participants differ)");
  const std::int32_t tick = r.i32();
  rhp::Pcg32::State rng;
  rng.state = r.u64();
  rng.increment = r.u64();
  const bool finished = r.boolean();
  std::string result = read_string(r, "result");
  std::string screen = read_string(r, "screen text");
  // Planners load into copies so a refused state leaves this sim unchanged.
  std::vector<std::unique_ptr<rhp::behavior::ActionPlanner>> planners;
  std::vector<std::int64_t> scores;
  std::vector<std::string> prompts;
  std::vector<std::uint32_t> serials;
  for (std::size_t p = 0; p < planners_.size() && r.ok(); ++p) {
    auto planner = std::make_unique<rhp::behavior::ActionPlanner>(*planners_[p]);
    if (auto st = planner->load(r); !st.ok()) return st;
    planners.push_back(std::move(planner));
    scores.push_back(r.i64());
    prompts.push_back(read_string(r, "prompt"));
    serials.push_back(r.u32());
  }
  const std::uint32_t timer_count = r.count(kMaxTimers, "timers");
  std::vector<std::pair<std::string, std::int32_t>> timers;
  for (std::uint32_t i = 0; i < timer_count && r.ok(); ++i) {
    std::string name = read_string(r, "timer name");
    timers.emplace_back(std::move(name), r.i32());
  }
  if (!r.ok()) return r.finish();
  if (!std::is_sorted(timers.begin(), timers.end()))
    return rhp::fail("sim state: timers are not in canonical order");
  // The scenario's table last: it replaces game.state, so check first that
  // nothing follows it.
  rhp::BinaryReader probe = r;
  probe.bytes(probe.count(64u << 20, "scenario state bytes"));
  if (auto st = probe.finish(); !st.ok()) return st;
  if (auto st = scenario_->load_state(r); !st.ok()) return st;
  tick_ = tick;
  rng_.load(rng);
  finished_ = finished;
  result_ = std::move(result);
  screen_ = std::move(screen);
  planners_ = std::move(planners);
  scores_ = std::move(scores);
  prompts_ = std::move(prompts);
  prompt_serials_ = std::move(serials);
  timers_ = std::move(timers);
  events_.clear();
  for (auto& e : action_events_) e.clear();
  return {};
}

}  // namespace game::sim
