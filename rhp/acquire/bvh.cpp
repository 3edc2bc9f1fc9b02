// BVH parsing, building and replay (see bvh.h).
#include "rhp/acquire/bvh.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <system_error>
#include <utility>

#include "rhp/core/log.h"

namespace rhp::acquire {

namespace {

constexpr std::string_view kChannelNames[] = {"Xposition", "Yposition", "Zposition",
                                              "Xrotation", "Yrotation", "Zrotation"};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

std::string quoted(std::string_view s) {
  // Long garbage tokens (a binary file) would make unreadable messages.
  constexpr std::size_t kMaxShown = 40;
  std::string out = "'";
  out.append(s.substr(0, kMaxShown));
  if (s.size() > kMaxShown) out += "...";
  out += "'";
  return out;
}

// Whitespace-separated tokens with line numbers. BVH is a token format except
// for joint names (which may hold spaces: "Bip01 L Hand") and frame lines.
class Lexer {
 public:
  explicit Lexer(std::string_view text) : text_(text) {}

  // The next token, or "" at the end of the text.
  std::string_view next() {
    skip_space();
    token_line_ = line_;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }

  // The rest of the current line, trimmed; the newline is not consumed.
  std::string_view rest_of_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n' && is_space(text_[pos_])) ++pos_;
    token_line_ = line_;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    std::size_t end = pos_;
    while (end > start && is_space(text_[end - 1])) --end;
    return text_.substr(start, end - start);
  }

  // The next whole line (without its newline or CR), or nullopt at the end.
  std::optional<std::string_view> next_line() {
    if (pos_ >= text_.size()) return std::nullopt;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    std::string_view line = text_.substr(start, pos_ - start);
    token_line_ = line_;
    if (pos_ < text_.size()) {
      ++pos_;
      ++line_;
    }
    return line;
  }

  // Consumes the end of the current line (after rest_of_line()).
  void end_line() {
    if (pos_ < text_.size() && text_[pos_] == '\n') {
      ++pos_;
      ++line_;
    }
  }

  int line() const { return token_line_; }

 private:
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int token_line_ = 1;
};

template <typename T>
bool parse_number(std::string_view token, T& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);  // from_chars refuses '+'
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && end == token.data() + token.size();
}

class Parser {
 public:
  Parser(std::string_view text, std::string_view source)
      : lex_(text), source_(source), text_size_(text.size()) {}

  Expected<RawBvh> run() {
    RawBvh raw;
    raw.source = std::string(source_);
    if (auto st = hierarchy(raw); !st) return st.error();
    if (auto st = motion(raw); !st) return st.error();
    return raw;
  }

 private:
  Error error_at(int line, const std::string& what) const {
    return fail(std::string(source_) + ":" + std::to_string(line) + ": " + what);
  }
  Error error(const std::string& what) const { return error_at(lex_.line(), what); }

  static std::string joint_label(const RawBvhJoint& j) {
    return j.end_site
               ? "End Site of " + j.name.substr(0, j.name.size() - std::string_view("/End Site").size())
               : (j.parent < 0 ? "ROOT " : "JOINT ") + j.name;
  }

