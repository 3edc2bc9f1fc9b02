#include "game/app/play_session.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "rhp/core/binary.h"
#include "rhp/symbol/symbol.h"
#include "rhp/symbol/transfer_rules.h"

namespace rhp::app {

namespace {

constexpr std::size_t kMaxScriptBytes = 1u << 20;

Expected<std::string> read_script(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path + ": cannot open the scenario script");
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  if (text.size() > kMaxScriptBytes) return fail(path + ": over 1 MiB, too big for a scenario script");
  return text;
}

// Lesson casts: the teacher and the students of paper 5.2, then more students.
std::string seat_name(bool lesson, int i) {
  if (lesson) {
    static const char* kNames[] = {"Teacher", "Mr. Blue", "Mr. Green", "Mr. White"};
    if (i < 4) return kNames[i];
    return "Student " + std::to_string(i);
  }
  return "P" + std::to_string(i + 1);
}

std::uint64_t file_hash_of_text(const std::string& text) {
  return rhp::checksum({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
}

// 0 for a file that cannot be read: the gate then compares "missing" with what the other side has.
std::uint64_t file_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return 0;
  std::ostringstream ss;
  ss << in.rdbuf();
  return file_hash_of_text(ss.str());
}

std::string one_line(std::string s) {
  for (std::size_t i = 0; (i = s.find('\n', i)) != std::string::npos;) s.replace(i, 1, " / ");
  return s;
}

}  // namespace

std::string build_id() { return RHP_BUILD_ID; }

std::string script_dir() {
  if (const char* dir = std::getenv("RHP_SCRIPTS"); dir != nullptr && dir[0] != '\0') return dir;
  return RHP_DEFAULT_SCRIPT_DIR;
}

Expected<ScenarioSource> load_scenario_source(const std::string& scenario) {
  if (scenario == "pointing") {
    const std::string path = script_dir() + "/pointing_game.lua";
    auto text = read_script(path);
    if (!text.ok()) return text.error();
    return ScenarioSource{"scripts/pointing_game.lua", std::move(text).value()};
  }
  if (scenario == "free_play") {
    const std::string path = script_dir() + "/free_play.lua";
    auto text = read_script(path);
    if (!text.ok()) return text.error();
    return ScenarioSource{"scripts/free_play.lua", std::move(text).value()};
  }
  if (scenario.rfind("lesson:", 0) == 0) {
    const std::string name = scenario.substr(7);
    if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") != std::string::npos)
      return fail("rhp play: lesson names are a-z, 0-9, '_' and '-', not '" + name + "'");
    // A lesson is its own file followed by the shared lesson engine, run as one
    // chunk named after the lesson, so errors in the lesson carry its own line
    // numbers (scripts/README.md).
    const std::string path = script_dir() + "/lessons/" + name + ".lua";
    auto lesson = read_script(path);
    if (!lesson.ok()) return lesson.error();
    auto engine = read_script(script_dir() + "/lessons/engine.lua");
    if (!engine.ok()) return engine.error();
    return ScenarioSource{"scripts/lessons/" + name + ".lua", lesson.value() + "\n" + engine.value()};
  }
  return fail("rhp play: unknown scenario '" + scenario + "' (pointing, free_play, or lesson:<name>)");
}

Expected<std::unique_ptr<PlaySession>> PlaySession::create(const PlayOptions& o, const SiteModels& models,
                                                           int local_seat) {
  std::vector<int> bot_seats;
  const int bots = o.bots < 0 ? o.players - (local_seat >= 0 ? 1 : 0) : o.bots;
  for (int i = 0; i < o.players && static_cast<int>(bot_seats.size()) < bots; ++i)
    if (i != local_seat) bot_seats.push_back(i);
  return create(o, models, local_seat, bot_seats);
}

Expected<std::unique_ptr<PlaySession>> PlaySession::create(const PlayOptions& o, const SiteModels& models,
                                                           int local_seat,
                                                           const std::vector<int>& bot_seats) {
  auto source = load_scenario_source(o.scenario);
  if (!source.ok()) return source.error();
  const bool lesson = o.scenario.rfind("lesson:", 0) == 0;
  game::sim::SimSetup setup;
  setup.behavior = models.behavior.get();
  setup.scenario_source = source.value().text;
  setup.scenario_name = source.value().name;
  setup.seed = o.seed;
  for (int i = 0; i < o.players; ++i) {
    game::sim::ParticipantSetup p;
    p.name = seat_name(lesson, i);
    p.role = lesson ? (i == 0 ? "teacher" : "student") : "player";
    p.seat = i;
    p.pack = o.packs.empty() ? "human" : o.packs[static_cast<std::size_t>(i) % o.packs.size()];
    setup.participants.push_back(std::move(p));
  }
  auto sim = game::sim::Sim::create(setup);
  if (!sim.ok()) return sim.error();
  std::unique_ptr<PlaySession> s(new PlaySession());
  s->behavior_ = models.behavior;
  s->scenario_ = o.scenario;
  s->fingerprint_.build = build_id();
  s->fingerprint_.scenario = file_hash_of_text(setup.scenario_source);
  s->fingerprint_.behavior = file_hash(asset_dir() + "/behavior/default.json");
  // The scenario chooses the situation's behavior model and transfer rules.
  const game::sim::ScenarioInfo info = sim.value()->scenario_info();
  if (!info.behavior.empty() && info.behavior != "default") {
    if (info.behavior.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") != std::string::npos)
      return fail(setup.scenario_name + ": behavior \"" + info.behavior +
                  "\" is not a model name (a-z 0-9 _ -)");
    const std::string behavior_path = asset_dir() + "/behavior/" + info.behavior + ".json";
    auto chosen = behavior::load_behavior_model(behavior_path);
    s->fingerprint_.behavior = file_hash(behavior_path);
    if (!chosen.ok()) return fail(setup.scenario_name + ": its behavior model: " + chosen.error().message);
    s->behavior_ = std::make_shared<const behavior::BehaviorModel>(std::move(chosen).value());
    setup.behavior = s->behavior_.get();
    sim = game::sim::Sim::create(setup);
    if (!sim.ok()) return sim.error();
  }
  if (!info.transfer_rules.empty()) {
    const std::string rules_path = asset_dir() + "/transfer_rules/default.json";
    s->fingerprint_.rules = file_hash(rules_path);
    auto rules = symbol::load_transfer_rules(rules_path);
    if (!rules.ok()) return rules.error();
    if (rules.value().situation(info.transfer_rules) == nullptr) {
      std::string known;
      for (const auto& sit : rules.value().situations()) known += (known.empty() ? "" : ", ") + sit.name();
      return fail(setup.scenario_name + ": transfer_rules \"" + info.transfer_rules +
                  "\" is not a situation of " + rules_path + " (" + known + ")");
    }
  }
  s->sim_ = std::move(sim).value();
  s->local_seat_ = local_seat;
  for (const int i : bot_seats) {
    if (i < 0 || i >= o.players) continue;
    game::bots::BotConfig c;
    c.seed = o.seed;
    c.error_per_mille = o.bot_error_per_mille;
    c.reaction_ticks = o.bot_reaction_ticks;
    s->bots_.emplace_back(i, c);
  }
  return s;
}

void PlaySession::step(const std::vector<game::sim::Command>& local) {
  std::vector<game::sim::Command> commands = local;
  bot_commands(commands);
  execute(sim_->tick() + 1, std::move(commands));
}

void PlaySession::bot_commands(std::vector<game::sim::Command>& out) {
  const std::int32_t next = sim_->tick() + 1;
  for (auto& b : bots_) {
    b.observe(*sim_);
    b.commands_for(next, out);
  }
}

void PlaySession::execute(std::int32_t tick, std::vector<game::sim::Command> commands, std::size_t shown) {
  commands_ = std::move(commands);
  sim_->advance(tick, commands_);
  if (shown < commands_.size()) commands_.resize(shown);
}

Status PlaySession::load(std::span<const std::uint8_t> state) {
  if (auto st = sim_->load(state); !st.ok()) return st;
  commands_.clear();
  return {};
}

std::string PlaySession::participant_name(int who) const {
  const auto& ps = sim_->participants();
  if (who >= 0 && static_cast<std::size_t>(who) < ps.size()) return ps[static_cast<std::size_t>(who)].name;
  return "everyone";
}

void PlaySession::print_tick(std::FILE* out) const {
  const std::int32_t tick = sim_->tick();
  const auto& words = sim_->scenario_info().words;
  for (const auto& c : commands_) {
    const auto& s = c.symbol;
    if (s.edge != rhp::symbol::Edge::start) continue;  // releases are not news
    std::string what;
    if (s.label == rhp::symbol::Label::say) {
      const auto token = static_cast<std::size_t>(static_cast<std::uint16_t>(s.param[0]));
      what = "says \"" + (token < words.size() ? words[token] : "#" + std::to_string(token)) + "\"";
    } else if (s.label == rhp::symbol::Label::pointing && s.form == rhp::symbol::TargetForm::participant) {
      what = "points at " + participant_name(s.param[0]);
    } else {
      what = rhp::symbol::to_string(s);
    }
    std::fprintf(out, "tick %5d  %-9s %s %s\n", tick, "do", participant_name(c.who).c_str(), what.c_str());
  }
  for (const auto& e : sim_->events()) {
    const std::string kind(game::sim::kind_name(e.kind));
    std::string text = one_line(e.text);
    if (e.kind == game::sim::SimEvent::Kind::score) text += " (" + std::to_string(e.value) + ")";
    if (e.kind == game::sim::SimEvent::Kind::prompt && text.empty()) continue;
    const std::string who = e.who >= 0 ? participant_name(e.who) + ": " : "";
    std::fprintf(out, "tick %5d  %-9s %s%s\n", tick, kind.c_str(), who.c_str(), text.c_str());
  }
}

}  // namespace rhp::app
