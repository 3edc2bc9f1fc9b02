#include "rhp/figure/humanoid_map.h"

#include <cctype>
#include <optional>
#include <string_view>
#include <unordered_map>

namespace rhp::figure {
namespace {

using body::Bone;

enum class Side : std::uint8_t { none, left, right };

// What a name becomes once its side and decorations are taken off: "mixamorig:LeftForeArm"
// → (left, "forearm"), "f_index.01.L" → (left, "findex01"), "J_Bip_C_Hips" → (none, "hips").
struct ParsedName {
  Side side = Side::none;
  std::string core;
};

std::string lower(std::string_view s) {
  std::string out;
  for (char c : s) out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  return out;
}

bool is_upper(char c) { return std::isupper(static_cast<unsigned char>(c)) != 0; }
bool is_lower(char c) { return std::islower(static_cast<unsigned char>(c)) != 0; }

ParsedName parse(std::string_view name) {
  if (auto colon = name.rfind(':'); colon != std::string_view::npos) name.remove_prefix(colon + 1);
  std::vector<std::string> tokens;
  std::string cur;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) != 0) {
      cur.push_back(c);
    } else if (!cur.empty()) {
      tokens.push_back(cur);
      cur.clear();
    }
  }
  if (!cur.empty()) tokens.push_back(cur);
  // Exporter prefixes that carry no meaning: Mixamo without its colon, Rigify's
  // deform layer, 3ds Max Biped, VRoid's J_Bip_ and its C(entre) marker.
  static constexpr std::string_view kPrefixes[] = {"mixamorig", "def", "bip01", "bip001", "bip", "j", "c"};
  auto is_prefix = [](const std::string& t) {
    const std::string l = lower(t);
    for (std::string_view p : kPrefixes) {
      if (l == p) return true;
    }
    return false;
  };
  std::size_t first = 0;
  while (tokens.size() - first > 1 && is_prefix(tokens[first])) ++first;
  tokens.erase(tokens.begin(), tokens.begin() + static_cast<std::ptrdiff_t>(first));
  ParsedName out;
  auto side_of = [](const std::string& t) {
    const std::string l = lower(t);
    if (l == "l" || l == "left") return Side::left;
    if (l == "r" || l == "right") return Side::right;
    return Side::none;
  };
  if (tokens.size() > 1) {
    if (Side s = side_of(tokens.back()); s != Side::none) {
      out.side = s;
      tokens.pop_back();
    } else if (Side f = side_of(tokens.front()); f != Side::none) {
      out.side = f;
      tokens.erase(tokens.begin());
    }
  }
  std::string joined;
  for (const std::string& t : tokens) joined += t;
  if (out.side == Side::none) {
    const std::string l = lower(joined);
    if (l.starts_with("left") && l.size() > 4) {
      out.side = Side::left;
      joined.erase(0, 4);
    } else if (l.starts_with("right") && l.size() > 5) {
      out.side = Side::right;
      joined.erase(0, 5);
    } else if (l.size() > 4 && l.ends_with("left")) {
      out.side = Side::left;
      joined.erase(joined.size() - 4);
    } else if (l.size() > 5 && l.ends_with("right")) {
      out.side = Side::right;
      joined.erase(joined.size() - 5);
    } else if (joined.size() > 2 && (joined[0] == 'L' || joined[0] == 'R') && is_upper(joined[1])) {
      // CMU's LHipJoint, LThumb; "LUpperArm".
      out.side = joined[0] == 'L' ? Side::left : Side::right;
      joined.erase(0, 1);
    } else if (joined.size() > 2 && (joined.back() == 'L' || joined.back() == 'R') &&
               is_lower(joined[joined.size() - 2])) {
      // "UpperArmL".
      out.side = joined.back() == 'L' ? Side::left : Side::right;
      joined.pop_back();
    }
  }
  out.core = lower(joined);
  return out;
}

