#include "rhp/voice/keyword_spotter.h"

#include <pocketsphinx.h>
#include <sphinxbase/jsgf.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#ifndef RHP_POCKETSPHINX_MODEL
#define RHP_POCKETSPHINX_MODEL "/usr/share/pocketsphinx/model/en-us"
#endif

namespace rhp::voice {

namespace {

constexpr double kDecoderFrameS = 0.01;  // PocketSphinx's 100 frames a second
constexpr const char* kSearch = "rhp";
constexpr int kSpotterPreRollFrames = 15;  // 300 ms
// Extra decodes of a stream's first utterance. Measured on espeak-ng: 0 → the
// first "A" heard as "b"; 1 → right; 2 or 3 → a lesson's first "Nice to meet
// you!" right but the first "A" wrong again. The cold start stays fragile.
constexpr int kWarmUpPasses = 1;
// Every phrase has a vowel: an utterance with fewer voiced frames (loud, with
// a zero-crossing rate below that of hiss) than this is noise, not decoded
// into a word (measured: 1 s of white noise at -40 dBFS otherwise gives "c").
constexpr int kMinVoicedFrames = 4;
constexpr double kMaxVoicedCrossings = 0.25;  // zero crossings per sample

double zero_crossing_rate(std::span<const Sample> frame) {
  std::size_t n = 0;
  for (std::size_t i = 1; i < frame.size(); ++i) n += (frame[i - 1] < 0) != (frame[i] < 0) ? 1 : 0;
  return static_cast<double>(n) / static_cast<double>(frame.size());
}

// Writes the lines of `dict` whose word (before any "(2)") is in `words` to a
// new temporary file; its path. The caller removes it.
Expected<std::string> dictionary_subset(const std::string& dict, const std::set<std::string>& words) {
  std::ifstream in(dict);
  if (!in) return fail("keyword spotter: cannot read the dictionary " + dict);
  // The error_code overloads throughout: a spotter is opened on a thread of
  // the app's, where an exception would end the program (TMPDIR naming a
  // file makes temp_directory_path() throw).
  std::error_code ec;
  const std::filesystem::path tmp = std::filesystem::temp_directory_path(ec);
  if (ec) {
    const char* env = std::getenv("TMPDIR");
    return fail("keyword spotter: no temporary directory for the dictionary (TMPDIR=" +
                std::string(env != nullptr ? env : "") + "): " + ec.message());
  }
  std::string path = (tmp / "rhp-spotter-XXXXXX").string();
  const int fd = mkstemp(path.data());
  if (fd < 0) return fail("keyword spotter: cannot create a temporary dictionary in " + path);
  close(fd);
  std::ofstream out(path, std::ios::trunc);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t end = line.find_first_of(" \t(");
    if (end != std::string::npos && words.contains(line.substr(0, end))) out << line << '\n';
  }
  if (!out) {
    std::filesystem::remove(path, ec);
    return fail("keyword spotter: cannot write the temporary dictionary " + path);
  }
  return path;
}

// One word of a phrase: a literal or (empty) the "{X}" name slot.
using Pattern = std::vector<std::string>;

// Lower case, letters/digits/apostrophes kept, everything else a word break;
// "{X}" becomes the empty word, the name slot.
Pattern normalise(const std::string& text) {
  Pattern words;
  std::string cur;
  auto flush_word = [&] {
    if (!cur.empty()) words.push_back(std::move(cur));
    cur.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char ch = static_cast<unsigned char>(text[i]);
    if (ch == '{') {
      const std::size_t close = text.find('}', i);
      if (close != std::string::npos) {
        flush_word();
        words.emplace_back();
        i = close;
        continue;
      }
    }
    if (std::isalnum(ch) || ch == '\'') {
      cur.push_back(static_cast<char>(std::tolower(ch)));
    } else {
      flush_word();
    }
  }
  flush_word();
  return words;
}

std::string join(const std::vector<std::string>& words) {
  std::string s;
  for (const std::string& w : words) {
    if (!s.empty()) s += ' ';
    s += w;
  }
  return s;
}

struct DecoderDeleter {
  void operator()(ps_decoder_t* ps) const { ps_free(ps); }
};

}  // namespace

