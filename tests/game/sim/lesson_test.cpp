// The role-play lessons (scripts/lessons/, paper 5.2): casting by raised
// hands, lines with their gestures, feedback and retries, whole lessons with
// bots, determinism and the synctest, and lessons refused at load.
#include <gtest/gtest.h>

#include <map>

#include "game/bots/bot.h"
#include "sim_test_support.h"

namespace game::sim {
namespace {

using rhp::symbol::Symbol;

constexpr int kTeacher = 0, kBlue = 1, kGreen = 2, kWhite = 3;

// The chunk the host builds for `lesson:<name>`: the lesson file, a newline,
// the engine; named after the lesson file (scripts/README.md, "Lessons").
std::string lesson_chunk(const std::string& lesson_text) {
  return lesson_text + "\n" + test::read_text(std::string(RHP_SOURCE_DIR) + "/scripts/lessons/engine.lua");
}

SimSetup classroom(std::string source, std::string chunk_name, std::uint64_t seed = 7) {
  SimSetup s = test::setup_for(std::move(source), std::move(chunk_name), 0, seed);
  s.participants = {{"Teacher", "teacher", 0, "human"},
                    {"Mr. Blue", "student", 1, "human"},
                    {"Mr. Green", "student", 2, "human"},
                    {"Mr. White", "student", 3, "human"}};
  return s;
}

SimSetup lesson_setup(const std::string& name, std::uint64_t seed = 7) {
  const std::string path = "scripts/lessons/" + name + ".lua";
  return classroom(lesson_chunk(test::read_text(std::string(RHP_SOURCE_DIR) + "/" + path)), path, seed);
}

std::unique_ptr<Sim> lesson(const std::string& name, std::uint64_t seed = 7) {
  return test::make_sim(lesson_setup(name, seed));
}

void act(Sim& sim, std::vector<Command> commands = {}) { sim.advance(sim.tick() + 1, commands); }
Command say(int who, std::uint16_t token) { return {static_cast<std::uint8_t>(who), Symbol::say(token)}; }
Command point(int who, int target) {
  return {static_cast<std::uint8_t>(who), Symbol::pointing_at(static_cast<std::uint8_t>(target))};
}
Command turn(int who, int target) {
  return {static_cast<std::uint8_t>(who), Symbol::head_turn_to(static_cast<std::uint8_t>(target))};
}
Command hands_up(int who) { return {static_cast<std::uint8_t>(who), Symbol::hands_up()}; }
Command raise(int who, rhp::symbol::Side side = rhp::symbol::Side::right) {
  return {static_cast<std::uint8_t>(who), Symbol::raise_hand(side)};
}

bool has(const std::vector<std::string>& texts, const std::string& want) {
  for (const auto& t : texts)
    if (t == want) return true;
  return false;
}

// Casts A, B, C (in that order) to the given students: each raises a hand, the teacher points.
void cast(Sim& sim, int a, int b, int c) {
  for (int id : {a, b, c}) {
    act(sim, {raise(id)});
    act(sim, {point(kTeacher, id)});
  }
}

TEST(Lesson, CastingTakesOnlyStudentsWhoRaisedAHand) {
  auto sim = lesson("introductions");
  ASSERT_TRUE(sim);
  EXPECT_NE(sim->screen_text().find("Who wants to play the role of A?"), std::string::npos)
      << sim->screen_text();
  for (int s : {kBlue, kGreen, kWhite}) EXPECT_EQ(sim->prompt_of(s), "raise_hand");
  EXPECT_EQ(sim->prompt_of(kTeacher), "") << "nobody to point at yet";

  act(*sim, {raise(kGreen)});
  EXPECT_EQ(sim->prompt_of(kTeacher), "point:2");
  act(*sim, {point(kTeacher, kBlue)});
  EXPECT_TRUE(has(test::texts(*sim, SimEvent::Kind::feedback),
                  "Mr. Blue did not raise a hand: point at a student who raised a hand for role A."))
      << test::all_events(*sim);
  EXPECT_TRUE(test::texts(*sim, SimEvent::Kind::bubble).empty()) << "no casting";
  EXPECT_NE(sim->screen_text().find("role of A?"), std::string::npos);

  act(*sim, {point(kTeacher, kTeacher)});
  EXPECT_TRUE(has(test::texts(*sim, SimEvent::Kind::feedback),
                  "pointed at yourself: point at a student who raised a hand for role A."));

  act(*sim, {point(kTeacher, kGreen)});
  EXPECT_TRUE(has(test::texts(*sim, SimEvent::Kind::bubble), "O.K. Please play the role of A, Mr. Green."))
      << test::all_events(*sim);
  EXPECT_NE(sim->screen_text().find("Who wants to play the role of B?"), std::string::npos);
  EXPECT_EQ(sim->prompt_of(kGreen), "") << "a student already cast gets no second role";
  EXPECT_EQ(sim->prompt_of(kBlue), "raise_hand");

  act(*sim, {raise(kGreen)});
  EXPECT_TRUE(has(test::texts(*sim, SimEvent::Kind::feedback), "Mr. Green, you already play A."));
  EXPECT_EQ(sim->prompt_of(kTeacher), "") << "Green's hand does not count for B";

  act(*sim, {raise(kWhite)});
  act(*sim, {point(kTeacher, kWhite)});
  act(*sim, {raise(kBlue)});
  act(*sim, {point(kTeacher, kGreen)});
  EXPECT_TRUE(has(test::texts(*sim, SimEvent::Kind::feedback),
                  "Mr. Green already plays A: point at a student who raised a hand for role C."));
  act(*sim, {point(kTeacher, kBlue)});
  // All cast: the story is on the screen with the students' names.
  EXPECT_NE(sim->screen_text().find("1. A (Mr. Green): This is Mr. White. [points at Mr. White]"),
            std::string::npos)
      << sim->screen_text();
  EXPECT_NE(sim->screen_text().find("5. C (Mr. Blue): Nice to meet you! [puts both hands up]"),
            std::string::npos)
      << sim->screen_text();
  EXPECT_EQ(sim->prompt_of(kGreen), "say:This_is_{B}. point:3");
}

TEST(Lesson, WordsAreTheDistinctCues) {
  auto sim = lesson("introductions");
  ASSERT_TRUE(sim);
  const std::vector<std::string> want = {"This is {B}.", "He is my friend.", "This is {C}.",
                                         "Nice to meet you!"};
  EXPECT_EQ(sim->scenario_info().words, want);
  EXPECT_EQ(sim->scenario_info().name, "lesson:introductions");
  EXPECT_EQ(sim->scenario_info().min_players, 4);
  EXPECT_EQ(sim->scenario_info().transfer_rules, "seated") << "the students sit at their desks";
}

TEST(Lesson, AWrongPointingGetsFeedbackAndARetry) {
  auto sim = lesson("introductions");
  cast(*sim, kBlue, kGreen, kWhite);
  ASSERT_EQ(sim->prompt_of(kBlue), "say:This_is_{B}. point:2");
  const auto serial = sim->prompt_serial(kBlue);
  act(*sim, {say(kBlue, 0), point(kBlue, kWhite)});
  EXPECT_TRUE(has(test::texts(*sim, SimEvent::Kind::feedback),
                  "Mr. Blue did pointing toward Mr. White instead of Mr. Green. Try again (2 of 3)."))
      << test::all_events(*sim);
  EXPECT_EQ(sim->score(kBlue), -1);
  EXPECT_GT(sim->prompt_serial(kBlue), serial) << "asked again";
  EXPECT_EQ(sim->prompt_of(kBlue), "say:This_is_{B}. point:2");

  act(*sim, {point(kBlue, kGreen)});
  EXPECT_TRUE(test::texts(*sim, SimEvent::Kind::bubble).empty()) << "the retry needs the words too";
  act(*sim, {say(kBlue, 0)});
  EXPECT_TRUE(has(test::texts(*sim, SimEvent::Kind::bubble), "This is Mr. Green.")) << test::all_events(*sim);
  EXPECT_EQ(sim->score(kBlue), 0);
  EXPECT_EQ(sim->prompt_of(kBlue), "say:He_is_my_friend.");
}

TEST(Lesson, AWrongSpeakerGetsFeedbackAndTheTurnStays) {
  auto sim = lesson("introductions");
  cast(*sim, kBlue, kGreen, kWhite);
  const auto serial = sim->prompt_serial(kBlue);
  act(*sim, {say(kGreen, 0)});
  EXPECT_TRUE(has(test::texts(*sim, SimEvent::Kind::feedback),
                  "It is Mr. Blue's line (role A), not yours, Mr. Green."))
      << test::all_events(*sim);
  EXPECT_EQ(sim->score(kGreen), -1);
  EXPECT_EQ(sim->score(kBlue), 0);
  EXPECT_EQ(sim->prompt_serial(kBlue), serial);
  act(*sim, {say(kBlue, 0), point(kBlue, kGreen)});
  EXPECT_EQ(sim->score(kBlue), 1);
}

TEST(Lesson, EveryKindOfMistakeOnALineIsNamed) {
  struct Case {
    const char* lesson;
    std::vector<Command> moves;
    int who;
    const char* feedback;
  };
  // Cast A = Blue, B = Green, C = White; the first line of each lesson.
  const Case cases[] = {
      {"introductions",
       {say(kBlue, 1)},
       kBlue,
       "Mr. Blue said \"He is my friend.\" instead of \"This is Mr. Green.\". Try again (2 of 3)."},
      {"introductions",
       {hands_up(kBlue)},
       kBlue,
       "Mr. Blue did hands_up instead of: points at Mr. Green. Try again (2 of 3)."},
      {"introductions",
       {point(kBlue, kBlue)},
       kBlue,
       "Mr. Blue did pointing toward yourself instead of Mr. Green. Try again (2 of 3)."},
      {"directions",
       {turn(kBlue, kWhite)},
       kBlue,
       "Mr. Blue did head_turn toward Mr. White instead of Mr. Green. Try again (2 of 3)."},
      {"directions",
       {point(kBlue, kGreen)},
       kBlue,
       "Mr. Blue did pointing instead of: turns to Mr. Green. Try again (2 of 3)."},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.feedback);
    auto sim = lesson(c.lesson);
    cast(*sim, kBlue, kGreen, kWhite);
    act(*sim, c.moves);
    EXPECT_TRUE(has(test::texts(*sim, SimEvent::Kind::feedback), c.feedback)) << test::all_events(*sim);
    EXPECT_EQ(sim->score(c.who), -1);
  }
}

TEST(Lesson, TheLeftHandIsNotTheRight) {
  auto sim = lesson("directions");
  cast(*sim, kBlue, kGreen, kWhite);
  act(*sim, {say(kBlue, 0), turn(kBlue, kGreen)});
  act(*sim, {say(kBlue, 1)});
  act(*sim, {say(kGreen, 2), point(kGreen, kWhite)});
  ASSERT_EQ(sim->prompt_of(kWhite), "say:Go_straight_and_turn_left. raise_hand:left");
  act(*sim, {say(kWhite, 3), raise(kWhite, rhp::symbol::Side::right)});
  EXPECT_TRUE(has(test::texts(*sim, SimEvent::Kind::feedback),
                  "Mr. White raised the right hand instead of the left. Try again (2 of 3)."))
      << test::all_events(*sim);
  act(*sim, {say(kWhite, 3), raise(kWhite, rhp::symbol::Side::left)});
  EXPECT_TRUE(has(test::texts(*sim, SimEvent::Kind::bubble), "Go straight and turn left."));
}

TEST(Lesson, AfterThreeMissesTheTeacherGivesTheAnswerAndTheLessonMovesOn) {
  auto sim = lesson("introductions");
  cast(*sim, kBlue, kGreen, kWhite);
  for (int i = 0; i < 179; ++i) act(*sim);
  EXPECT_TRUE(test::texts(*sim, SimEvent::Kind::feedback).empty());
  act(*sim);
  EXPECT_TRUE(has(test::texts(*sim, SimEvent::Kind::feedback), "Mr. Blue was too slow. Try again (2 of 3)."))
      << test::all_events(*sim);
  act(*sim, {say(kBlue, 2)});
  for (int i = 0; i < 180; ++i) act(*sim);
  EXPECT_TRUE(has(test::texts(*sim, SimEvent::Kind::feedback),
                  "Mr. Blue was too slow. Teacher: The line is \"This is Mr. Green.\" and Mr. Blue points at "
                  "Mr. Green."))
      << test::all_events(*sim);
  EXPECT_TRUE(has(test::texts(*sim, SimEvent::Kind::bubble),
                  "The line is \"This is Mr. Green.\" and Mr. Blue points at Mr. Green."));
  EXPECT_EQ(sim->score(kBlue), -3);
  EXPECT_EQ(sim->prompt_of(kBlue), "say:He_is_my_friend.");
  EXPECT_FALSE(sim->finished());
}

struct LessonRun {
  std::unique_ptr<Sim> sim;
  std::vector<std::uint64_t> sums;
  std::vector<std::string> student_bubbles;
  int feedbacks = 0;
};

// A whole lesson with a bot in every seat; with `synctest`, every tick is
// also saved, advanced, loaded and advanced again, and both must agree.
LessonRun play_with_bots(const std::string& name, std::uint64_t seed, int error_per_mille,
                         bool synctest = false) {
  LessonRun run;
  run.sim = lesson(name, seed);
  Sim& sim = *run.sim;
  std::vector<bots::Bot> bots;
  for (int i = 0; i < 4; ++i)
    bots.emplace_back(i, bots::BotConfig{.error_per_mille = error_per_mille, .seed = seed});
  std::vector<Command> commands;
  std::vector<std::uint8_t> before;
  while (!sim.finished() && sim.tick() < 30 * 600) {
    for (auto& b : bots) b.observe(sim);
    commands.clear();
    for (auto& b : bots) b.commands_for(sim.tick() + 1, commands);
    const std::int32_t next = sim.tick() + 1;
    if (synctest) {
      EXPECT_TRUE(sim.save(before).ok());
      sim.advance(next, commands);
      const std::uint64_t first = sim.checksum();
      const std::string first_events = test::all_events(sim);
      EXPECT_TRUE(sim.load(before).ok());
      sim.advance(next, commands);
      EXPECT_EQ(sim.checksum(), first) << name << " seed " << seed << " tick " << next;
      EXPECT_EQ(test::all_events(sim), first_events) << name << " seed " << seed << " tick " << next;
      if (sim.checksum() != first) break;
    } else {
      sim.advance(next, commands);
    }
    run.sums.push_back(sim.checksum());
    for (const auto& e : sim.events()) {
      if (e.kind == SimEvent::Kind::bubble && e.who != kTeacher) run.student_bubbles.push_back(e.text);
      if (e.kind == SimEvent::Kind::feedback) ++run.feedbacks;
    }
  }
  return run;
}

TEST(Lesson, PerfectBotsPlayEveryLineOfEachLesson) {
  struct Case {
    const char* name;
    std::map<std::string, int> scores;  // by role: who plays it depends on whose hand went up first
  };
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    for (const Case& c : {Case{"introductions", {{"A", 3}, {"B", 1}, {"C", 1}}},
                          Case{"directions", {{"A", 3}, {"B", 1}, {"C", 2}}}}) {
      SCOPED_TRACE(std::string(c.name) + " seed " + std::to_string(seed));
      LessonRun run = play_with_bots(c.name, seed, 0);
      ASSERT_TRUE(run.sim->finished());
      const std::string& result = run.sim->result();
      EXPECT_EQ(result.rfind("Lesson " + std::string(c.name) + " finished. ", 0), 0u) << result;
      EXPECT_EQ(run.feedbacks, 0) << result;
      int total = 0;
      for (const auto& [role, score] : c.scores) {
        EXPECT_NE(result.find("(" + role + "): " + std::to_string(score)), std::string::npos) << result;
        total += score;
      }
      std::int64_t sum = 0;
      for (int s : {kBlue, kGreen, kWhite}) sum += run.sim->score(s);
      EXPECT_EQ(sum, total);
      EXPECT_EQ(run.student_bubbles.size(), std::string(c.name) == "introductions" ? 5u : 6u);
    }
  }
}

