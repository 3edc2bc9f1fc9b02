#include "game/bots/bot.h"

#include <algorithm>
#include <sstream>

namespace game::bots {

namespace {

using rhp::symbol::Symbol;

std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// "say:A" -> {"say", "A"}; "hands_up" -> {"hands_up", ""}.
std::pair<std::string, std::string> verb_of(const std::string& item) {
  const auto colon = item.find(':');
  if (colon == std::string::npos) return {item, ""};
  return {item.substr(0, colon), item.substr(colon + 1)};
}

// A prompt item has no spaces, so a word with spaces ("Nice to meet you!") is
// written with _ for each space; an exact match comes first.
int token_of(const sim::Sim& sim, const std::string& word) {
  const auto& words = sim.scenario_info().words;
  for (std::size_t i = 0; i < words.size(); ++i)
    if (words[i] == word) return static_cast<int>(i);
  std::string spaced = word;
  std::replace(spaced.begin(), spaced.end(), '_', ' ');
  for (std::size_t i = 0; i < words.size(); ++i)
    if (words[i] == spaced) return static_cast<int>(i);
  return -1;
}

}  // namespace

Bot::Bot(int who, BotConfig config)
    : who_(who), config_(config), rng_(config.seed, 0xb07u + static_cast<std::uint64_t>(who)) {}

void Bot::observe(const sim::Sim& sim) {
  const std::uint32_t serial = sim.prompt_serial(who_);
  if (serial == seen_serial_) return;
  seen_serial_ = serial;
  // A new prompt replaces whatever was still to start; held gestures still end.
  std::erase_if(pending_, [](const Scheduled& s) { return s.symbol.edge == rhp::symbol::Edge::start; });
  const std::string& prompt = sim.prompt_of(who_);
  last_plan_.clear();
  if (!prompt.empty() && !sim.finished()) plan(sim, prompt);
}

void Bot::schedule(std::int32_t tick, const Symbol& s, bool hold) {
  pending_.push_back({tick, s});
  if (hold) pending_.push_back({tick + config_.hold_ticks, s.released()});
}

void Bot::plan(const sim::Sim& sim, const std::string& prompt) {
  const int n = static_cast<int>(sim.participants().size());
  auto other_than = [&](int me) {
    if (n < 2) return me;
    const int k = static_cast<int>(rng_.below(static_cast<std::uint32_t>(n - 1)));
    return k >= me ? k + 1 : k;
  };
  // Is this prompt's answer one of the mistakes?
  const bool mistake =
      config_.error_per_mille > 0 && static_cast<int>(rng_.below(1000)) < config_.error_per_mille;
  const int kind = mistake ? static_cast<int>(rng_.below(4)) : -1;  // 0 word, 1 self, 2 action, 3 slow
  if (kind == 3) {
    last_plan_ = "hesitates (too slow)";
    return;
  }
  std::int32_t at =
      sim.tick() + config_.reaction_ticks +
      static_cast<std::int32_t>(rng_.below(static_cast<std::uint32_t>(config_.jitter_ticks + 1)));
  std::ostringstream said;
  for (const std::string& item : split_words(prompt)) {
    const auto [verb, arg] = verb_of(item);
    if (verb == "say") {
      int token = token_of(sim, arg);
      const auto words = sim.scenario_info().words.size();
      if (kind == 0 && words > 1) {
        token = (token + 1 + static_cast<int>(rng_.below(static_cast<std::uint32_t>(words - 1)))) %
                static_cast<int>(words);
      }
      if (token < 0) continue;
      schedule(at, Symbol::say(static_cast<std::uint16_t>(token)), false);
      said << " say " << sim.scenario_info().words[static_cast<std::size_t>(token)];
    } else if (verb == "point") {
      int target = arg == "other" || arg.empty() ? other_than(who_) : std::atoi(arg.c_str());
      if (kind == 1) target = who_;
      if (kind == 2) {
        schedule(at, Symbol::hands_up(), true);
        said << " hands_up (instead of pointing)";
      } else {
        schedule(at, Symbol::pointing_at(static_cast<rhp::symbol::ParticipantId>(target)), true);
        said << " point P" << target + 1;
      }
    } else if (verb == "hands_up") {
      if (kind == 2) {
        schedule(at, Symbol::pointing_at(static_cast<rhp::symbol::ParticipantId>(other_than(who_))), true);
        said << " point (instead of hands up)";
      } else {
        schedule(at, Symbol::hands_up(), true);
        said << " hands_up";
      }
    } else if (verb == "raise_hand") {
      const auto side = arg == "left" ? rhp::symbol::Side::left : rhp::symbol::Side::right;
      schedule(at, Symbol::raise_hand(side), true);
      said << " raise_hand";
    } else if (verb == "head_turn") {
      schedule(at, Symbol::head_turn_to(static_cast<rhp::symbol::ParticipantId>(std::atoi(arg.c_str()))),
               true);
      said << " head_turn P" << std::atoi(arg.c_str()) + 1;
    }
    // Gestures follow one another a few ticks apart, as a person's would.
    at += 4;
  }
  last_plan_ = said.str().empty() ? "" : said.str().substr(1);
}

void Bot::commands_for(std::int32_t tick, std::vector<sim::Command>& out) {
  for (const Scheduled& s : pending_)
    if (s.tick == tick) out.push_back({static_cast<rhp::symbol::ParticipantId>(who_), s.symbol});
  std::erase_if(pending_, [tick](const Scheduled& s) { return s.tick <= tick; });
}

}  // namespace game::bots