  Status hierarchy(RawBvh& raw) {
    std::string_view tok = lex_.next();
    if (tok.empty()) return error("the file is empty, expected HIERARCHY");
    if (tok != "HIERARCHY") return error("expected HIERARCHY, got " + quoted(tok));
    tok = lex_.next();
    if (tok != "ROOT") {
      return error("expected ROOT after HIERARCHY, got " +
                   (tok.empty() ? "the end of the file" : quoted(tok)));
    }
    std::vector<int> open;  // joints whose block is open, innermost last
    if (auto st = begin_joint(raw, open, -1, "ROOT"); !st) return st;

    while (!open.empty()) {
      RawBvhJoint& j = raw.joints[static_cast<std::size_t>(open.back())];
      const int j_index = open.back();
      tok = lex_.next();
      if (tok.empty()) return error("the file ends inside " + joint_label(j) + " (missing '}')");
      if (tok == "OFFSET") {
        if (offset_seen_[static_cast<std::size_t>(j_index)])
          return error("a second OFFSET in " + joint_label(j));
        offset_seen_[static_cast<std::size_t>(j_index)] = true;
        for (int k = 0; k < 3; ++k) {
          const std::string_view v = lex_.next();
          float f = 0;
          if (!parse_number(v, f) || !std::isfinite(f)) {
            return error("expected 3 finite numbers after OFFSET in " + joint_label(j) + ", got " +
                         (v.empty() ? "the end of the file" : quoted(v)));
          }
          j.offset[k] = f;
        }
      } else if (tok == "CHANNELS") {
        if (j.end_site) return error("an End Site has no CHANNELS (" + joint_label(j) + ")");
        if (channels_seen_[static_cast<std::size_t>(j_index)]) {
          return error("a second CHANNELS in " + joint_label(j));
        }
        channels_seen_[static_cast<std::size_t>(j_index)] = true;
        const std::string_view n_tok = lex_.next();
        int n = 0;
        if (!parse_number(n_tok, n)) {
          return error("expected a channel count after CHANNELS in " + joint_label(j) + ", got " +
                       quoted(n_tok));
        }
        if (n < 0 || n > kMaxBvhChannelsPerJoint) {
          return error("CHANNELS " + std::to_string(n) + " in " + joint_label(j) + ": a joint has 0 to " +
                       std::to_string(kMaxBvhChannelsPerJoint) + " channels");
        }
        for (int k = 0; k < n; ++k) {
          const std::string_view c = lex_.next();
          const auto* it = std::find(std::begin(kChannelNames), std::end(kChannelNames), c);
          if (it == std::end(kChannelNames)) {
            return error("unknown channel " + (c.empty() ? std::string("(end of file)") : quoted(c)) +
                         " in " + joint_label(j) +
                         " (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or " +
                         "Zrotation)");
          }
          j.channels.push_back(static_cast<BvhChannel>(it - std::begin(kChannelNames)));
        }
        total_channels_ += n;
      } else if (tok == "JOINT") {
        if (j.end_site) return error("an End Site has no child joints (" + joint_label(j) + ")");
        if (auto st = begin_joint(raw, open, j_index, "JOINT"); !st) return st;
      } else if (tok == "End") {
        if (j.end_site) return error("an End Site has no child joints (" + joint_label(j) + ")");
        const std::string_view site = lex_.next();
        if (site != "Site")
          return error("expected 'Site' after 'End' in " + joint_label(j) + ", got " + quoted(site));
        if (auto st = begin_joint(raw, open, j_index, "End Site"); !st) return st;
      } else if (tok == "}") {
        if (!offset_seen_[static_cast<std::size_t>(j_index)]) return error(joint_label(j) + " has no OFFSET");
        open.pop_back();
      } else if (tok == "ROOT") {
        return error("ROOT inside " + joint_label(j) + " (missing '}' before it?)");
      } else if (tok == "MOTION") {
        return error("MOTION inside " + joint_label(j) + " (missing '}')");
      } else {
        return error("unexpected " + quoted(tok) + " in " + joint_label(j) +
                     " (expected OFFSET, CHANNELS, JOINT, End Site or '}')");
      }
    }
    return {};
  }

  // After ROOT / JOINT / End Site: reads the name (rest of the line) and '{'.
  Status begin_joint(RawBvh& raw, std::vector<int>& open, int parent, std::string_view keyword) {
    if (raw.joints.size() >= static_cast<std::size_t>(kMaxBvhJoints)) {
      return error("more than " + std::to_string(kMaxBvhJoints) + " joints (End Sites included)");
    }
    RawBvhJoint j;
    j.parent = parent;
    j.line = lex_.line();
    j.end_site = keyword == "End Site";
    bool brace = false;
    std::string_view name;
    if (j.end_site) {
      j.name = raw.joints[static_cast<std::size_t>(parent)].name + "/End Site";
    } else {
      name = lex_.rest_of_line();
      // "JOINT LeftArm {" on one line.
      if (!name.empty() && name.back() == '{') {
        brace = true;
        name.remove_suffix(1);
        while (!name.empty() && is_space(name.back())) name.remove_suffix(1);
      }
      if (name.empty()) return error("expected a joint name after " + std::string(keyword));
      if (name.size() > kMaxBvhJointNameLength) {
        return error("the name after " + std::string(keyword) + " is longer than " +
                     std::to_string(kMaxBvhJointNameLength) + " characters");
      }
      j.name = std::string(name);
    }
    if (!brace) {
      const std::string_view tok = lex_.next();
      if (tok != "{") {
        return error("expected '{' after " + std::string(keyword) +
                     (j.end_site ? std::string() : " " + j.name) + ", got " +
                     (tok.empty() ? "the end of the file" : quoted(tok)));
      }
    }
    raw.joints.push_back(std::move(j));
    offset_seen_.push_back(false);
    channels_seen_.push_back(false);
    open.push_back(static_cast<int>(raw.joints.size() - 1));
    return {};
  }