// A core name and the bones it may play, tried in order (Mixamo's Spine,
// Spine1, Spine2 are spine, chest, upper chest; CMU's LowerBack, Spine, Spine1
// are the same three one step earlier). Sided entries name the left bone.
struct Candidates {
  bool sided = false;
  std::array<Bone, 2> bones{};
  int count = 0;
};

Bone mirrored(Bone left) {
  const int i = body::index(left);
  if (left == Bone::left_eye) return Bone::right_eye;
  if (i >= body::index(Bone::left_upper_leg) && i <= body::index(Bone::left_toes))
    return static_cast<Bone>(i + 4);
  return static_cast<Bone>(i + body::index(Bone::right_shoulder) - body::index(Bone::left_shoulder));
}

const std::unordered_map<std::string, Candidates>& name_table() {
  static const std::unordered_map<std::string, Candidates> table = [] {
    std::unordered_map<std::string, Candidates> t;
    auto centre = [&t](std::initializer_list<const char*> names, Bone a,
                       std::optional<Bone> b = std::nullopt) {
      for (const char* n : names) t[n] = Candidates{false, {a, b.value_or(a)}, b ? 2 : 1};
    };
    auto sided = [&t](std::initializer_list<const char*> names, Bone left) {
      for (const char* n : names) t[n] = Candidates{true, {left, left}, 1};
    };
    centre({"hips", "pelvis", "hip"}, Bone::hips);
    centre({"lowerback"}, Bone::spine);
    centre({"spine"}, Bone::spine, Bone::chest);
    centre({"spine1", "spine01"}, Bone::chest, Bone::upper_chest);
    centre({"spine2", "spine02"}, Bone::upper_chest);
    centre({"chest"}, Bone::chest);
    centre({"upperchest"}, Bone::upper_chest);
    centre({"neck"}, Bone::neck);
    centre({"head"}, Bone::head);
    centre({"jaw"}, Bone::jaw);
    sided({"eye"}, Bone::left_eye);
    sided({"shoulder", "clavicle", "collar"}, Bone::left_shoulder);
    sided({"upperarm", "arm"}, Bone::left_upper_arm);
    sided({"lowerarm", "forearm", "elbow"}, Bone::left_lower_arm);
    sided({"hand", "wrist"}, Bone::left_hand);
    sided({"upperleg", "upleg", "thigh"}, Bone::left_upper_leg);
    sided({"lowerleg", "leg", "shin", "calf", "knee"}, Bone::left_lower_leg);
    sided({"foot", "ankle"}, Bone::left_foot);
    sided({"toes", "toe", "toebase"}, Bone::left_toes);
    struct Finger {
      std::initializer_list<const char*> names;
      Bone first;
      std::array<const char*, 3> vrm_segments;
    };
    const Finger fingers[] = {
        {{"thumb", "handthumb", "fthumb"}, Bone::left_thumb_metacarpal, {"metacarpal", "proximal", "distal"}},
        {{"index", "handindex", "findex"}, Bone::left_index_proximal, {"proximal", "intermediate", "distal"}},
        {{"middle", "handmiddle", "fmiddle"},
         Bone::left_middle_proximal,
         {"proximal", "intermediate", "distal"}},
        {{"ring", "handring", "fring"}, Bone::left_ring_proximal, {"proximal", "intermediate", "distal"}},
        {{"little", "pinky", "handpinky", "fpinky", "handlittle"},
         Bone::left_little_proximal,
         {"proximal", "intermediate", "distal"}},
    };
    for (const Finger& f : fingers) {
      for (int seg = 0; seg < 3; ++seg) {
        const Bone b = static_cast<Bone>(body::index(f.first) + seg);
        const std::string n = std::to_string(seg + 1);
        for (const char* base : f.names) {
          const std::string s(base);
          for (const std::string& suffix :
               {n, "0" + n, "00" + n, std::string(f.vrm_segments[static_cast<std::size_t>(seg)])})
            t[s + suffix] = Candidates{true, {b, b}, 1};
        }
      }
      // CMU's single-joint LThumb / LeftHandIndex without a number: the first segment.
      for (const char* base : f.names) t[base] = Candidates{true, {f.first, f.first}, 1};
    }
    return t;
  }();
  return table;
}

