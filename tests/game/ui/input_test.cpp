#include "game/ui/input.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

namespace game::ui {
namespace {

using rhp::symbol::Side;
using rhp::symbol::Symbol;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

KeyEvent press(int k) { return {k, KeyAction::press}; }
KeyEvent release(int k) { return {k, KeyAction::release}; }
KeyEvent repeat(int k) { return {k, KeyAction::repeat}; }

InputMapper room_of(int n, rhp::symbol::ParticipantId local = 0, const InputBindings& b = {}) {
  rhp::Expected<InputMapper> m = InputMapper::create(b);
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().message);
  m->set_room(n, local);
  return std::move(m.value());
}

std::vector<Symbol> keys(InputMapper& m, std::initializer_list<KeyEvent> events) {
  std::vector<Symbol> out;
  for (const KeyEvent& e : events) m.on_key(e, out);
  return out;
}

// Four seats: 0 right, 1 up, 2 left, 3 down (on-screen degrees).
const std::vector<AimTarget> kCompass = {{0, 0.0f}, {1, 90.0f}, {2, 180.0f}, {3, 270.0f}};

GamepadState stick(float x, float y_up) {
  GamepadState g;
  g.axes[pad::kLeftX] = x;
  g.axes[pad::kLeftY] = -y_up;  // GLFW: +1 is down
  return g;
}
GamepadState with(GamepadState g, int button) {
  g.buttons[static_cast<std::size_t>(button)] = true;
  return g;
}

std::vector<Symbol> polls(InputMapper& m, std::initializer_list<GamepadState> states) {
  std::vector<Symbol> out;
  for (const GamepadState& s : states) m.on_gamepad(s, out);
  return out;
}

// --- keyboard -------------------------------------------------------------

TEST(InputMapperKeys, DigitsPointAtParticipantNMinusOneUntilKeyUp) {
  InputMapper m = room_of(9);
  for (int n = 1; n <= 9; ++n) {
    const int k = key::k1 + n - 1;
    const auto p = static_cast<rhp::symbol::ParticipantId>(n - 1);
    EXPECT_THAT(keys(m, {press(k), release(k)}),
                ElementsAre(Symbol::pointing_at(p), Symbol::pointing_at(p).released()))
        << "key " << n;
  }
  EXPECT_EQ(m.last_pointed(), 8);
  EXPECT_EQ(m.last_source(), InputSource::keyboard);
}

TEST(InputMapperKeys, DigitsPastTheRoomAreIgnored) {
  InputMapper m = room_of(3);
  EXPECT_THAT(keys(m, {press('4'), release('4'), press('9'), release('9')}), IsEmpty());
  EXPECT_EQ(m.last_pointed(), std::nullopt);
}

TEST(InputMapperKeys, ANewDigitMovesThePointAndTheOldKeyUpDoesNothing) {
  InputMapper m = room_of(4);
  EXPECT_THAT(keys(m, {press('1'), press('3'), release('1'), release('3')}),
              ElementsAre(Symbol::pointing_at(0), Symbol::pointing_at(0).released(), Symbol::pointing_at(2),
                          Symbol::pointing_at(2).released()));
}

TEST(InputMapperKeys, GestureKeysStartOnPressAndReleaseOnKeyUp) {
  InputMapper m = room_of(4);
  EXPECT_THAT(keys(m, {press('H'), release('H')}),
              ElementsAre(Symbol::hands_up(), Symbol::hands_up().released()));
  EXPECT_THAT(keys(m, {press('L'), release('L')}),
              ElementsAre(Symbol::raise_hand(Side::left), Symbol::raise_hand(Side::left).released()));
  EXPECT_THAT(keys(m, {press('R'), release('R')}),
              ElementsAre(Symbol::raise_hand(Side::right), Symbol::raise_hand(Side::right).released()));
}

TEST(InputMapperKeys, HeadTurnGoesToTheNextParticipantBeforeAnyPoint) {
  InputMapper m = room_of(4, 3);
  EXPECT_THAT(keys(m, {press('T'), release('T')}),
              ElementsAre(Symbol::head_turn_to(0), Symbol::head_turn_to(0).released()));  // after 3 comes 0
  InputMapper n = room_of(4, 1);
  EXPECT_THAT(keys(n, {press('T'), release('T')}),
              ElementsAre(Symbol::head_turn_to(2), Symbol::head_turn_to(2).released()));
}

TEST(InputMapperKeys, HeadTurnGoesToTheParticipantLastPointedAt) {
  InputMapper m = room_of(4);
  (void)keys(m, {press('3'), release('3')});
  EXPECT_THAT(keys(m, {press('T'), release('T')}),
              ElementsAre(Symbol::head_turn_to(2), Symbol::head_turn_to(2).released()));
}

TEST(InputMapperKeys, HeadTurnReleasesTheTargetItStartedWith) {
  InputMapper m = room_of(4);
  // T held, then a point at 1: the release still names the first target.
  EXPECT_THAT(
      keys(m, {press('T'), press('2'), release('T')}),
      ElementsAre(Symbol::head_turn_to(1), Symbol::pointing_at(1), Symbol::head_turn_to(1).released()));
  InputMapper n = room_of(4);
  EXPECT_THAT(keys(n, {press('T'), press('3'), release('T'), release('3')}),
              ElementsAre(Symbol::head_turn_to(1), Symbol::pointing_at(2), Symbol::head_turn_to(1).released(),
                          Symbol::pointing_at(2).released()));
}

TEST(InputMapperKeys, HeadTurnNeedsSomeoneElse) {
  InputMapper m = room_of(1);
  EXPECT_THAT(keys(m, {press('T'), release('T')}), IsEmpty());
}

TEST(InputMapperKeys, WordKeysSayTheirTokens) {
  InputMapper m = room_of(2);
  EXPECT_THAT(keys(m, {press('A'), release('A'), press('B'), release('B'), press('C'), release('C')}),
              ElementsAre(Symbol::say(0), Symbol::say(0).released(), Symbol::say(1),
                          Symbol::say(1).released(), Symbol::say(2), Symbol::say(2).released()));
}

TEST(InputMapperKeys, WordKeysAreConfigurable) {
  InputBindings b;
  b.words = {{'Q'}, {'W'}, {'E'}, {'Z'}};
  InputMapper m = room_of(2, 0, b);
  EXPECT_THAT(keys(m, {press('A'), release('A')}), IsEmpty());
  EXPECT_THAT(keys(m, {press('Z'), release('Z')}), ElementsAre(Symbol::say(3), Symbol::say(3).released()));
}

TEST(InputMapperKeys, HeldKeysNeverRepeat) {
  InputMapper m = room_of(4);
  EXPECT_THAT(keys(m, {press('H'), repeat('H'), repeat('H'), press('H'), release('H'), release('H')}),
              ElementsAre(Symbol::hands_up(), Symbol::hands_up().released()));
  EXPECT_THAT(keys(m, {press('2'), repeat('2'), press('2'), release('2')}),
              ElementsAre(Symbol::pointing_at(1), Symbol::pointing_at(1).released()));
}

TEST(InputMapperKeys, UnmappedAndOutOfRangeKeysAreIgnored) {
  InputMapper m = room_of(4);
  EXPECT_THAT(keys(m, {press('X'), release('X'), press(-1), press(100000), release(100000)}), IsEmpty());
  EXPECT_EQ(m.last_source(), InputSource::none);
}

TEST(InputMapperKeys, ReleaseAllReleasesEveryHeldKey) {
  InputMapper m = room_of(4);
  (void)keys(m, {press('H'), press('2'), press('A')});
  EXPECT_EQ(m.held_count(), 3);
  std::vector<Symbol> out;
  m.release_all(out);
  EXPECT_THAT(
      out, ::testing::UnorderedElementsAre(Symbol::hands_up().released(), Symbol::pointing_at(1).released(),
                                           Symbol::say(0).released()));
  EXPECT_EQ(m.held_count(), 0);
  EXPECT_THAT(keys(m, {release('H'), release('2'), release('A')}), IsEmpty());
}

// --- gamepad --------------------------------------------------------------

TEST(InputMapperPad, TheStickAimsAtTheNearestDirection) {
  InputMapper m = room_of(4);
  m.set_aim_targets(kCompass);
  struct Case {
    float x, y;
    int expected;
  };
  for (const Case c : {Case{1, 0, 0}, Case{0, 1, 1}, Case{-1, 0, 2}, Case{0, -1, 3}, Case{0.7f, 0.9f, 1},
                       Case{0.9f, 0.7f, 0}, Case{0.7f, -0.72f, 3}, Case{-0.6f, -0.5f, 2}}) {
    (void)polls(m, {stick(c.x, c.y)});
    EXPECT_EQ(m.aimed(), c.expected) << c.x << "," << c.y;
  }
  EXPECT_EQ(m.last_source(), InputSource::gamepad);
}

TEST(InputMapperPad, AnglesWrapAroundThreeSixty) {
  InputMapper m = room_of(2);
  m.set_aim_targets({{0, 350.0f}, {1, 60.0f}});
  (void)polls(m, {stick(1.0f, 0.1f)});  // about 6 degrees: 16 from 350, 54 from 60
  EXPECT_EQ(m.aimed(), 0);
}

TEST(InputMapperPad, TheDeadzoneKeepsTheAim) {
  InputBindings b;
  b.deadzone = 0.4f;
  InputMapper m = room_of(4, 0, b);
  m.set_aim_targets(kCompass);
  (void)polls(m, {stick(0.3f, 0.0f)});
  EXPECT_EQ(m.aimed(), std::nullopt);  // inside the deadzone: no aim
  EXPECT_EQ(m.last_source(), InputSource::none);
  (void)polls(m, {stick(0.0f, 0.5f)});
  EXPECT_EQ(m.aimed(), 1);
  (void)polls(m, {stick(-0.2f, -0.3f), stick(0, 0)});  // let go: the aim stays
  EXPECT_EQ(m.aimed(), 1);
}

TEST(InputMapperPad, APointsAtTheAimedParticipantWhileHeld) {
  InputMapper m = room_of(4);
  m.set_aim_targets(kCompass);
  EXPECT_THAT(polls(m, {stick(-1, 0), stick(0, 0), with(stick(0, 0), pad::kA), with(stick(0, 0), pad::kA),
                        stick(0, 0)}),
              ElementsAre(Symbol::pointing_at(2), Symbol::pointing_at(2).released()));
  EXPECT_EQ(m.last_pointed(), 2);
}

TEST(InputMapperPad, MovingTheStickWhileAIsHeldMovesThePoint) {
  InputMapper m = room_of(4);
  m.set_aim_targets(kCompass);
  EXPECT_THAT(polls(m, {with(stick(1, 0), pad::kA), with(stick(0, 1), pad::kA), with(stick(0, 0.9f), pad::kA),
                        stick(0, 0)}),
              ElementsAre(Symbol::pointing_at(0), Symbol::pointing_at(0).released(), Symbol::pointing_at(1),
                          Symbol::pointing_at(1).released()));
}

TEST(InputMapperPad, APressedBeforeAnyAimPointsOnceTheStickAims) {
  InputMapper m = room_of(4);
  m.set_aim_targets(kCompass);
  EXPECT_THAT(polls(m, {with(stick(0, 0), pad::kA), with(stick(0, -1), pad::kA), stick(0, 0)}),
              ElementsAre(Symbol::pointing_at(3), Symbol::pointing_at(3).released()));
}

TEST(InputMapperPad, FaceButtonsMakeTheirGestures) {
  InputMapper m = room_of(4);
  m.set_aim_targets(kCompass);
  const GamepadState idle = stick(0, 1);  // aims at 1
  EXPECT_THAT(polls(m, {idle, with(idle, pad::kY), idle}),
              ElementsAre(Symbol::hands_up(), Symbol::hands_up().released()));
  EXPECT_THAT(polls(m, {with(idle, pad::kX), idle}),
              ElementsAre(Symbol::raise_hand(Side::right), Symbol::raise_hand(Side::right).released()));
  EXPECT_THAT(polls(m, {with(idle, pad::kB), idle}),
              ElementsAre(Symbol::head_turn_to(1), Symbol::head_turn_to(1).released()));
}

TEST(InputMapperPad, XRaisesTheConfiguredHand) {
  InputBindings b;
  b.pad_raise_side = Side::left;
  InputMapper m = room_of(2, 0, b);
  EXPECT_THAT(polls(m, {with({}, pad::kX), {}}),
              ElementsAre(Symbol::raise_hand(Side::left), Symbol::raise_hand(Side::left).released()));
}

TEST(InputMapperPad, BWithoutAimTurnsTowardTheNextParticipant) {
  InputMapper m = room_of(3, 2);
  EXPECT_THAT(polls(m, {with({}, pad::kB), {}}),
              ElementsAre(Symbol::head_turn_to(0), Symbol::head_turn_to(0).released()));
}

TEST(InputMapperPad, ShouldersAndDpadSayWords) {
  InputMapper m = room_of(2);
  struct Case {
    int button;
    std::uint16_t token;
  };
  for (const Case c : {Case{pad::kLeftBumper, 0}, Case{pad::kDpadLeft, 0}, Case{pad::kDpadUp, 1},
                       Case{pad::kRightBumper, 2}, Case{pad::kDpadRight, 2}}) {
    EXPECT_THAT(polls(m, {with({}, c.button), {}}),
                ElementsAre(Symbol::say(c.token), Symbol::say(c.token).released()))
        << "button " << c.button;
  }
  EXPECT_THAT(polls(m, {with({}, pad::kDpadDown), with({}, pad::kStart), {}}), IsEmpty());
}

TEST(InputMapperPad, HeldButtonsNeverRepeat) {
  InputMapper m = room_of(4);
  m.set_aim_targets(kCompass);
  const GamepadState held = with(with(with(stick(1, 0), pad::kY), pad::kA), pad::kLeftBumper);
  EXPECT_THAT(polls(m, {held, held, held, held}),
              ElementsAre(Symbol::pointing_at(0), Symbol::hands_up(), Symbol::say(0)));
  EXPECT_EQ(m.held_count(), 3);
}

TEST(InputMapperPad, TwoButtonsOfOneWordStartItOnce) {
  InputMapper m = room_of(2);
  EXPECT_THAT(polls(m, {with({}, pad::kLeftBumper),
                        with(with({}, pad::kLeftBumper), pad::kDpadLeft),
                        with({}, pad::kDpadLeft),
                        {}}),
              ElementsAre(Symbol::say(0), Symbol::say(0).released()));
}

TEST(InputMapperPad, DisconnectReleasesHeldGestures) {
  InputMapper m = room_of(4);
  m.set_aim_targets(kCompass);
  (void)polls(m, {with(with(stick(0, 1), pad::kA), pad::kY)});
  std::vector<Symbol> out;
  m.on_gamepad_disconnected(out);
  EXPECT_THAT(
      out, ::testing::UnorderedElementsAre(Symbol::pointing_at(1).released(), Symbol::hands_up().released()));
  EXPECT_EQ(m.held_count(), 0);
  // A pad that comes back with Y held starts from nothing pressed: Y is a new press.
  EXPECT_THAT(polls(m, {with({}, pad::kY), {}}),
              ElementsAre(Symbol::hands_up(), Symbol::hands_up().released()));
}

TEST(InputMapperPad, ButtonsHeldAcrossReleaseAllWaitForANewPress) {
  InputMapper m = room_of(4);
  m.set_aim_targets(kCompass);
  const GamepadState held = with(with(stick(0, 1), pad::kA), pad::kY);
  (void)polls(m, {held});
  std::vector<Symbol> out;
  m.release_all(out);
  EXPECT_EQ(out.size(), 2u);
  EXPECT_THAT(polls(m, {held, held, stick(0, 0), with({}, pad::kY)}), ElementsAre(Symbol::hands_up()));
}

TEST(InputMapperPad, KeyboardAndPadHoldingOneGestureStartAndReleaseItOnce) {
  InputMapper m = room_of(4);
  std::vector<Symbol> out;
  m.on_key(press('H'), out);
  m.on_gamepad(with({}, pad::kY), out);
  m.on_key(release('H'), out);
  EXPECT_THAT(out, ElementsAre(Symbol::hands_up()));
  m.on_gamepad({}, out);
  EXPECT_THAT(out, ElementsAre(Symbol::hands_up(), Symbol::hands_up().released()));
}

TEST(InputMapperPad, AimTargetsThatGoAwayForgetTheAim) {
  InputMapper m = room_of(4);
  m.set_aim_targets(kCompass);
  (void)polls(m, {stick(-1, 0)});
  ASSERT_EQ(m.aimed(), 2);
  m.set_aim_targets({{0, 0.0f}, {1, 90.0f}});
  EXPECT_EQ(m.aimed(), std::nullopt);
  EXPECT_THAT(polls(m, {with({}, pad::kA), {}}), IsEmpty());
}

// --- bindings -------------------------------------------------------------

TEST(InputBindings, BadBindingsAreRefusedWithTheWord) {
  struct Case {
    std::vector<WordBinding> words;
    float deadzone;
    const char* message;
  };
  const Case cases[] = {
      {{{'A'}, {'H'}},
       0.3f,
       "ui: input binding for word 1 uses key 72, which is a gesture key (1-9 H L R T)"},
      {{{'A'}, {'B'}, {'A'}}, 0.3f, "ui: input binding for word 2 uses key 65, as word 0 does"},
      {{{'A', pad::kY}},
       0.3f,
       "ui: input binding for word 0 uses gamepad button 3, which is a gesture button"},
      {{{'A', pad::kDpadUp}, {'B', pad::kStart, pad::kDpadUp}},
       0.3f,
       "ui: input binding for word 1 uses gamepad button 11, as word 0 does"},
      {{{'A', 15}}, 0.3f, "ui: input binding for word 0 has gamepad button 15, outside 0..14"},
      {{{400}}, 0.3f, "ui: input binding for word 0 has key code 400, not a GLFW key"},
      {{{'A'}}, 1.5f, "ui: input deadzone 1.5"},
      {std::vector<WordBinding>(17), 0.3f, "ui: input bindings name 17 words; at most 16 fit"},
  };
  for (const Case& c : cases) {
    InputBindings b;
    b.words = c.words;
    b.deadzone = c.deadzone;
    rhp::Expected<InputMapper> m = InputMapper::create(b);
    ASSERT_FALSE(m.ok()) << c.message;
    EXPECT_THAT(m.error().message, HasSubstr(c.message));
  }
}

TEST(InputBindings, WordsWithoutKeysOrButtonsAreFine) {
  InputBindings b;
  b.words = {{key::kNone, pad::kNone}, {'Q', pad::kNone}};
  EXPECT_TRUE(InputMapper::create(b).ok());
}

}  // namespace
}  // namespace game::ui