  Status motion(RawBvh& raw) {
    std::string_view tok = lex_.next();
    if (tok == "ROOT") return error("a second ROOT: only one skeleton per file is supported");
    if (tok.empty()) return error("the file ends before MOTION");
    if (tok != "MOTION") return error("expected MOTION after the hierarchy, got " + quoted(tok));
    tok = lex_.next();
    if (tok != "Frames:") return error("expected 'Frames:' after MOTION, got " + quoted(tok));
    tok = lex_.next();
    std::int64_t frames = 0;
    if (!parse_number(tok, frames))
      return error("expected a frame count after 'Frames:', got " + quoted(tok));
    if (frames < 0 || frames > kMaxBvhFrames) {
      return error("Frames: " + std::to_string(frames) + " is outside 0.." + std::to_string(kMaxBvhFrames));
    }
    tok = lex_.next();
    const std::string_view time_tok = lex_.next();
    if (tok != "Frame" || time_tok != "Time:") {
      return error("expected 'Frame Time:' after the frame count, got " + quoted(tok));
    }
    tok = lex_.next();
    double frame_time = 0;
    if (!parse_number(tok, frame_time) || !std::isfinite(frame_time)) {
      return error("expected a number after 'Frame Time:', got " + quoted(tok));
    }
    if (!(frame_time > 0.0 && frame_time <= kMaxBvhFrameTimeS)) {
      return error("Frame Time: " + std::string(tok) + " s is not in (0, 1]");
    }
    const std::string_view trailing = lex_.rest_of_line();
    if (!trailing.empty()) return error("unexpected " + quoted(trailing) + " after the frame time");
    lex_.end_line();
    if (total_channels_ == 0 && frames > 0) {
      return error("the hierarchy has no CHANNELS, so a frame cannot hold any value");
    }

    raw.frame_count = static_cast<int>(frames);
    raw.frame_time_s = frame_time;
    // Reserve what the text can hold at most (two bytes a value), not what
    // "Frames:" claims: a lying header must not make us allocate gigabytes.
    const std::size_t claimed = static_cast<std::size_t>(frames) * static_cast<std::size_t>(total_channels_);
    raw.values.reserve(std::min(claimed, text_size_ / 2 + 1));

    int frame = 0;
    while (auto line = lex_.next_line()) {
      std::string_view rest = *line;
      const int line_no = lex_.line();
      int count = 0;
      while (true) {
        while (!rest.empty() && is_space(rest.front())) rest.remove_prefix(1);
        if (rest.empty()) break;
        std::size_t n = 0;
        while (n < rest.size() && !is_space(rest[n])) ++n;
        const std::string_view v = rest.substr(0, n);
        rest.remove_prefix(n);
        if (count == 0 && frame >= frames) {
          return error_at(line_no, "more frames than the " + std::to_string(frames) + " that 'Frames:' says");
        }
        if (count >= total_channels_) {
          return error_at(line_no, "frame " + std::to_string(frame) + " has more than " +
                                       std::to_string(total_channels_) + " values");
        }
        float f = 0;
        if (!parse_number(v, f)) {
          return error_at(line_no, "frame " + std::to_string(frame) + ": value " + std::to_string(count + 1) +
                                       " " + quoted(v) + " is not a number");
        }
        if (!std::isfinite(f)) {
          return error_at(line_no, "frame " + std::to_string(frame) + ": value " + std::to_string(count + 1) +
                                       " " + quoted(v) + " is not a finite number");
        }
        raw.values.push_back(f);
        ++count;
      }
      if (count == 0) continue;  // blank lines between or after frames
      if (count < total_channels_) {
        return error_at(line_no, "frame " + std::to_string(frame) + " has " + std::to_string(count) +
                                     " values, expected " + std::to_string(total_channels_));
      }
      ++frame;
    }
    if (frame < frames) {
      return error_at(lex_.line(), "the file ends after " + std::to_string(frame) + " of " +
                                       std::to_string(frames) + " frames (truncated?)");
    }
    return {};
  }