struct KeywordSpotter::Impl {
  SpotterConfig config;
  std::unique_ptr<ps_decoder_t, DecoderDeleter> ps;
  std::vector<Pattern> patterns;                       // per token
  std::vector<std::vector<std::string>> names;         // the name slot's alternatives
  std::map<std::string, std::size_t> keyphrase_token;  // keyphrase mode: expanded text → token
  VoiceActivity vad;
  // The last frames before the current one, for the onset and the pre-roll.
  std::vector<Sample> history;
  std::size_t history_frames = 0;  // capacity in frames
  std::size_t history_count = 0;   // frames held
  std::size_t history_next = 0;    // ring write position (frames)
  std::array<Sample, kFrameSamples> partial{};
  std::size_t partial_count = 0;
  std::int64_t frames_fed = 0;  // 20 ms frames seen
  bool in_utt = false;          // the VAD's utterance is being fed
  // The decoder's utterance is open: set right after a successful
  // ps_start_utt, cleared right after ps_end_utt. Kept apart from in_utt since
  // the extra passes open and close it again, and one failing midway (a
  // ps_process_raw error) must not leave it open for good (every later start
  // would fail, and ~Impl would not end it).
  bool decoder_open = false;
  // The current utterance's audio (grammar mode), for the warm-up's second decode.
  std::vector<Sample> utt_audio;
  bool warmed_up = false;
  std::int64_t utt_start_sample = 0;
  std::int64_t utt_samples = 0;
  int utt_voiced_frames = 0;

