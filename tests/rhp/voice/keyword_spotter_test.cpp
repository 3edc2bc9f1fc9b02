#include "rhp/voice/keyword_spotter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "tests/rhp/voice/speech_fixture.h"

namespace rhp::voice {
namespace {

using testing::append;
using ::testing::HasSubstr;
using testing::noise;
using testing::silence;
using testing::speak;

const std::vector<std::string> kPointing = {"A", "B", "C"};
const std::vector<std::string> kFreePlay = {"hello", "yes", "no"};
const std::vector<std::string> kVoices = {"en-us", "en", "en+f3", "en+m3"};
const std::vector<int> kSpeeds = {130, 170};

KeywordSpotter make(const std::vector<std::string>& phrases, const std::vector<std::string>& names = {},
                    SpotterMode mode = SpotterMode::grammar,
                    double kws_threshold = SpotterConfig{}.kws_threshold) {
  SpotterConfig c;
  c.mode = mode;
  c.kws_threshold = kws_threshold;
  auto s = KeywordSpotter::create(phrases, names, c);
  EXPECT_TRUE(s.ok()) << s.error().message;
  return std::move(s).value();
}

std::vector<SpottedWord> spot(KeywordSpotter& s, const std::vector<Sample>& audio) {
  std::vector<SpottedWord> out;
  const Status st = s.process(audio, out);
  EXPECT_TRUE(st.ok()) << st.error().message;
  const Status fl = s.flush(out);
  EXPECT_TRUE(fl.ok()) << fl.error().message;
  return out;
}

struct Score {
  int right = 0, total = 0;
  std::vector<double> delays;
};

// Each word of `vocabulary` alone, with silence around, fed to `s` (one
// stream per vocabulary, as a site has one spotter per participant for the
// whole game: PocketSphinx's live CMN adapts over its first utterances). A
// word counts as right when exactly its token is spotted in its slot.
Score score(KeywordSpotter& s, const std::vector<std::string>& vocabulary, const std::string& voice,
            int speed) {
  Score sc;
  for (std::size_t t = 0; t < vocabulary.size(); ++t) {
    std::vector<Sample> audio = silence(0.3);
    append(audio, speak(vocabulary[t], voice, speed));
    append(audio, silence(0.8));
    std::vector<SpottedWord> out;
    EXPECT_TRUE(s.process(audio, out).ok());
    ++sc.total;
    if (out.size() == 1 && out[0].token == t) {
      ++sc.right;
      sc.delays.push_back(out[0].decided_s - out[0].end_s);
    }
  }
  return sc;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
}

// Accuracy per voice and speed over both vocabularies; prints the figures.
double accuracy(SpotterMode mode, const char* mode_name,
                double kws_threshold = SpotterConfig{}.kws_threshold) {
  int right = 0, total = 0;
  std::vector<double> delays;
  KeywordSpotter pointing = make(kPointing, {}, mode, kws_threshold);
  KeywordSpotter free_play = make(kFreePlay, {}, mode, kws_threshold);
  for (const std::string& voice : kVoices) {
    for (int speed : kSpeeds) {
      Score a = score(pointing, kPointing, voice, speed);
      Score b = score(free_play, kFreePlay, voice, speed);
      std::printf("[%s] %-6s %d wpm: %d/%d\n", mode_name, voice.c_str(), speed, a.right + b.right,
                  a.total + b.total);
      right += a.right + b.right;
      total += a.total + b.total;
      delays.insert(delays.end(), a.delays.begin(), a.delays.end());
      delays.insert(delays.end(), b.delays.begin(), b.delays.end());
    }
  }
  std::printf("[%s] overall %d/%d = %.1f %%; delay decided-end median %.3f s, p95 %.3f s\n", mode_name, right,
              total, 100.0 * right / total, percentile(delays, 0.5), percentile(delays, 0.95));
  return static_cast<double>(right) / total;
}

TEST(KeywordSpotter, SpotsTheGamesWordsAcrossVoicesAndSpeeds) {
  EXPECT_GE(accuracy(SpotterMode::grammar, "grammar"), 0.9);
}

// The other mode, for the figures only (run with --gtest_also_run_disabled_tests).
TEST(KeywordSpotter, DISABLED_KeyphraseModeFigures) {
  for (const double threshold : {1e-30, 1e-20, 1e-10, 1e-5, 1e-1, 1.0}) {
    std::printf("kws_threshold %g\n", threshold);
    EXPECT_LT(accuracy(SpotterMode::keyphrase, "keyphrase", threshold), 0.9);  // measured below grammar mode
  }
}

TEST(KeywordSpotter, NothingInSilenceOrNoise) {
  KeywordSpotter s = make(kPointing);
  std::vector<Sample> audio = silence(1.0);
  append(audio, noise(1.0, -60.0, 3));
  append(audio, noise(1.0, -40.0, 4));
  EXPECT_TRUE(spot(s, audio).empty());
}

TEST(KeywordSpotter, ASequenceWithPausesGivesTheTokensInOrder) {
  KeywordSpotter s = make(kPointing);
  std::vector<Sample> audio = silence(0.5);
  std::vector<double> ends;
  for (const char* w : {"A", "B", "C"}) {
    const std::vector<Sample> word = speak(w);
    ends.push_back(static_cast<double>(audio.size() + testing::speech_end(word)) / kSampleRate);
    append(audio, word);
    append(audio, silence(1.0));
  }
  const std::vector<SpottedWord> out = spot(s, audio);
  ASSERT_EQ(out.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(out[i].token, i);
    EXPECT_LT(out[i].start_s, out[i].end_s);
    // The decoder ends a word before its quiet vowel tail (measured ~0.2 s before
    // the last frame above -50 dBFS).
    EXPECT_NEAR(out[i].end_s, ends[i], 0.25);
    EXPECT_GE(out[i].decided_s, out[i].end_s);
  }
}

TEST(KeywordSpotter, ALessonLineWithANameGivesItsToken) {
  const std::vector<std::string> lines = {"This is {B}.", "He is my friend.", "Excuse me, {B}.",
                                          "Nice to meet you!"};
  KeywordSpotter s = make(lines, {"Mr. Blue", "Mr. Green", "Mr. White", "Green"});
  std::vector<Sample> audio = silence(0.3);
  append(audio, speak("Excuse me, Green."));
  append(audio, silence(1.0));
  const std::vector<SpottedWord> out = spot(s, audio);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].token, 2U);
}