  Lexer lex_;
  std::string_view source_;
  std::size_t text_size_ = 0;
  std::vector<bool> offset_seen_;
  std::vector<bool> channels_seen_;
  int total_channels_ = 0;
};

// Name matching: lower case, a known exporter prefix stripped, then spaces,
// underscores, dashes and dots dropped — so "Bip01 L Hand", "L_Hand" and
// "LHand" are one name, and "mixamorig:LeftHand" is "lefthand".
std::string normalise_name(std::string_view name) {
  std::string lower;
  lower.reserve(name.size());
  for (char c : name) lower.push_back(c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c);
  constexpr std::string_view kPrefixes[] = {"mixamorig:", "mixamorig_",  "bip01 ",
                                            "bip001 ",    "character1_", "armature|"};
  std::string_view view = lower;
  for (std::string_view p : kPrefixes) {
    if (view.starts_with(p)) {
      view.remove_prefix(p.size());
      break;
    }
  }
  std::string out;
  for (char c : view) {
    if (c != ' ' && c != '_' && c != '-' && c != '.') out.push_back(c);
  }
  return out;
}

struct Candidates {
  body::Joint joint;
  std::vector<std::string_view> names;  // first present wins
};

// Right-side names mirror the left ones. "L Calf" is 3ds Max Biped's shin.
const std::vector<Candidates>& candidates() {
  static const std::vector<Candidates> kCandidates = {
      {body::Joint::head, {"Head"}},
      {body::Joint::torso, {"Chest", "Spine1", "Spine2", "UpperChest", "Spine", "Hips"}},
      {body::Joint::left_hand, {"LeftHand", "LeftWrist", "l_wrist", "LHand", "L_Hand"}},
      {body::Joint::right_hand, {"RightHand", "RightWrist", "r_wrist", "RHand", "R_Hand"}},
      {body::Joint::left_elbow, {"LeftForeArm", "LeftElbow", "LeftLowerArm", "l_elbow", "LForeArm"}},
      {body::Joint::right_elbow, {"RightForeArm", "RightElbow", "RightLowerArm", "r_elbow", "RForeArm"}},
      {body::Joint::left_knee,
       {"LeftLeg", "LeftKnee", "LeftLowerLeg", "LeftShin", "l_knee", "LShin", "LCalf"}},
      {body::Joint::right_knee,
       {"RightLeg", "RightKnee", "RightLowerLeg", "RightShin", "r_knee", "RShin", "RCalf"}},
      {body::Joint::left_foot, {"LeftFoot", "LeftAnkle", "l_ankle", "LFoot"}},
      {body::Joint::right_foot, {"RightFoot", "RightAnkle", "r_ankle", "RFoot"}},
  };
  return kCandidates;
}

glm::quat channel_rotation(BvhChannel c, float degrees) {
  const float a = glm::radians(degrees);
  switch (c) {
    case BvhChannel::x_rotation:
      return glm::angleAxis(a, glm::vec3(1.0f, 0.0f, 0.0f));
    case BvhChannel::y_rotation:
      return glm::angleAxis(a, glm::vec3(0.0f, 1.0f, 0.0f));
    case BvhChannel::z_rotation:
      return glm::angleAxis(a, glm::vec3(0.0f, 0.0f, 1.0f));
    default:
      return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  }
}

bool is_position(BvhChannel c) {
  return c == BvhChannel::x_position || c == BvhChannel::y_position || c == BvhChannel::z_position;
}

std::string fmt(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, 4);
  return ec == std::errc() ? std::string(buf, end) : std::string("?");
}

}  // namespace

std::string_view bvh_channel_name(BvhChannel c) { return kChannelNames[static_cast<int>(c)]; }

Expected<RawBvh> parse_bvh(std::string_view text, std::string_view source) {
  if (text.size() > kMaxBvhFileBytes) {
    return fail(std::string(source) + ": " + std::to_string(text.size()) + " bytes is over the limit of " +
                std::to_string(kMaxBvhFileBytes) + " for a BVH file");
  }
  return Parser(text, source).run();
}