  explicit Impl(const SpotterConfig& c) : config(c), vad(c.vad) {}
  // An utterance still open when the spotter goes (a game ending mid-word)
  // is ended first: ps_free does not free an open utterance's search state
  // (LeakSanitizer found 48 bytes from sphinxbase in such a site).
  ~Impl() {
    if (decoder_open && ps) ps_end_utt(ps.get());
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  double now_s() const { return static_cast<double>(frames_fed) * kFrameMs / 1000.0; }

  // ps_start_utt / ps_end_utt, tracking decoder_open. An utterance a failed
  // pass left open is ended first.
  bool open_decoder() {
    if (decoder_open) close_decoder();
    if (ps_start_utt(ps.get()) < 0) return false;
    decoder_open = true;
    return true;
  }
  bool close_decoder() {
    if (!decoder_open) return true;
    decoder_open = false;
    return ps_end_utt(ps.get()) >= 0;
  }

  Status start_utt() {
    if (!open_decoder()) return fail("keyword spotter: cannot start an utterance at " + time_text());
    in_utt = true;
    utt_samples = 0;
    utt_audio.clear();
    utt_voiced_frames = 0;
    return {};
  }

  std::string time_text() const {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.2f s (frame %lld)", now_s(), static_cast<long long>(frames_fed));
    return buf;
  }

  Status feed(std::span<const Sample> frame) {
    if (ps_process_raw(ps.get(), frame.data(), frame.size(), FALSE, FALSE) < 0)
      return fail("keyword spotter: the decoder refused audio at " + time_text());
    utt_samples += static_cast<std::int64_t>(frame.size());
    if (level_dbfs(frame) > vad.threshold_dbfs() && zero_crossing_rate(frame) < kMaxVoicedCrossings)
      ++utt_voiced_frames;
    if ((!warmed_up || config.second_pass || config.batch_cmn) &&
        utt_audio.size() + frame.size() <= utt_audio.capacity())
      utt_audio.insert(utt_audio.end(), frame.begin(), frame.end());
    return {};
  }

  // Words of the hypothesis with their decoder frames (fillers and silences dropped).
  struct HypWord {
    std::string word;
    int sf = 0, ef = 0;
  };
  std::vector<HypWord> hyp_words(int& last_frame) {
    std::vector<HypWord> words;
    last_frame = 0;
    for (ps_seg_t* seg = ps_seg_iter(ps.get()); seg; seg = ps_seg_next(seg)) {
      const char* w = ps_seg_word(seg);
      {
        int sf = 0, ef = 0;
        ps_seg_frames(seg, &sf, &ef);
        last_frame = ef;
      }
      if (!w || w[0] == '<' || w[0] == '[' || w[0] == '+') continue;
      std::string word(w);
      if (const auto paren = word.find('('); paren != std::string::npos && paren > 0) word.resize(paren);
      int sf = 0, ef = 0;
      ps_seg_frames(seg, &sf, &ef);
      words.push_back({word, sf, ef});
    }
    return words;
  }

  // Where the longest match of pattern `p` (from its word `pi`) starting at hyp word `at` ends; 0: none.
  std::size_t match_len(const Pattern& p, std::size_t pi, const std::vector<HypWord>& words,
                        std::size_t at) const {
    if (pi == p.size()) return at;  // end position
    if (p[pi].empty()) {
      std::size_t best = 0;
      for (const auto& name : names) {
        if (at + name.size() > words.size()) continue;
        bool same = true;
        for (std::size_t j = 0; j < name.size() && same; ++j) same = words[at + j].word == name[j];
        if (!same) continue;
        best = std::max(best, match_len(p, pi + 1, words, at + name.size()));
      }
      return best;
    }
    if (at >= words.size() || words[at].word != p[pi]) return 0;
    return match_len(p, pi + 1, words, at + 1);
  }

  double posterior() {
    const std::int32_t prob = ps_get_prob(ps.get());
    if (prob == 0) return 1.0;
    return std::clamp(logmath_exp(ps_get_logmath(ps.get()), prob), 0.0, 1.0);
  }

  // Grammar mode: the utterance is over; its words become tokens.
  Status end_grammar_utt(std::vector<SpottedWord>& out) {
    if (!in_utt) return {};
    in_utt = false;
    if (!close_decoder())
      return fail("keyword spotter: the decoder failed to end the utterance at " + time_text());
    if (static_cast<double>(utt_samples) / kSampleRate < config.min_utterance_s) return {};
    if (utt_voiced_frames < kMinVoicedFrames) return {};
    if (config.batch_cmn) {
      // The whole utterance again in one call marked full: the model's batch
      // CMN then normalises it by its own mean, not by what came before.
      if (!open_decoder() || ps_process_raw(ps.get(), utt_audio.data(), utt_audio.size(), FALSE, TRUE) < 0 ||
          !close_decoder())
        return fail("keyword spotter: the decoder failed on the utterance's batch pass at " + time_text());
      warmed_up = true;
    } else if (!warmed_up || config.second_pass) {
      if (config.warm_up_first_utterance || config.second_pass) {
        // The first utterance again once the live CMN has seen it (kWarmUpPasses).
        const int passes = warmed_up ? 1 : kWarmUpPasses;
        for (int pass = 0; pass < passes; ++pass) {
          if (!open_decoder() ||
              ps_process_raw(ps.get(), utt_audio.data(), utt_audio.size(), FALSE, FALSE) < 0 ||
              !close_decoder())
            return fail("keyword spotter: the decoder failed on the utterance's second pass at " +
                        time_text());
        }
      }
      warmed_up = true;
      if (!config.second_pass) utt_audio = {};  // only the first utterance was kept
    }
    std::int32_t score = 0;
    if (!ps_get_hyp(ps.get(), &score)) return {};
    int last_frame = 0;
    const std::vector<HypWord> words = hyp_words(last_frame);
    const double conf = posterior();
    // PocketSphinx 0.8's grammar search numbers its frames on from the last
    // utterance (measured); the last segment ends on the utterance's last
    // frame, which gives the offset.
    const int offset = last_frame - (ps_get_n_frames(ps.get()) - 1);
    const double base = static_cast<double>(utt_start_sample) / kSampleRate;
    std::size_t at = 0;
    while (at < words.size()) {
      std::size_t best_end = 0, best_token = 0;
      for (std::size_t t = 0; t < patterns.size(); ++t) {
        const std::size_t end = match_len(patterns[t], 0, words, at);
        if (end > best_end) {
          best_end = end;
          best_token = t;
        }
      }
      if (best_end == 0) {
        ++at;
        continue;
      }
      SpottedWord sw;
      sw.token = best_token;
      sw.start_s = base + (words[at].sf - offset) * kDecoderFrameS;
      sw.end_s = base + (words[best_end - 1].ef + 1 - offset) * kDecoderFrameS;
      sw.decided_s = now_s();
      sw.confidence = conf;
      out.push_back(sw);
      at = best_end;
    }
    return {};
  }

  // Keyphrase mode: after each frame, a detection ends the utterance and begins the next.
  Status check_keyphrase(std::vector<SpottedWord>& out) {
    std::int32_t score = 0;
    const char* hyp = ps_get_hyp(ps.get(), &score);
    if (!hyp || !*hyp) return {};
    const double base = static_cast<double>(utt_start_sample) / kSampleRate;
    // As in grammar mode the frames run on across utterances; a detection
    // ends on the frame just decoded, which gives the offset.
    int last_end = 0;
    for (ps_seg_t* seg = ps_seg_iter(ps.get()); seg; seg = ps_seg_next(seg)) {
      int sf = 0, ef = 0;
      ps_seg_frames(seg, &sf, &ef);
      last_end = std::max(last_end, ef);
    }
    const int offset = last_end - (ps_get_n_frames(ps.get()) - 1);
    for (ps_seg_t* seg = ps_seg_iter(ps.get()); seg; seg = ps_seg_next(seg)) {
      const char* w = ps_seg_word(seg);
      if (!w) continue;
      // Keyphrase segments come back with trailing blanks ("a ").
      std::string phrase(w);
      while (!phrase.empty() && phrase.back() == ' ') phrase.pop_back();
      const auto it = keyphrase_token.find(phrase);
      if (it == keyphrase_token.end()) continue;
      int sf = 0, ef = 0;
      ps_seg_frames(seg, &sf, &ef);
      std::int32_t ascr = 0, lscr = 0, lback = 0;
      const std::int32_t prob = ps_seg_prob(seg, &ascr, &lscr, &lback);
      SpottedWord sw;
      sw.token = it->second;
      sw.start_s = base + (sf - offset) * kDecoderFrameS;
      sw.end_s = base + (ef + 1 - offset) * kDecoderFrameS;
      sw.decided_s = now_s();
      sw.confidence = std::clamp(logmath_exp(ps_get_logmath(ps.get()), prob), 0.0, 1.0);
      out.push_back(sw);
    }
    // Restart so the same detection is not reported again.
    in_utt = false;
    if (!close_decoder())
      return fail("keyword spotter: the decoder failed to end the utterance at " + time_text());
    utt_start_sample = frames_fed * static_cast<std::int64_t>(kFrameSamples);
    return start_utt();
  }

  void remember(std::span<const Sample> frame) {
    if (history_frames == 0) return;
    std::copy(frame.begin(), frame.end(),
              history.begin() + static_cast<std::ptrdiff_t>(history_next * kFrameSamples));
    history_next = (history_next + 1) % history_frames;
    history_count = std::min(history_count + 1, history_frames);
  }

  Status on_frame(std::span<const Sample> frame, std::vector<SpottedWord>& out) {
    const bool was = vad.speaking();
    const bool now = vad.update(frame);
    Status st;
    if (vad.just_started()) {
      // The loud run that made the onset and the pre-roll before it are part of the word.
      utt_start_sample =
          (frames_fed - static_cast<std::int64_t>(history_count)) * static_cast<std::int64_t>(kFrameSamples);
      st = start_utt();
      for (std::size_t k = 0; st.ok() && k < history_count; ++k) {
        const std::size_t slot = (history_next + history_frames - history_count + k) % history_frames;
        st = feed({history.data() + slot * kFrameSamples, kFrameSamples});
      }
      if (st.ok()) st = feed(frame);
    } else if (now && in_utt) {
      st = feed(frame);
    } else if (was && !now && config.mode == SpotterMode::grammar) {
      ++frames_fed;
      remember(frame);
      return end_grammar_utt(out);
    } else if (was && !now && in_utt) {
      in_utt = false;
      if (!close_decoder())
        st = fail("keyword spotter: the decoder failed to end the utterance at " + time_text());
    }
    ++frames_fed;
    remember(frame);
    if (!st.ok()) return st;
    if (in_utt && config.mode == SpotterMode::keyphrase) return check_keyphrase(out);
    if (in_utt && static_cast<double>(utt_samples) / kSampleRate > kMaxUtteranceSeconds) {
      RHP_ASSERT(config.mode == SpotterMode::grammar, "only grammar utterances grow");
      if (Status e = end_grammar_utt(out); !e.ok()) return e;
      utt_start_sample = frames_fed * static_cast<std::int64_t>(kFrameSamples);
      return start_utt();
    }
    return {};
  }
};

KeywordSpotter::KeywordSpotter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
KeywordSpotter::KeywordSpotter(KeywordSpotter&&) noexcept = default;
KeywordSpotter& KeywordSpotter::operator=(KeywordSpotter&&) noexcept = default;
KeywordSpotter::~KeywordSpotter() = default;

double KeywordSpotter::time_s() const { return impl_->now_s(); }

Expected<KeywordSpotter> KeywordSpotter::create(std::span<const std::string> phrases,
                                                std::span<const std::string> names, const SpotterConfig& c) {
  if (phrases.empty()) return fail("keyword spotter: no phrases to spot");
  if (phrases.size() > kMaxPhrases)
    return fail("keyword spotter: " + std::to_string(phrases.size()) + " phrases; at most " +
                std::to_string(kMaxPhrases));
  if (names.size() > kMaxNames)
    return fail("keyword spotter: " + std::to_string(names.size()) + " names; at most " +
                std::to_string(kMaxNames));
  const std::string dir = c.model_dir.empty() ? std::string(RHP_POCKETSPHINX_MODEL) : c.model_dir;
  const std::string hmm = dir + "/en-us";
  const std::string dict = dir + "/cmudict-en-us.dict";
  for (const std::string& path : {hmm + "/mdef", dict}) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
      return fail("keyword spotter: pocketsphinx-en-us not installed? no " + path);
  }
  // The decoder is given only the dictionary lines of the words it can hear:
  // loading all 134 000 words of cmudict took most of a spotter's start (and
  // a site starts one per participant as its game begins).
  std::set<std::string> needed(c.garbage_words.begin(), c.garbage_words.end());
  for (const auto* list : {&phrases, &names})
    for (const std::string& text : *list)
      for (const std::string& w : normalise(text))
        if (!w.empty()) needed.insert(w);
  auto small_dict = dictionary_subset(dict, needed);
  if (!small_dict.ok()) return small_dict.error();
  auto impl = std::make_unique<Impl>(c);
  // PocketSphinx logs every step on stderr; -logfn sends it nowhere. Its own
  // silence removal is off: the VAD cuts utterances, and removed frames would
  // shift the word times. Dither: digital silence (synthesised speech, muted
  // microphones) has log(0) energies that wreck the live CMN — measured: without
  // it every utterance after the first decodes as "a a a".
  cmd_ln_t* config =
      cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", hmm.c_str(), "-dict", small_dict.value().c_str(),
                  "-logfn", "/dev/null", "-dither", "yes", nullptr);
  std::error_code ec;
  if (!config) {
    std::filesystem::remove(small_dict.value(), ec);
    return fail("keyword spotter: PocketSphinx refused its configuration (model " + dir + ")");
  }
  impl->ps.reset(ps_init(config));
  // Read by ps_init. A file left behind is only litter in the temporary
  // directory, not a reason to refuse the spotter.
  std::filesystem::remove(small_dict.value(), ec);
  // ps_init keeps its own reference (measured under LeakSanitizer: without
  // this free, one configuration leaks per spotter).
  cmd_ln_free_r(config);
  if (!impl->ps) return fail("keyword spotter: PocketSphinx cannot load the model in " + dir);
  ps_decoder_t* ps = impl->ps.get();

  auto in_dict = [ps](const std::string& w) {
    char* pron = ps_lookup_word(ps, w.c_str());
    if (!pron) return false;
    std::free(pron);
    return true;
  };
  bool any_slot = false;
  for (const std::string& text : phrases) {
    Pattern p = normalise(text);
    if (p.empty()) return fail("keyword spotter: phrase \"" + text + "\" has no words");
    if (p.size() > kMaxPhraseWords)
      return fail("keyword spotter: phrase \"" + text + "\" has " + std::to_string(p.size()) +
                  " words; at most " + std::to_string(kMaxPhraseWords));
    for (const std::string& w : p) {
      if (w.empty()) {
        any_slot = true;
        continue;
      }
      if (!in_dict(w))
        return fail("keyword spotter: phrase \"" + text + "\": \"" + w + "\" is not in the dictionary " +
                    dict);
    }
    impl->patterns.push_back(std::move(p));
  }
  for (const std::string& text : names) {
    Pattern n = normalise(text);
    if (n.empty()) return fail("keyword spotter: name \"" + text + "\" has no words");
    if (n.size() > kMaxPhraseWords) return fail("keyword spotter: name \"" + text + "\" is too long");
    for (const std::string& w : n) {
      if (w.empty()) return fail("keyword spotter: name \"" + text + "\" holds a placeholder");
      if (!in_dict(w))
        return fail("keyword spotter: name \"" + text + "\": \"" + w + "\" is not in the dictionary " + dict);
    }
    impl->names.push_back(std::move(n));
  }
  if (any_slot && impl->names.empty())
    return fail("keyword spotter: a phrase has a {X} placeholder but no names were given");

  if (c.mode == SpotterMode::grammar) {
    // One phrase per utterance. "One or more" was measured far worse (4/12 vs
    // 11/12 on espeak-ng letters): the schwa of "a" (AH) gets inserted
    // everywhere. So two words need a pause longer than the VAD's hangover.
    std::string g = "#JSGF V1.0;\ngrammar rhp;\n";
    if (!impl->names.empty()) {
      g += "<name> = ";
      for (std::size_t i = 0; i < impl->names.size(); ++i) g += (i ? " | " : "") + join(impl->names[i]);
      g += ";\n";
    }
    for (std::size_t t = 0; t < impl->patterns.size(); ++t) {
      std::string body;
      for (const std::string& w : impl->patterns[t])
        body += (body.empty() ? "" : " ") + (w.empty() ? std::string("<name>") : w);
      g += "<t" + std::to_string(t) + "> = " + body + ";\n";
    }
    g += "public <utt> = (";
    for (std::size_t t = 0; t < impl->patterns.size(); ++t)
      g += (t ? " | " : " ") + ("<t" + std::to_string(t) + ">");
    for (const std::string& w : c.garbage_words) {
      bool in_phrases = false;
      for (const Pattern& p : impl->patterns)
        in_phrases = in_phrases || std::find(p.begin(), p.end(), w) != p.end();
      if (!in_phrases && in_dict(w)) g += " | " + w;
    }
    g += " );\n";
    // Parsed here rather than by ps_set_jsgf_string, which in Debian's 0.8
    // never frees the parsed grammar (LeakSanitizer: ~7 KB per spotter).
    jsgf_t* jsgf = jsgf_parse_string(g.c_str(), nullptr);
    jsgf_rule_t* rule = jsgf ? jsgf_get_public_rule(jsgf) : nullptr;
    fsg_model_t* fsg =
        rule ? jsgf_build_fsg(jsgf, rule, ps_get_logmath(ps), cmd_ln_float32_r(ps_get_config(ps), "-lw"))
             : nullptr;
    const int rc = fsg ? ps_set_fsg(ps, kSearch, fsg) : -1;
    if (fsg) fsg_model_free(fsg);  // the search keeps its own reference
    if (jsgf) jsgf_grammar_free(jsgf);
    if (rc < 0) return fail("keyword spotter: PocketSphinx refused the phrases' grammar");
  } else {
    // Every phrase with every name filled in, one keyphrase line each.
    std::string lines;
    for (std::size_t t = 0; t < impl->patterns.size(); ++t) {
      std::vector<std::string> texts{""};
      for (const std::string& w : impl->patterns[t]) {
        std::vector<std::string> next;
        for (const std::string& prefix : texts) {
          if (!w.empty()) {
            next.push_back(prefix.empty() ? w : prefix + " " + w);
          } else {
            for (const auto& n : impl->names)
              next.push_back(prefix.empty() ? join(n) : prefix + " " + join(n));
          }
        }
        texts = std::move(next);
        if (texts.size() > kMaxPhrases * kMaxNames)
          return fail("keyword spotter: too many phrase/name combinations");
      }
      for (const std::string& s : texts) {
        if (impl->keyphrase_token.emplace(s, t).second) {
          char thr[32];
          std::snprintf(thr, sizeof thr, "%g", c.kws_threshold);
          lines += s + " /" + thr + "/\n";
        }
      }
    }
    // PocketSphinx 0.8 reads several keyphrases only from a file.
    char path[] = "/tmp/rhp_kws_XXXXXX";
    const int fd = mkstemp(path);
    if (fd < 0) return fail("keyword spotter: cannot write the keyphrase list to /tmp");
    const bool written = write(fd, lines.data(), lines.size()) == static_cast<ssize_t>(lines.size());
    close(fd);
    const int rc = written ? ps_set_kws(ps, kSearch, path) : -1;
    std::remove(path);
    if (rc < 0) return fail("keyword spotter: PocketSphinx refused the keyphrase list");
  }
  if (ps_set_search(ps, kSearch) < 0)
    return fail("keyword spotter: PocketSphinx cannot switch to the phrases");
  // The recogniser wants more lead-in than the sender: word-initial fricatives
  // ("s" of "C") are quiet, and the acoustic model expects silence before a word.
  impl->history_frames =
      static_cast<std::size_t>(c.vad.onset_frames + std::max(c.vad.pre_roll_frames, kSpotterPreRollFrames));
  impl->history.assign(impl->history_frames * kFrameSamples, 0);
  if (c.mode == SpotterMode::grammar && (c.warm_up_first_utterance || c.second_pass || c.batch_cmn))
    impl->utt_audio.reserve(static_cast<std::size_t>(kMaxUtteranceSeconds * kSampleRate) +
                            impl->history_frames * kFrameSamples + kFrameSamples);
  return KeywordSpotter(std::move(impl));
}

