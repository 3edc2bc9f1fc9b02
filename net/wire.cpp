#include "net/wire.h"

#include <algorithm>
#include <cstdio>

#include "rhp/core/assert.h"

namespace rhp::net {

namespace {

enum class Type : std::uint8_t {
  refuse = 1,  // first and fixed: readable by every version
  hello,
  welcome,
  ready,
  input,
  turn_bundle,
  checksum_report,
  snapshot,
  end,
  ping,
  pong,
  voice,
};

void put_command(BinaryWriter& w, const CommandBytes& c) {
  w.u8(c.size);
  w.bytes(c.span());
}
CommandBytes get_command(BinaryReader& r) {
  const std::uint32_t n = r.count(kMaxCommandBytes, "command bytes");
  const auto b = r.bytes(n);
  CommandBytes c;
  if (b.size() == n) c = CommandBytes::of(b);
  return c;
}
void put_seat(BinaryWriter& w, std::uint8_t seat) {
  RHP_ASSERT(seat < kMaxSeats, "wire: seat out of range");
  w.u8(seat);
}
std::uint8_t get_seat(BinaryReader& r) {
  const std::uint8_t s = r.u8();
  if (s >= kMaxSeats) r.fail("seat " + std::to_string(s) + " is not below " + std::to_string(kMaxSeats));
  return s;
}

void put_voice(BinaryWriter& w, std::uint8_t seat, std::span<const std::uint8_t> frame) {
  RHP_ASSERT(!frame.empty() && frame.size() <= kMaxVoiceBytes,
             "wire: voice frame empty or over kMaxVoiceBytes");
  w.u8(static_cast<std::uint8_t>(Type::voice));
  put_seat(w, seat);
  w.varuint(frame.size());
  w.bytes(frame);
}

struct Encoder {
  BinaryWriter& w;
  void operator()(const Refuse& m) {
    w.u8(static_cast<std::uint8_t>(Type::refuse));
    write_text(w, m.reason);
  }
  void operator()(const Hello& m) {
    w.u8(static_cast<std::uint8_t>(Type::hello));
    write_text(w, m.build);
    RHP_ASSERT(m.seats.size() <= kMaxSeats, "wire: hello asks for too many seats");
    w.varuint(m.seats.size());
    for (const std::int8_t s : m.seats) w.i8(s);
    write_text(w, m.name);
  }
  void operator()(const Welcome& m) {
    w.u8(static_cast<std::uint8_t>(Type::welcome));
    RHP_ASSERT(m.seats.size() <= kMaxSeats, "wire: welcome grants too many seats");
    w.varuint(m.seats.size());
    for (const std::uint8_t s : m.seats) put_seat(w, s);
    write_setup(w, m.setup);
    write_fingerprint(w, m.host);
  }
  void operator()(const Ready& m) {
    w.u8(static_cast<std::uint8_t>(Type::ready));
    write_fingerprint(w, m.site);
  }
  void operator()(const Input& m) {
    w.u8(static_cast<std::uint8_t>(Type::input));
    w.u32(m.sequence);
    w.i32(m.made_tick);
    RHP_ASSERT(m.commands.size() <= kMaxInputCommands, "wire: input over kMaxInputCommands");
    w.varuint(m.commands.size());
    for (const auto& c : m.commands) {
      put_seat(w, c.seat);
      put_command(w, c.bytes);
    }
  }
  void operator()(const TurnBundle& m) {
    w.u8(static_cast<std::uint8_t>(Type::turn_bundle));
    RHP_ASSERT(
        m.first_tick >= 1 && m.last_tick >= m.first_tick && m.last_tick - m.first_tick < kMaxBundleTicks,
        "wire: bundle tick range");
    RHP_ASSERT(m.commands.size() <= kMaxBundleEntries, "wire: bundle over kMaxBundleEntries");
    w.i32(m.first_tick);
    w.varuint(static_cast<std::uint32_t>(m.last_tick - m.first_tick));
    w.u8(m.input_delay);
    w.varuint(m.commands.size());
    std::int32_t at = m.first_tick;
    for (const auto& c : m.commands) {
      RHP_ASSERT(c.tick >= at && c.tick <= m.last_tick, "wire: bundle commands out of tick order");
      w.varuint(static_cast<std::uint32_t>(c.tick - at));  // ticks since the previous command
      at = c.tick;
      put_seat(w, c.seat);
      put_command(w, c.bytes);
    }
  }
  void operator()(const ChecksumReport& m) {
    w.u8(static_cast<std::uint8_t>(Type::checksum_report));
    w.i32(m.tick);
    w.u64(m.checksum);
    w.boolean(m.final);
  }
  void operator()(const Snapshot& m) {
    w.u8(static_cast<std::uint8_t>(Type::snapshot));
    RHP_ASSERT(m.state.size() <= kMaxStateBytes, "wire: snapshot over kMaxStateBytes");
    w.u8(static_cast<std::uint8_t>(m.reason));
    w.i32(m.desync_tick);
    w.i32(m.tick);
    w.varuint(m.state.size());
    w.bytes(m.state);
  }
  void operator()(const End& m) {
    w.u8(static_cast<std::uint8_t>(Type::end));
    w.i32(m.last_tick);
  }
  void operator()(const Ping& m) {
    w.u8(static_cast<std::uint8_t>(Type::ping));
    w.i64(m.site_time_us);
    w.u16(m.rtt_ms);
    w.u16(m.jitter_ms);
  }
  void operator()(const Pong& m) {
    w.u8(static_cast<std::uint8_t>(Type::pong));
    w.i64(m.site_time_us);
    w.i64(m.host_time_us);
  }
  void operator()(const Voice& m) { put_voice(w, m.seat, m.frame); }
};

Expected<Message> decode_body(Type type, BinaryReader& r) {
  switch (type) {
    case Type::refuse: {
      Refuse m;
      m.reason = read_text(r, "reason");
      return Message{std::move(m)};
    }
    case Type::hello: {
      Hello m;
      m.build = read_text(r, "build");
      const std::uint32_t n = r.count(kMaxSeats, "seats");
      for (std::uint32_t i = 0; i < n && r.ok(); ++i) {
        const std::int8_t s = r.i8();
        if (s < -1 || s >= static_cast<int>(kMaxSeats)) r.fail("asked for seat " + std::to_string(s));
        m.seats.push_back(s);
      }
      m.name = read_text(r, "name");
      return Message{std::move(m)};
    }
    case Type::welcome: {
      Welcome m;
      const std::uint32_t n = r.count(kMaxSeats, "seats");
      for (std::uint32_t i = 0; i < n && r.ok(); ++i) m.seats.push_back(get_seat(r));
      m.setup = read_setup(r);
      m.host = read_fingerprint(r);
      return Message{std::move(m)};
    }
    case Type::ready:
      return Message{Ready{read_fingerprint(r)}};
    case Type::input: {
      Input m;
      m.sequence = r.u32();
      m.made_tick = r.i32();
      const std::uint32_t n = r.count(kMaxInputCommands, "input commands");
      for (std::uint32_t i = 0; i < n && r.ok(); ++i) {
        Input::Entry e;
        e.seat = get_seat(r);
        e.bytes = get_command(r);
        m.commands.push_back(e);
      }
      return Message{std::move(m)};
    }
    case Type::turn_bundle: {
      TurnBundle m;
      m.first_tick = r.i32();
      const std::uint32_t span = r.count(kMaxBundleTicks - 1, "bundle tick span");
      if (r.ok() && m.first_tick < 1) r.fail("bundle starts at tick " + std::to_string(m.first_tick));
      if (r.ok() && m.first_tick > INT32_MAX - kMaxBundleTicks) r.fail("bundle tick out of range");
      // Only once first_tick is known to be in range: INT32_MAX + span would overflow.
      if (!r.ok()) return Message{std::move(m)};
      m.last_tick = m.first_tick + static_cast<std::int32_t>(span);
      m.input_delay = r.u8();
      const std::uint32_t n = r.count(kMaxBundleEntries, "bundle commands");
      std::int32_t at = m.first_tick;
      for (std::uint32_t i = 0; i < n && r.ok(); ++i) {
        const std::uint64_t step = r.varuint();
        if (step > static_cast<std::uint64_t>(m.last_tick - at)) {
          r.fail("bundle command after the bundle's last tick");
          break;
        }
        at += static_cast<std::int32_t>(step);
        TurnCommand c;
        c.tick = at;
        c.seat = get_seat(r);
        c.bytes = get_command(r);
        m.commands.push_back(c);
      }
      return Message{std::move(m)};
    }
    case Type::checksum_report: {
      ChecksumReport m;
      m.tick = r.i32();
      m.checksum = r.u64();
      m.final = r.boolean();
      return Message{m};
    }
    case Type::snapshot: {
      Snapshot m;
      const std::uint8_t reason = r.u8();
      if (reason > 1) r.fail("unknown snapshot reason " + std::to_string(reason));
      m.reason = static_cast<Snapshot::Reason>(reason);
      m.desync_tick = r.i32();
      m.tick = r.i32();
      if (r.ok() && m.tick < 0) r.fail("snapshot of tick " + std::to_string(m.tick));
      const std::uint32_t n = r.count(kMaxStateBytes, "state bytes");
      const auto b = r.bytes(n);
      m.state.assign(b.begin(), b.end());
      return Message{std::move(m)};
    }
    case Type::end: {
      End m;
      m.last_tick = r.i32();
      return Message{m};
    }
    case Type::ping: {
      Ping m;
      m.site_time_us = r.i64();
      m.rtt_ms = r.u16();
      m.jitter_ms = r.u16();
      return Message{m};
    }
    case Type::pong: {
      Pong m;
      m.site_time_us = r.i64();
      m.host_time_us = r.i64();
      return Message{m};
    }
    case Type::voice: {
      Voice m;
      m.seat = get_seat(r);
      const std::uint32_t n = r.count(kMaxVoiceBytes, "voice bytes");
      if (r.ok() && n == 0) r.fail("empty voice frame");
      const auto b = r.bytes(n);
      m.frame.assign(b.begin(), b.end());
      return Message{std::move(m)};
    }
  }
  return fail("net message: unknown type " + std::to_string(static_cast<int>(type)));
}

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

void write_text(BinaryWriter& w, const std::string& s) {
  RHP_ASSERT(s.size() <= kMaxTextBytes, "wire: text over kMaxTextBytes");
  w.varuint(s.size());
  w.bytes({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
}

std::string read_text(BinaryReader& r, std::string_view field) {
  const std::uint32_t n = r.count(kMaxTextBytes, field);
  const auto b = r.bytes(n);
  return {reinterpret_cast<const char*>(b.data()), b.size()};
}

void write_setup(BinaryWriter& w, const GameSetup& s) {
  RHP_ASSERT(s.players <= kMaxSeats && s.packs.size() <= kMaxSeats, "wire: setup over kMaxSeats");
  write_text(w, s.scenario);
  w.u8(s.players);
  w.u64(s.seed);
  w.i32(s.end_tick);
  w.varuint(s.packs.size());
  for (const auto& pack : s.packs) write_text(w, pack);
}

GameSetup read_setup(BinaryReader& r) {
  GameSetup s;
  s.scenario = read_text(r, "scenario");
  s.players = r.u8();
  if (r.ok() && s.players > kMaxSeats) r.fail("players over " + std::to_string(kMaxSeats));
  s.seed = r.u64();
  s.end_tick = r.i32();
  const std::uint32_t packs = r.count(kMaxSeats, "packs");
  for (std::uint32_t i = 0; i < packs && r.ok(); ++i) s.packs.push_back(read_text(r, "pack"));
  return s;
}

void write_fingerprint(BinaryWriter& w, const Fingerprint& f) {
  write_text(w, f.build);
  w.u64(f.scenario);
  w.u64(f.behavior);
  w.u64(f.rules);
}

Fingerprint read_fingerprint(BinaryReader& r) {
  Fingerprint f;
  f.build = read_text(r, "build");
  f.scenario = r.u64();
  f.behavior = r.u64();
  f.rules = r.u64();
  return f;
}

CommandBytes CommandBytes::of(std::span<const std::uint8_t> bytes) {
  RHP_ASSERT(bytes.size() <= kMaxCommandBytes, "CommandBytes: over kMaxCommandBytes");
  CommandBytes c;
  c.size = static_cast<std::uint8_t>(bytes.size());
  std::copy(bytes.begin(), bytes.end(), c.data.begin());
  return c;
}

std::string fingerprint_difference(const Fingerprint& host, const Fingerprint& here) {
  std::string d;
  auto add = [&d](const std::string& what) { d += (d.empty() ? "" : "; ") + what; };
  if (host.build != here.build) add("engine build: host " + host.build + ", here " + here.build);
  if (host.scenario != here.scenario)
    add("scenario script: host " + hex(host.scenario) + ", here " + hex(here.scenario));
  if (host.behavior != here.behavior)
    add("behavior model: host " + hex(host.behavior) + ", here " + hex(here.behavior));
  if (host.rules != here.rules) add("transfer rules: host " + hex(host.rules) + ", here " + hex(here.rules));
  return d;
}

void encode(const Message& m, std::vector<std::uint8_t>& out) {
  BinaryWriter w(out);
  w.u8(kWireVersion);
  std::visit(Encoder{w}, m);
}

void encode_voice(std::uint8_t seat, std::span<const std::uint8_t> frame, std::vector<std::uint8_t>& out) {
  BinaryWriter w(out);
  w.u8(kWireVersion);
  put_voice(w, seat, frame);
}

Expected<Message> decode(std::span<const std::uint8_t> bytes) {
  BinaryReader r(bytes, "net message");
  const std::uint8_t version = r.u8();
  const auto type = static_cast<Type>(r.u8());
  if (!r.ok()) return fail(r.error_message());
  // A refusal is readable whatever the version, so an old site learns why.
  if (version != kWireVersion && type != Type::refuse)
    return fail("net message: wire version " + std::to_string(version) + ", this build speaks " +
                std::to_string(kWireVersion));
  auto m = decode_body(type, r);
  if (!m.ok()) return m;
  if (auto st = r.finish(); !st.ok()) return st.error();
  return m;
}

const char* message_name(const Message& m) {
  static constexpr const char* kNames[] = {
      "hello",           "welcome",  "ready", "refuse", "input", "turn bundle",
      "checksum report", "snapshot", "end",   "ping",   "pong",  "voice"};
  return kNames[m.index()];
}

}  // namespace rhp::net