Expected<float> infer_bvh_unit_scale(float rest_height, std::string_view source) {
  struct Band {
    float low, high, scale;
  };
  // The cgspeed band reaches 35, not 25: the CMU conversion's T-pose measures
  // about 27 units from toe to head end (legs ~16, spine and head ~11).
  // Centimetres come before inches, so a height of exactly 100 reads as 1 m.
  constexpr Band kBands[] = {
      {1.0f, 2.5f, 1.0f},         // metres
      {10.0f, 35.0f, 0.056444f},  // CMU cgspeed units
      {100.0f, 250.0f, 0.01f},    // centimetres
      {40.0f, 100.0f, 0.0254f},   // inches
  };
  for (const Band& b : kBands) {
    if (rest_height >= b.low && rest_height <= b.high) return b.scale;
  }
  return fail(std::string(source) + ": cannot tell the units from the rest pose height of " +
              fmt(rest_height) +
              " file units (metres 1-2.5, cgspeed 10-35, inches 40-100, centimetres 100-250); give the "
              "metres per file unit with --unit-scale");
}

Expected<BvhClip> BvhClip::build(const RawBvh& raw, const BvhOptions& options) {
  const std::string& src = raw.source;
  const std::size_t n = raw.joints.size();
  if (n == 0) return fail(src + ": the skeleton has no joints");
  if (n > static_cast<std::size_t>(kMaxBvhJoints)) {
    return fail(src + ": " + std::to_string(n) + " joints is over the limit of " +
                std::to_string(kMaxBvhJoints));
  }
  BvhClip clip;
  clip.source_ = src;
  clip.joints_.reserve(n);
  clip.names_.reserve(n);
  int values_per_frame = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const RawBvhJoint& rj = raw.joints[i];
    const std::string where = src + ":" + std::to_string(rj.line) + ": joint " + rj.name;
    if (i == 0 && rj.parent != -1) return fail(where + ": the first joint must be the root (parent -1)");
    if (i > 0 && (rj.parent < 0 || static_cast<std::size_t>(rj.parent) >= i)) {
      return fail(where + ": parent " + std::to_string(rj.parent) +
                  " is not an earlier joint (one root, parents before children)");
    }
    if (i > 0 && raw.joints[static_cast<std::size_t>(rj.parent)].end_site) {
      return fail(where + ": its parent is an End Site");
    }
    if (rj.channels.size() > static_cast<std::size_t>(kMaxBvhChannelsPerJoint)) {
      return fail(where + ": " + std::to_string(rj.channels.size()) + " channels, at most " +
                  std::to_string(kMaxBvhChannelsPerJoint));
    }
    if (rj.end_site && !rj.channels.empty()) return fail(where + ": an End Site has no channels");
    if (!std::isfinite(rj.offset.x) || !std::isfinite(rj.offset.y) || !std::isfinite(rj.offset.z)) {
      return fail(where + ": the offset is not finite");
    }
    Joint j;
    j.parent = rj.parent;
    j.offset = rj.offset;
    j.first_value = values_per_frame;
    j.channel_count = static_cast<int>(rj.channels.size());
    for (std::size_t c = 0; c < rj.channels.size(); ++c) {
      if (static_cast<int>(rj.channels[c]) > static_cast<int>(BvhChannel::z_rotation)) {
        return fail(where + ": channel " + std::to_string(c) + " is not a BVH channel");
      }
      j.channels[c] = rj.channels[c];
    }
    values_per_frame += j.channel_count;
    clip.joints_.push_back(j);
    clip.names_.push_back(rj.name);
  }
  if (raw.frame_count < 1) return fail(src + ": the clip has no frames");
  if (raw.frame_count > kMaxBvhFrames) {
    return fail(src + ": " + std::to_string(raw.frame_count) + " frames is over the limit of " +
                std::to_string(kMaxBvhFrames));
  }
  if (!(std::isfinite(raw.frame_time_s) && raw.frame_time_s > 0.0 && raw.frame_time_s <= kMaxBvhFrameTimeS)) {
    return fail(src + ": frame time " + fmt(raw.frame_time_s) + " s is not in (0, 1]");
  }
  const std::size_t expected_values =
      static_cast<std::size_t>(raw.frame_count) * static_cast<std::size_t>(values_per_frame);
  if (raw.values.size() != expected_values) {
    return fail(src + ": " + std::to_string(raw.values.size()) + " values for " +
                std::to_string(raw.frame_count) + " frames of " + std::to_string(values_per_frame) +
                " channels (expected " + std::to_string(expected_values) + ")");
  }
  for (std::size_t k = 0; k < raw.values.size(); ++k) {
    if (!std::isfinite(raw.values[k])) {
      return fail(src + ": frame " + std::to_string(k / static_cast<std::size_t>(values_per_frame)) +
                  " holds a value that is not finite");
    }
  }

  // Units: the rest pose is the offsets alone.
  float scale = options.unit_scale;
  if (!std::isfinite(scale) || scale < 0.0f) {
    return fail(src + ": unit scale " + fmt(scale) + " must be a positive number of metres per file unit");
  }
  if (scale == 0.0f) {
    std::vector<glm::vec3> rest(n);
    float low = std::numeric_limits<float>::max();
    float high = std::numeric_limits<float>::lowest();
    for (std::size_t i = 0; i < n; ++i) {
      const Joint& j = clip.joints_[i];
      rest[i] = j.parent < 0 ? j.offset : rest[static_cast<std::size_t>(j.parent)] + j.offset;
      low = std::min(low, rest[i].y);
      high = std::max(high, rest[i].y);
    }
    auto inferred = infer_bvh_unit_scale(high - low, src);
    if (!inferred) return inferred.error();
    scale = *inferred;
  }
  clip.unit_scale_ = scale;
  for (Joint& j : clip.joints_) j.offset *= scale;
  clip.values_ = raw.values;
  for (int f = 0; f < raw.frame_count; ++f) {
    float* v = clip.values_.data() + static_cast<std::size_t>(f) * static_cast<std::size_t>(values_per_frame);
    for (const Joint& j : clip.joints_) {
      for (int c = 0; c < j.channel_count; ++c) {
        if (is_position(j.channels[static_cast<std::size_t>(c)])) v[j.first_value + c] *= scale;
      }
    }
  }
  clip.frame_count_ = raw.frame_count;
  clip.frame_time_s_ = raw.frame_time_s;
  clip.values_per_frame_ = values_per_frame;

  // Body joint mapping by name.
  std::vector<std::string> normal(n);
  for (std::size_t i = 0; i < n; ++i) normal[i] = normalise_name(raw.joints[i].name);
  clip.mapping_.fill(-1);
  for (const Candidates& c : candidates()) {
    int found = -1;
    for (std::string_view name : c.names) {
      const std::string want = normalise_name(name);
      for (std::size_t i = 0; i < n && found < 0; ++i) {
        if (!raw.joints[i].end_site && normal[i] == want) found = static_cast<int>(i);
      }
      if (found >= 0) break;
    }
    clip.mapping_[static_cast<std::size_t>(c.joint)] = found;
  }
  const auto missing = clip.unmapped();
  if (!missing.empty()) {
    std::string names;
    for (body::Joint m : missing) names += (names.empty() ? "" : ", ") + std::string(body::joint_name(m));
    log_warn("acquire", src + ": no BVH joint for " + names + " (they get confidence 0)");
  }
  return clip;
}