Status KeywordSpotter::process(std::span<const Sample> samples, std::vector<SpottedWord>& out) {
  Impl& m = *impl_;
  while (!samples.empty()) {
    const std::size_t n = std::min(samples.size(), kFrameSamples - m.partial_count);
    std::copy_n(samples.begin(), n, m.partial.begin() + static_cast<std::ptrdiff_t>(m.partial_count));
    m.partial_count += n;
    samples = samples.subspan(n);
    if (m.partial_count == kFrameSamples) {
      m.partial_count = 0;
      if (Status st = m.on_frame(m.partial, out); !st.ok()) return st;
    }
  }
  return {};
}

Status KeywordSpotter::flush(std::vector<SpottedWord>& out) {
  Impl& m = *impl_;
  if (m.partial_count > 0) {
    std::fill(m.partial.begin() + static_cast<std::ptrdiff_t>(m.partial_count), m.partial.end(), Sample{0});
    m.partial_count = 0;
    if (Status st = m.on_frame(m.partial, out); !st.ok()) return st;
  }
  if (!m.in_utt) return {};
  if (m.config.mode == SpotterMode::grammar) return m.end_grammar_utt(out);
  m.in_utt = false;
  if (!m.close_decoder())
    return fail("keyword spotter: the decoder failed to end the utterance at " + m.time_text());
  return {};
}

}  // namespace rhp::voice