TEST(KeywordSpotter, RefusesAWordNotInTheDictionary) {
  const std::vector<std::string> lines = {"Say zzyzxqk now"};
  auto s = KeywordSpotter::create(lines);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message,
              HasSubstr("phrase \"Say zzyzxqk now\": \"zzyzxqk\" is not in the dictionary"));
  const std::vector<std::string> names = {"Mr. Qqxv"};
  const std::vector<std::string> ok_lines = {"This is {B}."};
  auto n = KeywordSpotter::create(ok_lines, names);
  ASSERT_FALSE(n.ok());
  EXPECT_THAT(n.error().message, HasSubstr("name \"Mr. Qqxv\": \"qqxv\" is not in the dictionary"));
}

TEST(KeywordSpotter, RefusesAMissingModel) {
  SpotterConfig c;
  c.model_dir = "/nonexistent/model";
  auto s = KeywordSpotter::create(kPointing, {}, c);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message,
              HasSubstr("pocketsphinx-en-us not installed? no /nonexistent/model/en-us/mdef"));
}

// Spotters open on the app's voice thread, where an exception would end the
// program: a TMPDIR that is not a directory is an error naming it.
TEST(KeywordSpotter, RefusesATmpdirThatIsAFile) {
  char file[] = "/tmp/rhp-tmpdir-is-a-file-XXXXXX";
  const int fd = mkstemp(file);
  ASSERT_GE(fd, 0);
  close(fd);
  const char* before = std::getenv("TMPDIR");
  const std::optional<std::string> saved =
      before != nullptr ? std::optional<std::string>(before) : std::nullopt;
  setenv("TMPDIR", file, 1);
  auto s = KeywordSpotter::create(kPointing);
  if (saved) {
    setenv("TMPDIR", saved->c_str(), 1);
  } else {
    unsetenv("TMPDIR");
  }
  std::remove(file);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message,
              HasSubstr(std::string("keyword spotter: no temporary directory for the dictionary (TMPDIR=") +
                        file + ")"));
}

TEST(KeywordSpotter, RefusesAPlaceholderWithoutNamesAndEmptyPhrases) {
  const std::vector<std::string> slot = {"This is {B}."};
  auto a = KeywordSpotter::create(slot);
  ASSERT_FALSE(a.ok());
  EXPECT_THAT(a.error().message, HasSubstr("placeholder but no names"));
  const std::vector<std::string> empty = {"A", "?!"};
  auto b = KeywordSpotter::create(empty);
  ASSERT_FALSE(b.ok());
  EXPECT_THAT(b.error().message, HasSubstr("phrase \"?!\" has no words"));
}

// A game can end mid-word: the spotter goes with an utterance open. Under
// LeakSanitizer (the asan build) this test fails if that leaks the decoder's
// search state; in other builds it shows the word is simply not decided.
TEST(KeywordSpotter, GoingAwayMidWordDecidesNothingAndFreesTheUtterance) {
  std::vector<SpottedWord> out;
  {
    KeywordSpotter s = make(kPointing);
    std::vector<Sample> audio = silence(0.5);
    std::vector<Sample> word = speak("B");
    word.resize(word.size() / 2);  // cut inside the word
    append(audio, word);
    ASSERT_TRUE(s.process(audio, out).ok());
  }
  EXPECT_TRUE(out.empty());
}

TEST(KeywordSpotter, GarbageAudioIsNoErrorAndOddChunkSizesWork) {
  KeywordSpotter s = make(kPointing);
  std::vector<Sample> audio = noise(2.0, -3.0, 9);  // near full-scale noise, clipped
  std::vector<SpottedWord> out;
  for (std::size_t at = 0; at < audio.size(); at += 777)
    ASSERT_TRUE(
        s.process(std::span(audio).subspan(at, std::min<std::size_t>(777, audio.size() - at)), out).ok());
  ASSERT_TRUE(s.flush(out).ok());
  EXPECT_NEAR(s.time_s(), 2.0, 0.021);
}

}  // namespace
}  // namespace rhp::voice