void BvhClip::pose(int frame, std::span<glm::quat> rotation, std::span<glm::vec3> position) const {
  RHP_ASSERT(frame >= 0 && frame < frame_count_, "BvhClip: frame out of range");
  RHP_ASSERT(rotation.size() == joints_.size() && position.size() == joints_.size(),
             "BvhClip::pose: spans must hold every joint");
  const float* values =
      values_.data() + static_cast<std::size_t>(frame) * static_cast<std::size_t>(values_per_frame_);
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const Joint& j = joints_[i];
    glm::vec3 t = j.offset;
    glm::quat r(1.0f, 0.0f, 0.0f, 0.0f);
    // Channels compose in the order listed: "Zrotation Xrotation Yrotation" is Rz·Rx·Ry.
    for (int c = 0; c < j.channel_count; ++c) {
      const BvhChannel ch = j.channels[static_cast<std::size_t>(c)];
      const float v = values[j.first_value + c];
      switch (ch) {
        case BvhChannel::x_position:
          t.x += v;
          break;
        case BvhChannel::y_position:
          t.y += v;
          break;
        case BvhChannel::z_position:
          t.z += v;
          break;
        default:
          r = r * channel_rotation(ch, v);
          break;
      }
    }
    if (j.parent < 0) {
      rotation[i] = r;
      position[i] = t;
    } else {
      const auto p = static_cast<std::size_t>(j.parent);
      position[i] = position[p] + rotation[p] * t;
      rotation[i] = rotation[p] * r;
    }
  }
}

void BvhClip::joint_positions(int frame, std::span<glm::vec3> out) const {
  RHP_ASSERT(out.size() == joints_.size(), "BvhClip::joint_positions: out must hold joint_count() positions");
  std::array<glm::quat, kMaxBvhJoints> rotation;
  pose(frame, std::span<glm::quat>(rotation.data(), joints_.size()), out);
}