TEST(Lesson, PerfectBotsSpeakTheLinesWithTheNamesOfWhoPlaysTheRoles) {
  LessonRun run = play_with_bots("introductions", 5, 0);
  ASSERT_EQ(run.student_bubbles.size(), 5u);
  EXPECT_EQ(run.student_bubbles[1], "He is my friend.");
  EXPECT_EQ(run.student_bubbles[0].rfind("This is Mr. ", 0), 0u) << run.student_bubbles[0];
  EXPECT_NE(run.student_bubbles[0], run.student_bubbles[2]) << "B and C are different students";
  EXPECT_EQ(run.student_bubbles[4], "Nice to meet you!");
}

TEST(Lesson, TheSameSeedGivesTheSameLessonTickByTick) {
  const LessonRun a = play_with_bots("directions", 21, 50);
  const LessonRun b = play_with_bots("directions", 21, 50);
  ASSERT_FALSE(a.sums.empty());
  EXPECT_EQ(a.sums, b.sums);
  EXPECT_EQ(a.sim->result(), b.sim->result());
  const LessonRun c = play_with_bots("directions", 22, 50);
  EXPECT_NE(a.sums, c.sums);
}

TEST(Lesson, ClumsyBotsStillFinishAfterRetries) {
  int feedbacks = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const LessonRun run = play_with_bots("introductions", seed, 300);
    EXPECT_TRUE(run.sim->finished()) << "seed " << seed;
    feedbacks += run.feedbacks;
  }
  EXPECT_GT(feedbacks, 0) << "30% errors give feedback and the lesson still ends";
}