void finish(HumanoidMap& map) {
  map.missing_required.clear();
  for (int i = 0; i < body::kBoneCount; ++i) {
    const auto b = static_cast<Bone>(i);
    if (body::is_required(b) && map[b] == kNone) map.missing_required.push_back(b);
  }
}

std::size_t at(Bone b) { return static_cast<std::size_t>(body::index(b)); }

}  // namespace

HumanoidMap map_from_joint_names(const Figure& figure) {
  HumanoidMap map;
  map.source = "auto";
  const auto& table = name_table();
  const auto joints = figure.joints();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    ParsedName p = parse(joints[j].name);
    // VRM's own names ("leftUpperArm") parse to side + "upperarm" like the rest.
    auto it = table.find(p.core);
    if (it == table.end()) continue;
    const Candidates& c = it->second;
    if (c.sided != (p.side != Side::none)) continue;
    for (int k = 0; k < c.count; ++k) {
      Bone b = c.bones[static_cast<std::size_t>(k)];
      if (p.side == Side::right) b = mirrored(b);
      if (map.joint[at(b)] == kNone) {
        map.joint[at(b)] = static_cast<std::int32_t>(j);
        break;
      }
    }
  }
  finish(map);
  return map;
}

Expected<HumanoidMap> map_from_vrm(const Figure& figure) {
  HumanoidMap map;
  if (figure.vrm_version() == VrmVersion::none)
    return fail(figure.name() + ": the file has no VRM humanoid extension");
  const bool vrm0 = figure.vrm_version() == VrmVersion::vrm0;
  map.source = vrm0 ? "VRM 0.x" : "VRMC_vrm";
  map.vrm0_facing_minus_z = vrm0;
  for (const auto& [name, node] : figure.vrm_human_bones()) {
    const std::optional<Bone> b = body::bone_from_vrm_name(name);
    if (!b) return fail(figure.name() + ": unknown VRM humanoid bone \"" + name + "\"");
    const std::int32_t j = figure.joint_of_node(node);
    if (j == kNone) {
      return fail(figure.name() + ": VRM humanoid bone " + name + " is node " + std::to_string(node) +
                  ", which is not a joint of the skeleton");
    }
    map.joint[at(*b)] = j;
  }
  finish(map);
  return map;
}

Expected<HumanoidMap> map_from_names(const Figure& figure,
                                     std::span<const std::pair<std::string, std::string>> humanoid_to_joint) {
  HumanoidMap map;
  map.source = "manifest";
  std::vector<bool> used(figure.joints().size(), false);
  for (const auto& [bone_name, joint_name] : humanoid_to_joint) {
    const std::optional<Bone> b = body::bone_from_vrm_name(bone_name);
    if (!b) return fail("bone map: unknown humanoid bone \"" + bone_name + "\"");
    const std::int32_t j = figure.find_joint(joint_name);
    if (j == kNone) {
      return fail("bone map: " + bone_name + " names joint \"" + joint_name + "\", which " + figure.name() +
                  " does not have");
    }
    if (map.joint[at(*b)] != kNone) return fail("bone map: humanoid bone " + bone_name + " is given twice");
    if (used[static_cast<std::size_t>(j)])
      return fail("bone map: joint \"" + joint_name + "\" is given for two humanoid bones");
    used[static_cast<std::size_t>(j)] = true;
    map.joint[at(*b)] = j;
  }
  finish(map);
  return map;
}

Expected<HumanoidMap> map_humanoid(const Figure& figure) {
  if (figure.vrm_version() != VrmVersion::none) return map_from_vrm(figure);
  return map_from_joint_names(figure);
}

std::string missing_names(const HumanoidMap& map) {
  std::string out;
  for (Bone b : map.missing_required) {
    if (!out.empty()) out += ", ";
    out += body::vrm_name(b);
  }
  return out;
}

}  // namespace rhp::figure
