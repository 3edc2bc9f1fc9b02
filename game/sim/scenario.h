// game::sim — a scenario's rules as a Lua 5.4 script, run inside the
// deterministic sim. Scripts are sandboxed (no os, io, debug, package, no
// binary chunks, no string.dump, no hash-ordered `next`; `pairs` visits keys in
// a canonical order), bounded (an instruction budget per call and a memory
// cap), and keep all their state in one plain table, `game.state`, which the
// engine serialises canonically into the sim's save state and checksum. The
// script API is documented in scripts/README.md.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rhp/core/binary.h"
#include "rhp/core/expected.h"
#include "rhp/symbol/symbol.h"

struct lua_State;

namespace game::sim {

struct ScriptLimits {
  std::uint64_t instructions_per_call = 5'000'000;  // per handler call (one tick does a few)
  std::size_t memory_bytes = 32u << 20;
};

// What a script may ask of the engine (the `rhp` table). The sim implements it.
class ScenarioEngine {
 public:
  struct ParticipantInfo {
    int id = 0;
    int seat = 0;
    std::string role;
    std::string name;
  };
  virtual ~ScenarioEngine() = default;
  virtual std::int32_t tick() const = 0;
  virtual const std::vector<ParticipantInfo>& participants() const = 0;
  virtual void show(std::string_view text) = 0;               // the classroom screen / stage banner
  virtual void bubble(int who, std::string_view text) = 0;    // a speech bubble
  virtual void feedback(int who, std::string_view text) = 0;  // who < 0: everyone
  virtual void add_score(int who, std::int64_t delta) = 0;
  virtual std::int64_t score(int who) const = 0;
  virtual void set_timer(std::string_view name, std::int32_t ticks) = 0;
  virtual void cancel_timer(std::string_view name) = 0;
  virtual void prompt(int who,
                      std::string_view expectation) = 0;  // what is expected next, for bots and the HUD
  virtual void finish(std::string_view result) = 0;
  virtual void log(std::string_view text) = 0;
  virtual std::uint32_t random_below(std::uint32_t bound) = 0;  // the sim's generator
};

// What the script declares about itself (read once at load).
struct ScenarioInfo {
  std::string name;
  std::vector<std::string> words;  // say(token): token i is words[i]
  int min_players = 1;
  int max_players = rhp::symbol::kMaxParticipants;
  bool end_on_error = true;    // false: a handler error is reported and the game goes on
  std::string transfer_rules;  // situation name in the transfer rules file ("" = the site's default)
  std::string behavior;        // behavior model name, assets/behavior/<name>.json ("" = default)
};

class Scenario {
 public:
  // Compiles and runs the chunk (text only) under the sandbox and reads its
  // declaration. `chunk_name` names the script in every message
  // ("scripts/pointing_game.lua:42: ..."). `engine` must outlive the scenario.
  static rhp::Expected<std::unique_ptr<Scenario>> load(std::string_view source, const std::string& chunk_name,
                                                       ScenarioEngine& engine, ScriptLimits limits = {});
  ~Scenario();
  Scenario(const Scenario&) = delete;
  Scenario& operator=(const Scenario&) = delete;

  const ScenarioInfo& info() const { return info_; }

  // The handlers; each is optional in the script. An error (a Lua error, the
  // instruction budget or the memory cap) comes back with the script's name
  // and line, and the state table keeps what the handler had done until then.
  rhp::Status start();
  rhp::Status on_symbol(int who, const rhp::symbol::Symbol& symbol);
  rhp::Status on_timer(std::string_view name);
  rhp::Status on_tick(std::int32_t tick);

  // game.state, canonically: tables by sorted keys (integers, then strings),
  // values nil/boolean/integer/float (bit pattern)/string/table. A function,
  // userdata, a shared or cyclic table in the state is an error naming its path.
  rhp::Status save_state(rhp::BinaryWriter& w) const;
  // Replaces game.state with what save_state wrote.
  rhp::Status load_state(rhp::BinaryReader& r);

  // Instructions the last handler call executed (for the Lua time figure).
  std::uint64_t last_instructions() const { return last_instructions_; }

  // The Lua state's memory and instruction accounting (defined in scenario.cpp).
  struct Alloc;

 private:
  Scenario() = default;
  rhp::Status call(const char* handler, int nargs);
  void push_symbol(int who, const rhp::symbol::Symbol& symbol);

  lua_State* L_ = nullptr;
  std::string chunk_name_;
  ScenarioEngine* engine_ = nullptr;
  ScriptLimits limits_;
  ScenarioInfo info_;
  std::unique_ptr<Alloc> alloc_;
  int scenario_ref_ = 0;  // registry refs
  int game_ref_ = 0;
  std::uint64_t last_instructions_ = 0;
};

}  // namespace game::sim
