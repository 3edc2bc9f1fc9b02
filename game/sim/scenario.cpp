#include "game/sim/scenario.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <lua.hpp>
#include <set>
#include <variant>

namespace game::sim {

struct Scenario::Alloc {
  std::size_t used = 0;
  std::size_t limit = 0;
  std::uint64_t instructions = 0;
  std::uint64_t instruction_limit = 0;
};

namespace {

constexpr int kHookStep = 1000;  // instructions between budget checks
constexpr std::size_t kMaxStateDepth = 32;
constexpr std::uint32_t kMaxStateEntries = 1u << 16;  // per table
constexpr std::uint32_t kMaxStateString = 1u << 20;
constexpr std::size_t kMaxText = 4096;  // text the engine takes from a script

enum Tag : std::uint8_t { kFalse = 1, kTrue = 2, kInteger = 3, kFloat = 4, kString = 5, kTable = 6 };

Scenario::Alloc& alloc_of(lua_State* L) { return **static_cast<Scenario::Alloc**>(lua_getextraspace(L)); }

void* lua_alloc(void* ud, void* ptr, std::size_t osize, std::size_t nsize) {
  auto* a = static_cast<Scenario::Alloc*>(ud);
  const std::size_t old = ptr == nullptr ? 0 : osize;
  if (nsize == 0) {
    a->used -= old;
    std::free(ptr);
    return nullptr;
  }
  if (a->used - old + nsize > a->limit) return nullptr;  // Lua raises "not enough memory"
  void* p = std::realloc(ptr, nsize);
  if (p != nullptr) a->used = a->used - old + nsize;
  return p;
}

// The budget: every kHookStep instructions; past the limit, an error at the running line.
void count_hook(lua_State* L, lua_Debug*) {
  Scenario::Alloc& a = alloc_of(L);
  a.instructions += kHookStep;
  if (a.instructions <= a.instruction_limit) return;
  lua_Debug ar;
  std::string where;
  if (lua_getstack(L, 0, &ar) && lua_getinfo(L, "Sl", &ar) && ar.currentline > 0)
    where = std::string(ar.short_src) + ":" + std::to_string(ar.currentline) + ": ";
  lua_pushfstring(L, "%sstopped: over the budget of %d instructions in one call (a runaway loop?)",
                  where.c_str(), static_cast<int>(a.instruction_limit));
  lua_error(L);
}

ScenarioEngine& engine_of(lua_State* L) {
  return *static_cast<ScenarioEngine*>(lua_touserdata(L, lua_upvalueindex(1)));
}

std::string_view text_arg(lua_State* L, int i) {
  std::size_t n = 0;
  const char* s = luaL_checklstring(L, i, &n);
  if (n > kMaxText) luaL_argerror(L, i, "text longer than 4096 bytes");
  return {s, n};
}

int participant_arg(lua_State* L, int i, bool allow_everyone = false) {
  if (allow_everyone && lua_isnoneornil(L, i)) return -1;
  const lua_Integer who = luaL_checkinteger(L, i);
  const auto& ps = engine_of(L).participants();
  const bool known = std::any_of(ps.begin(), ps.end(), [&](const auto& p) { return p.id == who; });
  if (!known) luaL_argerror(L, i, "no such participant");
  return static_cast<int>(who);
}

int api_tick(lua_State* L) {
  lua_pushinteger(L, engine_of(L).tick());
  return 1;
}

int api_participants(lua_State* L) {
  const auto& ps = engine_of(L).participants();
  lua_createtable(L, static_cast<int>(ps.size()), 0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    lua_createtable(L, 0, 4);
    lua_pushinteger(L, ps[i].id);
    lua_setfield(L, -2, "id");
    lua_pushinteger(L, ps[i].seat);
    lua_setfield(L, -2, "seat");
    lua_pushlstring(L, ps[i].role.data(), ps[i].role.size());
    lua_setfield(L, -2, "role");
    lua_pushlstring(L, ps[i].name.data(), ps[i].name.size());
    lua_setfield(L, -2, "name");
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  return 1;
}

int api_name(lua_State* L) {
  const int who = participant_arg(L, 1);
  for (const auto& p : engine_of(L).participants()) {
    if (p.id == who) {
      lua_pushlstring(L, p.name.data(), p.name.size());
      return 1;
    }
  }
  return 0;
}

int api_show(lua_State* L) {
  engine_of(L).show(text_arg(L, 1));
  return 0;
}
int api_bubble(lua_State* L) {
  const int who = participant_arg(L, 1);
  engine_of(L).bubble(who, text_arg(L, 2));
  return 0;
}
int api_feedback(lua_State* L) {
  const int who = participant_arg(L, 1, true);
  engine_of(L).feedback(who, text_arg(L, 2));
  return 0;
}
int api_score(lua_State* L) {
  const int who = participant_arg(L, 1);
  if (!lua_isnoneornil(L, 2)) engine_of(L).add_score(who, luaL_checkinteger(L, 2));
  lua_pushinteger(L, engine_of(L).score(who));
  return 1;
}
int api_timer(lua_State* L) {
  const std::string_view name = text_arg(L, 1);
  const lua_Integer ticks = luaL_checkinteger(L, 2);
  if (ticks < 1 || ticks > 30 * 3600) luaL_argerror(L, 2, "ticks must be 1 .. 108000 (an hour)");
  engine_of(L).set_timer(name, static_cast<std::int32_t>(ticks));
  return 0;
}
int api_cancel(lua_State* L) {
  engine_of(L).cancel_timer(text_arg(L, 1));
  return 0;
}
int api_prompt(lua_State* L) {
  const int who = participant_arg(L, 1);
  engine_of(L).prompt(who, lua_isnoneornil(L, 2) ? std::string_view() : text_arg(L, 2));
  return 0;
}
int api_finish(lua_State* L) {
  engine_of(L).finish(text_arg(L, 1));
  return 0;
}
int api_log(lua_State* L) {
  // Like print: every argument through tostring, separated by spaces.
  std::string line;
  const int n = lua_gettop(L);
  for (int i = 1; i <= n; ++i) {
    std::size_t len = 0;
    const char* s = luaL_tolstring(L, i, &len);
    if (i > 1) line += ' ';
    line.append(s, std::min(len, kMaxText));
    lua_pop(L, 1);
  }
  engine_of(L).log(line);
  return 0;
}
int api_random(lua_State* L) {
  const lua_Integer n = luaL_checkinteger(L, 1);
  if (n < 1 || n > 0x7fffffff) luaL_argerror(L, 1, "bound must be 1 .. 2^31-1");
  lua_pushinteger(L, 1 + engine_of(L).random_below(static_cast<std::uint32_t>(n)));
  return 1;
}

// Keys in canonical order: numbers (integers and floats by value), then
// strings by bytes, then false, true. Other key types have no such order.
struct Key {
  int rank = 0;  // 0 number, 1 string, 2 boolean
  double number = 0.0;
  lua_Integer integer = 0;
  bool is_integer = false;
  std::string text;
  bool boolean = false;
};

bool key_less(const Key& a, const Key& b) {
  if (a.rank != b.rank) return a.rank < b.rank;
  if (a.rank == 0) {
    if (a.is_integer && b.is_integer) return a.integer < b.integer;
    const double x = a.is_integer ? static_cast<double>(a.integer) : a.number;
    const double y = b.is_integer ? static_cast<double>(b.integer) : b.number;
    return x < y;
  }
  if (a.rank == 1) return a.text < b.text;
  return !a.boolean && b.boolean;
}

// Reads the key at `index`; false when it has no canonical order.
bool read_key(lua_State* L, int index, Key& k) {
  switch (lua_type(L, index)) {
    case LUA_TNUMBER:
      k.rank = 0;
      k.is_integer = lua_isinteger(L, index) != 0;
      if (k.is_integer)
        k.integer = lua_tointeger(L, index);
      else
        k.number = lua_tonumber(L, index);
      return true;
    case LUA_TSTRING: {
      k.rank = 1;
      std::size_t n = 0;
      const char* s = lua_tolstring(L, index, &n);
      k.text.assign(s, n);
      return true;
    }
    case LUA_TBOOLEAN:
      k.rank = 2;
      k.boolean = lua_toboolean(L, index) != 0;
      return true;
    default:
      return false;
  }
}

std::string key_text(const Key& k) {
  if (k.rank == 0) return k.is_integer ? std::to_string(k.integer) : std::to_string(k.number);
  if (k.rank == 1) return k.text;
  return k.boolean ? "true" : "false";
}

void push_key(lua_State* L, const Key& k) {
  if (k.rank == 0) {
    if (k.is_integer)
      lua_pushinteger(L, k.integer);
    else
      lua_pushnumber(L, k.number);
  } else if (k.rank == 1) {
    lua_pushlstring(L, k.text.data(), k.text.size());
  } else {
    lua_pushboolean(L, k.boolean);
  }
}

// The table's keys, sorted; false (with an error message pushed) on a key of another type.
bool sorted_keys(lua_State* L, int table, std::vector<Key>& keys) {
  table = lua_absindex(L, table);
  lua_pushnil(L);
  while (lua_next(L, table) != 0) {
    Key k;
    if (!read_key(L, -2, k)) {
      lua_pop(L, 2);
      lua_pushfstring(L, "a %s key has no canonical order", luaL_typename(L, -2));
      return false;
    }
    keys.push_back(std::move(k));
    lua_pop(L, 1);
  }
  std::sort(keys.begin(), keys.end(), key_less);
  return true;
}

// pairs() in canonical key order: the keys are sorted once when the loop starts.
int sorted_pairs_next(lua_State* L) {
  // upvalue 1: array of keys; upvalue 2: position
  const lua_Integer i = lua_tointeger(L, lua_upvalueindex(2)) + 1;
  lua_pushinteger(L, i);
  lua_replace(L, lua_upvalueindex(2));
  if (lua_rawgeti(L, lua_upvalueindex(1), i) == LUA_TNIL) return 1;  // end: nil
  lua_pushvalue(L, -1);
  lua_rawget(L, 1);
  return 2;
}

int sorted_pairs(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  std::vector<Key> keys;
  if (!sorted_keys(L, 1, keys)) return luaL_error(L, "pairs: %s", lua_tostring(L, -1));
  lua_createtable(L, static_cast<int>(keys.size()), 0);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    push_key(L, keys[i]);
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  lua_pushinteger(L, 0);
  lua_pushcclosure(L, sorted_pairs_next, 2);
  lua_pushvalue(L, 1);
  lua_pushnil(L);
  return 3;
}

// setmetatable without the metamethods whose effects depend on the collector.
int safe_setmetatable(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  if (!lua_isnil(L, 2)) luaL_checktype(L, 2, LUA_TTABLE);
  if (lua_istable(L, 2)) {
    for (const char* field : {"__gc", "__mode", "__close"}) {
      if (lua_getfield(L, 2, field) != LUA_TNIL)
        return luaL_error(L, "setmetatable: %s is not allowed in a scenario", field);
      lua_pop(L, 1);
    }
  }
  lua_settop(L, 2);
  lua_setmetatable(L, 1);
  return 1;
}

void remove_global(lua_State* L, const char* name) {
  lua_pushnil(L);
  lua_setglobal(L, name);
}

void remove_field(lua_State* L, const char* table, const char* field) {
  if (lua_getglobal(L, table) == LUA_TTABLE) {
    lua_pushnil(L);
    lua_setfield(L, -2, field);
  }
  lua_pop(L, 1);
}

void open_sandbox(lua_State* L, ScenarioEngine& engine) {
  // Only these libraries exist: no os, io, debug, package, coroutine.
  luaL_requiref(L, LUA_GNAME, luaopen_base, 1);
  luaL_requiref(L, LUA_TABLIBNAME, luaopen_table, 1);
  luaL_requiref(L, LUA_STRLIBNAME, luaopen_string, 1);
  luaL_requiref(L, LUA_MATHLIBNAME, luaopen_math, 1);
  luaL_requiref(L, LUA_UTF8LIBNAME, luaopen_utf8, 1);
  lua_pop(L, 5);
  for (const char* g : {"dofile", "loadfile", "load", "require", "collectgarbage", "next", "print"})
    remove_global(L, g);
  remove_field(L, LUA_STRLIBNAME, "dump");     // binary chunks
  remove_field(L, LUA_MATHLIBNAME, "random");  // rhp.random is the sim's generator
  remove_field(L, LUA_MATHLIBNAME, "randomseed");
  lua_pushcfunction(L, sorted_pairs);
  lua_setglobal(L, "pairs");
  lua_pushcfunction(L, safe_setmetatable);
  lua_setglobal(L, "setmetatable");

  static const luaL_Reg api[] = {{"tick", api_tick},     {"participants", api_participants},
                                 {"name", api_name},     {"show", api_show},
                                 {"bubble", api_bubble}, {"feedback", api_feedback},
                                 {"score", api_score},   {"timer", api_timer},
                                 {"cancel", api_cancel}, {"prompt", api_prompt},
                                 {"finish", api_finish}, {"log", api_log},
                                 {"random", api_random}, {nullptr, nullptr}};
  lua_newtable(L);
  lua_pushlightuserdata(L, &engine);
  luaL_setfuncs(L, api, 1);
  lua_setglobal(L, "rhp");
  // print goes to the transcript like rhp.log.
  lua_getglobal(L, "rhp");
  lua_getfield(L, -1, "log");
  lua_setglobal(L, "print");
  lua_pop(L, 1);
}

int message_handler(lua_State* L) {
  if (lua_type(L, 1) != LUA_TSTRING) {
    luaL_tolstring(L, 1, nullptr);  // an error object that is not a string
  }
  return 1;
}

// --- canonical state ---------------------------------------------------------

rhp::Status write_value(lua_State* L, int index, rhp::BinaryWriter& w, const std::string& path,
                        std::set<const void*>& open, std::size_t depth) {
  index = lua_absindex(L, index);
  switch (lua_type(L, index)) {
    case LUA_TBOOLEAN:
      w.u8(lua_toboolean(L, index) ? kTrue : kFalse);
      return {};
    case LUA_TNUMBER:
      if (lua_isinteger(L, index)) {
        w.u8(kInteger);
        w.i64(lua_tointeger(L, index));
      } else {
        w.u8(kFloat);
        w.u64(std::bit_cast<std::uint64_t>(static_cast<double>(lua_tonumber(L, index))));
      }
      return {};
    case LUA_TSTRING: {
      std::size_t n = 0;
      const char* s = lua_tolstring(L, index, &n);
      if (n > kMaxStateString) return rhp::fail(path + ": a string longer than 1 MiB");
      w.u8(kString);
      w.varuint(n);
      w.bytes({reinterpret_cast<const std::uint8_t*>(s), n});
      return {};
    }
    case LUA_TTABLE: {
      if (depth >= kMaxStateDepth) return rhp::fail(path + ": nested deeper than 32 tables");
      const void* id = lua_topointer(L, index);
      if (!open.insert(id).second)
        return rhp::fail(path + ": the same table appears twice (shared or cyclic)");
      if (lua_getmetatable(L, index)) {
        lua_pop(L, 1);
        return rhp::fail(path + ": a table with a metatable (state must be plain data)");
      }
      std::vector<Key> keys;
      if (!sorted_keys(L, index, keys)) {
        std::string why = lua_tostring(L, -1);
        lua_pop(L, 1);
        return rhp::fail(path + ": " + why);
      }
      if (keys.size() > kMaxStateEntries) return rhp::fail(path + ": more than 65536 entries");
      w.u8(kTable);
      w.varuint(keys.size());
      for (const Key& k : keys) {
        push_key(L, k);
        const std::string child = path + "." + key_text(k);
        if (auto st = write_value(L, -1, w, path + "[key]", open, depth + 1); !st.ok()) {
          lua_pop(L, 1);
          return st;
        }
        lua_rawget(L, index);
        auto st = write_value(L, -1, w, child, open, depth + 1);
        lua_pop(L, 1);
        if (!st.ok()) return st;
      }
      return {};
    }
    default:
      return rhp::fail(path + ": a " + std::string(luaL_typename(L, index)) +
                       " cannot be saved (state must be plain data)");
  }
}

// Pushes one value; on an error pushes nothing and the reader is failed.
bool read_value(lua_State* L, rhp::BinaryReader& r, std::size_t depth) {
  const std::uint8_t tag = r.u8();
  if (!r.ok()) return false;
  switch (tag) {
    case kFalse:
    case kTrue:
      lua_pushboolean(L, tag == kTrue);
      return true;
    case kInteger: {
      const std::int64_t v = r.i64();
      if (!r.ok()) return false;
      lua_pushinteger(L, v);
      return true;
    }
    case kFloat: {
      const std::uint64_t bits = r.u64();
      if (!r.ok()) return false;
      lua_pushnumber(L, std::bit_cast<double>(bits));
      return true;
    }
    case kString: {
      const std::uint32_t n = r.count(kMaxStateString, "state string length");
      const auto bytes = r.bytes(n);
      if (!r.ok()) return false;
      lua_pushlstring(L, reinterpret_cast<const char*>(bytes.data()), bytes.size());
      return true;
    }
    case kTable: {
      if (depth >= kMaxStateDepth) {
        r.fail("state nested deeper than 32 tables");
        return false;
      }
      const std::uint32_t n = r.count(kMaxStateEntries, "state table entries");
      if (!r.ok()) return false;
      lua_createtable(L, 0, static_cast<int>(std::min<std::uint32_t>(n, 64)));
      for (std::uint32_t i = 0; i < n; ++i) {
        if (!read_value(L, r, depth + 1)) {
          lua_pop(L, 1);
          return false;
        }
        const int kt = lua_type(L, -1);
        if (kt == LUA_TTABLE ||
            (kt == LUA_TNUMBER && !lua_isinteger(L, -1) && lua_tonumber(L, -1) != lua_tonumber(L, -1))) {
          lua_pop(L, 2);
          r.fail("a state key that is a table or NaN");
          return false;
        }
        if (!read_value(L, r, depth + 1)) {
          lua_pop(L, 2);
          return false;
        }
        lua_rawset(L, -3);
      }
      return true;
    }
    default:
      r.fail("unknown state value tag " + std::to_string(tag));
      return false;
  }
}

}  // namespace

rhp::Expected<std::unique_ptr<Scenario>> Scenario::load(std::string_view source,
                                                        const std::string& chunk_name, ScenarioEngine& engine,
                                                        ScriptLimits limits) {
  std::unique_ptr<Scenario> s(new Scenario());
  s->chunk_name_ = chunk_name;
  s->engine_ = &engine;
  s->limits_ = limits;
  s->alloc_ = std::make_unique<Alloc>();
  s->alloc_->limit = limits.memory_bytes;
  s->alloc_->instruction_limit = limits.instructions_per_call;
  s->L_ = lua_newstate(lua_alloc, s->alloc_.get());
  if (s->L_ == nullptr) return rhp::fail(chunk_name + ": cannot create a Lua state");
  lua_State* L = s->L_;
  *static_cast<Alloc**>(lua_getextraspace(L)) = s->alloc_.get();
  lua_sethook(L, count_hook, LUA_MASKCOUNT, kHookStep);
  open_sandbox(L, engine);

  // Text chunks only: a precompiled (binary) chunk is refused by mode "t".
  const std::string at_name = "@" + chunk_name;
  lua_pushcfunction(L, message_handler);
  if (luaL_loadbufferx(L, source.data(), source.size(), at_name.c_str(), "t") != LUA_OK) {
    std::string message = lua_tostring(L, -1);
    return rhp::fail(message);
  }
  s->alloc_->instructions = 0;
  if (lua_pcall(L, 0, 1, -2) != LUA_OK) return rhp::fail(std::string(lua_tostring(L, -1)));
  if (!lua_istable(L, -1)) return rhp::fail(chunk_name + ": the script must return its scenario table");
  const int scenario = lua_gettop(L);

  // The declaration.
  auto string_field = [&](const char* key, std::string& out) -> rhp::Status {
    const int t = lua_getfield(L, scenario, key);
    if (t == LUA_TSTRING) out = lua_tostring(L, -1);
    lua_pop(L, 1);
    if (t != LUA_TSTRING && t != LUA_TNIL)
      return rhp::fail(chunk_name + ": scenario." + key + " must be a string");
    return {};
  };
  if (auto st = string_field("name", s->info_.name); !st.ok()) return st.error();
  if (s->info_.name.empty()) return rhp::fail(chunk_name + ": scenario.name is missing");
  if (auto st = string_field("transfer_rules", s->info_.transfer_rules); !st.ok()) return st.error();
  if (auto st = string_field("behavior", s->info_.behavior); !st.ok()) return st.error();
  std::string on_error = "end";
  if (auto st = string_field("on_error", on_error); !st.ok()) return st.error();
  if (on_error != "end" && on_error != "continue")
    return rhp::fail(chunk_name + ": scenario.on_error must be \"end\" or \"continue\"");
  s->info_.end_on_error = on_error == "end";
  for (auto [key, out] : {std::pair<const char*, int*>{"min_players", &s->info_.min_players},
                          std::pair<const char*, int*>{"max_players", &s->info_.max_players}}) {
    const int t = lua_getfield(L, scenario, key);
    if (t == LUA_TNUMBER && lua_isinteger(L, -1)) {
      const lua_Integer v = lua_tointeger(L, -1);
      if (v < 1 || v > rhp::symbol::kMaxParticipants)
        return rhp::fail(chunk_name + ": scenario." + key + " must be 1 .. " +
                         std::to_string(rhp::symbol::kMaxParticipants));
      *out = static_cast<int>(v);
    } else if (t != LUA_TNIL) {
      return rhp::fail(chunk_name + ": scenario." + key + " must be an integer");
    }
    lua_pop(L, 1);
  }
  if (s->info_.min_players > s->info_.max_players)
    return rhp::fail(chunk_name + ": scenario.min_players is above max_players");
  if (lua_getfield(L, scenario, "words") == LUA_TTABLE) {
    const lua_Integer n = luaL_len(L, -1);
    if (n > 4096) return rhp::fail(chunk_name + ": scenario.words has more than 4096 words");
    for (lua_Integer i = 1; i <= n; ++i) {
      if (lua_rawgeti(L, -1, i) != LUA_TSTRING)
        return rhp::fail(chunk_name + ": scenario.words[" + std::to_string(i) + "] must be a string");
      s->info_.words.emplace_back(lua_tostring(L, -1));
      lua_pop(L, 1);
    }
  } else if (!lua_isnil(L, -1)) {
    return rhp::fail(chunk_name + ": scenario.words must be a list of strings");
  }
  lua_pop(L, 1);

  lua_pushvalue(L, scenario);
  s->scenario_ref_ = luaL_ref(L, LUA_REGISTRYINDEX);
  // The game table handlers receive: game.state is the script's, game.words the declaration's.
  lua_createtable(L, 0, 2);
  lua_newtable(L);
  lua_setfield(L, -2, "state");
  s->game_ref_ = luaL_ref(L, LUA_REGISTRYINDEX);
  lua_settop(L, 0);
  return s;
}

Scenario::~Scenario() {
  if (L_ != nullptr) lua_close(L_);
}

rhp::Status Scenario::call(const char* handler, int nargs) {
  lua_State* L = L_;
  // Stack: args (nargs). Insert handler function, game table and message handler below them.
  lua_rawgeti(L, LUA_REGISTRYINDEX, scenario_ref_);
  const int type = lua_getfield(L, -1, handler);
  lua_remove(L, -2);
  if (type == LUA_TNIL) {
    lua_settop(L, 0);
    return {};
  }
  if (type != LUA_TFUNCTION) {
    lua_settop(L, 0);
    return rhp::fail(chunk_name_ + ": scenario." + handler + " must be a function");
  }
  lua_insert(L, 1);                              // fn, args
  lua_rawgeti(L, LUA_REGISTRYINDEX, game_ref_);  // fn, args, game
  lua_insert(L, 2);                              // fn, game, args
  lua_pushcfunction(L, message_handler);
  lua_insert(L, 1);  // msgh, fn, game, args
  alloc_->instructions = 0;
  const int rc = lua_pcall(L, nargs + 1, 0, 1);
  last_instructions_ = alloc_->instructions;
  std::string message = rc == LUA_OK ? "" : (lua_tostring(L, -1) ? lua_tostring(L, -1) : "error");
  lua_settop(L, 0);
  if (rc == LUA_ERRMEM)
    return rhp::fail(chunk_name_ + ": stopped: over the memory limit of " +
                     std::to_string(limits_.memory_bytes >> 20) + " MiB in " + handler);
  if (rc != LUA_OK) return rhp::fail(message + " (in " + handler + ")");
  return {};
}

rhp::Status Scenario::start() { return call("start", 0); }

void Scenario::push_symbol(int who, const rhp::symbol::Symbol& s) {
  lua_State* L = L_;
  lua_pushinteger(L, who);
  lua_createtable(L, 0, 4);
  const std::string_view label = rhp::symbol::label_name(s.label);
  lua_pushlstring(L, label.data(), label.size());
  lua_setfield(L, -2, "label");
  lua_pushstring(L, s.edge == rhp::symbol::Edge::start ? "start" : "release");
  lua_setfield(L, -2, "edge");
  using rhp::symbol::Label;
  using rhp::symbol::TargetForm;
  if ((s.label == Label::pointing || s.label == Label::head_turn) && s.form == TargetForm::participant) {
    lua_pushinteger(L, s.param[0]);
    lua_setfield(L, -2, "target");
  }
  if (s.label == Label::raise_hand || s.label == Label::hand_to_waist) {
    lua_pushstring(L, s.param[0] == 0 ? "left" : "right");
    lua_setfield(L, -2, "side");
  }
  if (s.label == Label::say) {
    const auto token = static_cast<std::size_t>(static_cast<std::uint16_t>(s.param[0]));
    lua_pushinteger(L, static_cast<lua_Integer>(token));
    lua_setfield(L, -2, "token");
    if (token < info_.words.size()) {
      lua_pushlstring(L, info_.words[token].data(), info_.words[token].size());
      lua_setfield(L, -2, "word");
    }
  }
}

rhp::Status Scenario::on_symbol(int who, const rhp::symbol::Symbol& symbol) {
  push_symbol(who, symbol);
  return call("on_symbol", 2);
}

rhp::Status Scenario::on_timer(std::string_view name) {
  lua_pushlstring(L_, name.data(), name.size());
  return call("on_timer", 1);
}

rhp::Status Scenario::on_tick(std::int32_t tick) {
  lua_pushinteger(L_, tick);
  return call("on_tick", 1);
}

rhp::Status Scenario::save_state(rhp::BinaryWriter& w) const {
  lua_State* L = L_;
  lua_rawgeti(L, LUA_REGISTRYINDEX, game_ref_);
  lua_getfield(L, -1, "state");
  std::set<const void*> open;
  std::vector<std::uint8_t> bytes;
  rhp::BinaryWriter local(bytes);
  auto st = lua_istable(L, -1) ? write_value(L, -1, local, "game.state", open, 0)
                               : rhp::Status(rhp::fail("game.state must be a table"));
  lua_settop(L, 0);
  if (!st.ok()) return rhp::fail(chunk_name_ + ": cannot save the scenario state: " + st.error().message);
  w.varuint(bytes.size());
  w.bytes(bytes);
  return {};
}

rhp::Status Scenario::load_state(rhp::BinaryReader& r) {
  lua_State* L = L_;
  const std::uint32_t n = r.count(64u << 20, "scenario state bytes");
  const auto bytes = r.bytes(n);
  if (!r.ok()) return r.finish();
  rhp::BinaryReader inner(bytes, "scenario state");
  if (!read_value(L, inner, 0)) {
    lua_settop(L, 0);
    return inner.finish();
  }
  if (!lua_istable(L, -1) || !inner.at_end()) {
    lua_settop(L, 0);
    return rhp::fail("scenario state: not one table");
  }
  lua_rawgeti(L, LUA_REGISTRYINDEX, game_ref_);
  lua_insert(L, -2);
  lua_setfield(L, -2, "state");
  lua_settop(L, 0);
  return {};
}

}  // namespace game::sim