TEST(Lesson, SynctestOverWholeLessons) {
  std::size_t ticks = 0;
  for (const char* name : {"introductions", "directions"}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const LessonRun run = play_with_bots(name, seed, 50, true);
      EXPECT_TRUE(run.sim->finished()) << name << " seed " << seed;
      ticks += run.sums.size();
    }
  }
  EXPECT_GT(ticks, 1000u);
}

TEST(Lesson, ASyntaxErrorIsRefusedWithTheLessonFileAndLine) {
  const std::string bad =
      "local LESSON = {\n"
      "  name = \"broken\",\n"
      "  roles = {\"A\", \"B\"}\n"
      "  lines = {},\n"
      "}\n";
  auto sim = Sim::create(classroom(lesson_chunk(bad), "scripts/lessons/broken.lua"));
  ASSERT_FALSE(sim.ok());
  EXPECT_EQ(sim.error().message.rfind("scripts/lessons/broken.lua:4:", 0), 0u) << sim.error().message;
}

TEST(Lesson, BadLessonDataIsRefusedNamingTheFileAndTheLine) {
  struct Case {
    const char* lines;
    const char* message;
  };
  const Case cases[] = {
      {"{role = \"A\", say = \"Hello.\"}, {role = \"D\", say = \"Hi.\"}",
       "scripts/lessons/bad.lua: lines[2].role: unknown role D (the roles are A, B, C)"},
      {"{role = \"A\", say = \"This is {E}.\"}",
       "scripts/lessons/bad.lua: lines[1].say {E}: unknown role E (the roles are A, B, C)"},
      {"{role = \"A\", say = \"Look.\", point = \"A\"}",
       "scripts/lessons/bad.lua: lines[1]: role A cannot point or turn toward itself"},
      {"{role = \"B\", say = \"Look.\", point = \"A\", hands_up = true}",
       "scripts/lessons/bad.lua: lines[1]: one gesture per line at most"},
      {"{role = \"B\", say = \"Up.\", raise_hand = \"up\"}",
       "scripts/lessons/bad.lua: lines[1].raise_hand must be true, \"left\" or \"right\""},
      {"{role = \"B\", say = \"Hi.\", wave = true}", "scripts/lessons/bad.lua: lines[1]: unknown field wave"},
      {"", "scripts/lessons/bad.lua: LESSON.lines must list 1 to 200 lines"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.message);
    const std::string text =
        std::string("local LESSON = {\n  name = \"bad\",\n  roles = {\"A\", \"B\", \"C\"},\n") +
        "  lines = {" + c.lines + "},\n}\n";
    auto sim = Sim::create(classroom(lesson_chunk(text), "scripts/lessons/bad.lua"));
    ASSERT_FALSE(sim.ok());
    EXPECT_EQ(sim.error().message, c.message);
  }
  auto typo = Sim::create(
      classroom(lesson_chunk("local LESSON = {name = \"x\", rols = {}, roles = {\"A\"}, lines = {}}"),
                "scripts/lessons/x.lua"));
  ASSERT_FALSE(typo.ok());
  EXPECT_EQ(typo.error().message, "scripts/lessons/x.lua: LESSON: unknown field rols");
  auto sim = Sim::create(classroom(lesson_chunk("-- no lesson here\n"), "scripts/lessons/empty.lua"));
  ASSERT_FALSE(sim.ok());
  EXPECT_EQ(sim.error().message,
            "scripts/lessons/empty.lua: the lesson file must define `local LESSON = {...}`");
}

TEST(Lesson, TooFewStudentsForTheRolesIsRefused) {
  SimSetup s = lesson_setup("introductions");
  s.participants.pop_back();
  auto sim = Sim::create(s);
  ASSERT_FALSE(sim.ok());
  EXPECT_NE(sim.error().message.find("is for 4 to 41 participants, not 3"), std::string::npos)
      << sim.error().message;
}

}  // namespace
}  // namespace game::sim