body::BodyFrame BvhClip::body_frame(int frame) const {
  std::array<glm::quat, kMaxBvhJoints> rotation;
  std::array<glm::vec3, kMaxBvhJoints> position;
  pose(frame, std::span<glm::quat>(rotation.data(), joints_.size()),
       std::span<glm::vec3>(position.data(), joints_.size()));
  body::BodyFrame out;
  out.timestamp_us = std::llround(static_cast<double>(frame) * frame_time_s_ * 1e6);
  for (int b = 0; b < body::kJointCount; ++b) {
    const int src = mapping_[static_cast<std::size_t>(b)];
    if (src < 0) continue;
    out.joints[static_cast<std::size_t>(b)].position = position[static_cast<std::size_t>(src)];
    out.joints[static_cast<std::size_t>(b)].confidence = 1.0f;
  }
  const int head = mapping_[static_cast<std::size_t>(body::Joint::head)];
  if (head >= 0) {
    out.facing = glm::normalize(rotation[static_cast<std::size_t>(head)] * glm::vec3(0.0f, 0.0f, 1.0f));
    out.facing_confidence = 1.0f;
  }
  return out;
}

std::optional<int> BvhClip::mapped(body::Joint j) const {
  const int m = mapping_[static_cast<std::size_t>(j)];
  if (m < 0) return std::nullopt;
  return m;
}

std::vector<body::Joint> BvhClip::unmapped() const {
  std::vector<body::Joint> out;
  for (int b = 0; b < body::kJointCount; ++b) {
    if (mapping_[static_cast<std::size_t>(b)] < 0) out.push_back(static_cast<body::Joint>(b));
  }
  return out;
}

Expected<BvhClip> load_bvh(const std::string& path, const BvhOptions& options) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return fail(path + ": cannot read the BVH file (" + ec.message() + ")");
  if (size > kMaxBvhFileBytes) {
    return fail(path + ": " + std::to_string(size) + " bytes is over the limit of " +
                std::to_string(kMaxBvhFileBytes) + " for a BVH file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path + ": cannot open the BVH file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return fail(path + ": error while reading the BVH file");
  auto raw = parse_bvh(text, path);
  if (!raw) return raw.error();
  return BvhClip::build(*raw, options);
}

BvhSource::BvhSource(BvhClip clip, std::function<std::int64_t()> clock_us, bool loop)
    : clip_(std::move(clip)), clock_us_(std::move(clock_us)), loop_(loop) {
  RHP_ASSERT(static_cast<bool>(clock_us_), "BvhSource needs a clock");
}

Status BvhSource::poll(std::vector<body::BodyFrame>& out) {
  if (finished_) return {};
  const std::int64_t now = clock_us_();
  if (!started_) {
    started_ = true;
    start_us_ = now;
  }
  const double frame_us = clip_.frame_time_s() * 1e6;
  const std::int64_t elapsed = now - start_us_;
  if (elapsed < 0) return {};  // a clock that stepped back releases nothing until it catches up
  // Frame k is due at start + llround(k × frame time); find the last due frame
  // with the same rounding the timestamps use, so boundaries agree exactly.
  auto frame_at = [&](std::int64_t k) { return std::llround(static_cast<double>(k) * frame_us); };
  auto last = static_cast<std::int64_t>(std::floor(static_cast<double>(elapsed) / frame_us));
  while (frame_at(last + 1) <= elapsed) ++last;
  while (last > 0 && frame_at(last) > elapsed) --last;
  std::int64_t due = last + 1;  // frames [0, due) are due
  const std::int64_t count = clip_.frame_count();
  if (!loop_) due = std::min(due, count);
  if (due - next_frame_ > kMaxFramesPerPoll) next_frame_ = due - kMaxFramesPerPoll;
  for (std::int64_t k = next_frame_; k < due; ++k) {
    body::BodyFrame f = clip_.body_frame(static_cast<int>(k % count));
    f.timestamp_us = start_us_ + frame_at(k);
    out.push_back(f);
  }
  next_frame_ = std::max(next_frame_, due);
  if (!loop_ && next_frame_ >= count) {
    finished_ = true;
    log_info("acquire", name() + ": end of clip after " + std::to_string(count) + " frames");
  }
  return {};
}

}  // namespace rhp::acquire
