#include "game/present/avatar_pack.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "rhp/figure/gltf_loader.h"
#include "rhp/json/json_reader.h"

namespace game::present {

namespace {

namespace fs = std::filesystem;
using rhp::json::Json;
using rhp::json::kOptional;
using rhp::json::kRequired;
using rhp::json::Reader;

constexpr std::string_view kFormat = "rhp.avatar";
constexpr std::int64_t kVersion = 1;
constexpr std::size_t kMaxNameLength = 64;
constexpr std::size_t kMaxTextLength = 256;
constexpr std::size_t kMaxBoneEntries = 128;

bool is_name_char(char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-'; }

// A file inside the pack folder: a plain relative name, no way out of it.
std::optional<std::string> bad_pack_path(const std::string& name) {
  if (name.empty()) return "is empty";
  if (name.size() > kMaxTextLength) return "is longer than " + std::to_string(kMaxTextLength) + " characters";
  if (name.find('\\') != std::string::npos || name.find(':') != std::string::npos)
    return "\"" + name + "\" must be a plain file name inside the pack folder";
  const fs::path p(name);
  if (p.is_absolute()) return "\"" + name + "\" must be relative to the pack folder";
  for (const auto& part : p) {
    if (part == "..") return "\"" + name + "\" may not leave the pack folder (\"..\")";
  }
  return std::nullopt;
}

std::optional<glm::vec3> parse_colour(const std::string& text) {
  if (text.size() != 7 || text[0] != '#') return std::nullopt;
  glm::vec3 c{0.0f};
  for (int i = 0; i < 3; ++i) {
    int v = 0;
    for (int k = 0; k < 2; ++k) {
      const char ch = text[static_cast<std::size_t>(1 + 2 * i + k)];
      int d = -1;
      if (ch >= '0' && ch <= '9') d = ch - '0';
      if (ch >= 'a' && ch <= 'f') d = ch - 'a' + 10;
      if (ch >= 'A' && ch <= 'F') d = ch - 'A' + 10;
      if (d < 0) return std::nullopt;
      v = v * 16 + d;
    }
    c[i] = static_cast<float>(v) / 255.0f;
  }
  return c;
}

// Runs one member's check with its own Reader so one problem does not hide the next.
template <typename Check>
void check_member(std::string_view source, std::vector<std::string>& problems, Check&& check) {
  Reader reader(source);
  if (!check(reader) && reader.failed()) problems.push_back(reader.error().message);
}

void read_bones(Reader& r, const Json& doc, PackManifest& out) {
  const Json* bones = r.member(doc, "bones", "", kOptional);
  if (bones == nullptr || !r.object(*bones, "/bones")) return;
  if (bones->size() > kMaxBoneEntries) {
    r.error_at("/bones", "has " + std::to_string(bones->size()) + " entries, more than " +
                             std::to_string(kMaxBoneEntries));
    return;
  }
  for (auto it = bones->begin(); it != bones->end(); ++it) {
    std::string joint;
    if (!r.string(it.value(), r.child("/bones", it.key()), joint)) return;
    out.bones.emplace_back(it.key(), joint);
  }
}

std::string number_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// A VRM mouth-open blend shape: 1.0's "aa" expression, 0.x's "A" clip. Only
// named: the figure keeps morph target names, not their deltas.
bool is_mouth_morph(const std::string& name) { return name == "aa" || name == "A" || name == "Fcl_MTH_A"; }

std::string size_text(std::size_t bytes) {
  if (bytes >= (1u << 20))
    return std::to_string(bytes >> 20) + "." + std::to_string((bytes % (1u << 20)) * 10 / (1u << 20)) +
           " MiB";
  return std::to_string((bytes + 1023) / 1024) + " KiB";
}

// Loads the figure file at `path` and maps its humanoid bones, adding problems and notes.
void load_figure_into(const std::string& path, FigureKind kind,
                      const std::vector<std::pair<std::string, std::string>>& bones, PackReport& report,
                      AvatarPack& pack) {
  std::error_code ec;
  const auto bytes = fs::file_size(path, ec);
  if (!ec) pack.figure_bytes = static_cast<std::size_t>(bytes);
  auto figure = rhp::figure::load_figure(path);
  if (!figure.ok()) {
    report.problems.push_back(figure.error().message);
    return;
  }
  const rhp::figure::Figure& f = figure.value();
  std::size_t vertices = 0;
  for (const auto& m : f.skinned_meshes()) vertices += m.positions.size();
  for (const auto& m : f.rigid_meshes()) vertices += m.positions.size();
  report.notes.push_back(path + ": " + std::to_string(f.joints().size()) + " joints, " +
                         std::to_string(f.skinned_meshes().size()) + " skinned and " +
                         std::to_string(f.rigid_meshes().size()) + " rigid meshes, " +
                         std::to_string(vertices) + " vertices, " + size_text(pack.figure_bytes));

  auto map = bones.empty() ? rhp::figure::map_humanoid(f) : rhp::figure::map_from_names(f, bones);
  if (!map.ok()) {
    report.problems.push_back(map.error().message);
    return;
  }
  std::string mapped;
  int mapped_count = 0;
  for (int b = 0; b < rhp::body::kBoneCount; ++b) {
    const std::int32_t j = map.value().joint[static_cast<std::size_t>(b)];
    if (j == rhp::figure::kNone) continue;
    mapped += (mapped.empty() ? "" : ", ") +
              std::string(rhp::body::vrm_name(static_cast<rhp::body::Bone>(b))) + "=" +
              f.joints()[static_cast<std::size_t>(j)].name;
    ++mapped_count;
  }
  report.notes.push_back(path + ": humanoid bones from " + map.value().source + ": " +
                         std::to_string(mapped_count) + " mapped: " + mapped);
  if (kind == FigureKind::humanoid && !map.value().complete())
    report.problems.push_back(
        path + ": required humanoid bones not mapped: " + rhp::figure::missing_names(map.value()));
  else if (!map.value().complete())
    report.notes.push_back(
        path + ": a creature; humanoid bones it does not have: " + rhp::figure::missing_names(map.value()));

  pack.retarget.align_limbs_to_t_pose = kind == FigureKind::humanoid;
  auto retargeter = rhp::figure::Retargeter::create(f, map.value(), pack.retarget);
  if (!retargeter.ok()) {
    report.problems.push_back(retargeter.error().message);
    return;
  }
  pack.map = std::move(map).value();
  pack.figure = std::make_shared<const rhp::figure::Figure>(std::move(figure).value());
}

}  // namespace

std::vector<std::string> parse_manifest(std::string_view text, std::string_view source, PackManifest& out) {
  std::vector<std::string> problems;
  out = PackManifest{};
  out.source = std::string(source);
  Json doc;
  if (auto syntax = rhp::json::parse(text, 8, doc)) {
    problems.push_back(std::string(source) + ": " + syntax->message);
    return problems;
  }
  {
    Reader r(source);
    std::int64_t version = 0;
    if (!r.object(doc, "") || !r.format_and_version(doc, kFormat, kVersion, version)) {
      problems.push_back(r.error().message);
      return problems;  // another format or version may be shaped differently
    }
  }
  check_member(source, problems, [&](Reader& r) {
    return r.only_keys(doc, "",
                       {"format", "version", "name", "kind", "figure", "motion_model", "bones", "licence",
                        "author", "display_colour", "mouth"});
  });
  check_member(source, problems, [&](Reader& r) {
    if (!r.string_member(doc, "name", "", out.name, kRequired)) return false;
    if (out.name.empty() || out.name.size() > kMaxNameLength ||
        !std::all_of(out.name.begin(), out.name.end(), is_name_char))
      return r.error_at("/name", "must be 1 to 64 of a-z, 0-9, '_' and '-' (it names the pack on the wire)");
    return true;
  });
  check_member(source, problems, [&](Reader& r) {
    std::string kind = "humanoid";
    if (!r.string_member(doc, "kind", "", kind, kOptional)) return false;
    if (kind == "humanoid")
      out.kind = FigureKind::humanoid;
    else if (kind == "creature")
      out.kind = FigureKind::creature;
    else
      return r.error_at("/kind", "must be \"humanoid\" or \"creature\", not \"" + kind + "\"");
    return true;
  });
  for (auto [key, field] : {std::pair<const char*, std::string*>{"figure", &out.figure},
                            std::pair<const char*, std::string*>{"motion_model", &out.motion_model}}) {
    check_member(source, problems, [&, key = key, field = field](Reader& r) {
      const bool required = std::string_view(key) == "figure";
      if (!r.string_member(doc, key, "", *field, required ? kRequired : kOptional)) return false;
      if (!required && doc.find(key) == doc.end()) return true;
      if (auto bad = bad_pack_path(*field)) return r.error_at(r.child("", key), *bad);
      if (required) {
        const std::string ext = fs::path(*field).extension().string();
        if (ext != ".glb" && ext != ".vrm" && ext != ".gltf")
          return r.error_at("/figure", "must be a .glb, .vrm or .gltf file, not \"" + *field + "\"");
      }
      return true;
    });
  }
  check_member(source, problems, [&](Reader& r) {
    read_bones(r, doc, out);
    return !r.failed();
  });
  check_member(source, problems, [&](Reader& r) {
    if (!r.string_member(doc, "licence", "", out.licence, kRequired)) return false;
    if (out.licence.empty() || out.licence.size() > kMaxTextLength)
      return r.error_at("/licence",
                        "must name the licence (an SPDX id such as \"CC-BY-4.0\"), at most 256 characters");
    return true;
  });
  check_member(source, problems, [&](Reader& r) {
    if (!r.string_member(doc, "author", "", out.author, kOptional)) return false;
    if (out.author.size() > kMaxTextLength) return r.error_at("/author", "is longer than 256 characters");
    return true;
  });
  check_member(source, problems, [&](Reader& r) {
    std::string colour;
    if (!r.string_member(doc, "display_colour", "", colour, kRequired)) return false;
    auto c = parse_colour(colour);
    if (!c) return r.error_at("/display_colour", "must be \"#rrggbb\", not \"" + colour + "\"");
    out.display_colour = *c;
    return true;
  });
  check_member(source, problems, [&](Reader& r) {
    const Json* mouth = r.member(doc, "mouth", "", kOptional);
    if (mouth == nullptr) return true;
    if (!r.only_keys(*mouth, "/mouth", {"jaw_open_degrees"})) return false;
    double degrees = kDefaultJawOpenDegrees;
    if (!r.number_member(*mouth, "jaw_open_degrees", "/mouth", degrees, kOptional)) return false;
    // NaN fails both comparisons, so it is refused too.
    if (!(degrees >= 0.0 && degrees <= static_cast<double>(kMaxJawOpenDegrees)))
      return r.error_at("/mouth/jaw_open_degrees",
                        "must be a number from 0 to " + number_text(kMaxJawOpenDegrees) +
                            " (degrees the jaw opens at full voice), not " + number_text(degrees));
    out.jaw_open_degrees = static_cast<float>(degrees);
    return true;
  });
  if (out.kind == FigureKind::creature && out.motion_model.empty())
    problems.push_back(std::string(source) +
                       ": /: a creature needs its own \"motion_model\" (the humanoid one moves human limbs)");
  return problems;
}

PackReport check_pack(const std::string& folder, const PackContext& context) {
  PackReport report;
  const std::string manifest_path = (fs::path(folder) / "avatar.json").string();
  std::string text;
  if (auto read = rhp::json::read_file(manifest_path, kMaxManifestBytes, "an avatar manifest", text);
      !read.ok()) {
    report.problems.push_back(read.error().message);
    return report;
  }
  AvatarPack pack;
  pack.folder = folder;
  report.problems = parse_manifest(text, manifest_path, pack.manifest);
  if (!report.problems.empty()) return report;
  const PackManifest& m = pack.manifest;
  const std::string dir_name = fs::path(folder).filename().string();
  if (!dir_name.empty() && dir_name != m.name)
    report.notes.push_back(manifest_path + ": the pack is named \"" + m.name + "\" in a folder named \"" +
                           dir_name + "\"; it is known by its manifest name");

  load_figure_into((fs::path(folder) / m.figure).string(), m.kind, m.bones, report, pack);
  if (pack.figure) {
    // A speaking avatar opens its mouth with the jaw bone (AvatarPresenter::set_mouth_open).
    if (pack.map[rhp::body::Bone::jaw] == rhp::figure::kNone)
      report.notes.push_back(manifest_path + ": no jaw bone mapped: the mouth does not move when speaking");
    // Not driven: the renderer draws no morph targets, so the jaw bone is the
    // only way the mouth opens. Said once, however many primitives carry it.
    std::string mouth_morph;
    auto find_mouth_morph = [&](const std::string& mesh, const rhp::figure::MorphTargets& targets) {
      for (const auto& name : targets.names)
        if (mouth_morph.empty() && is_mouth_morph(name))
          mouth_morph = "mesh \"" + mesh + "\" has \"" + name + "\"";
    };
    for (const auto& mesh : pack.figure->skinned_meshes()) find_mouth_morph(mesh.name, mesh.morph_targets);
    for (const auto& mesh : pack.figure->rigid_meshes()) find_mouth_morph(mesh.name, mesh.morph_targets);
    if (!mouth_morph.empty())
      report.notes.push_back(
          manifest_path + ": " + mouth_morph +
          ", a mouth-open blend shape (VRM \"aa\" / 0.x \"A\"); it is not driven (no morph "
          "rendering), the jaw bone is");
  }

  if (!m.motion_model.empty()) {
    if (context.behavior == nullptr) {
      report.problems.push_back(manifest_path + ": cannot check the motion model without a behavior model");
    } else {
      auto motion =
          rhp::motion::load_motion_model((fs::path(folder) / m.motion_model).string(), *context.behavior);
      if (motion.ok())
        pack.motion = std::make_shared<const rhp::motion::MotionModel>(std::move(motion).value());
      else
        report.problems.push_back(motion.error().message);
    }
  } else {
    pack.motion = context.humanoid_motion;
    report.notes.push_back(manifest_path + ": plays the shared humanoid motion model");
  }
  if (report.problems.empty()) report.pack = std::move(pack);
  return report;
}

PackReport check_figure_file(const std::string& path) {
  PackReport report;
  AvatarPack pack;
  pack.folder = fs::path(path).parent_path().string();
  load_figure_into(path, FigureKind::humanoid, {}, report, pack);
  if (report.problems.empty()) report.pack = std::move(pack);
  return report;
}

rhp::Expected<AvatarPack> load_pack(const std::string& folder, const PackContext& context) {
  PackReport report = check_pack(folder, context);
  if (report.pack) return std::move(*report.pack);
  std::string message = "avatar pack " + folder + " refused:";
  for (const auto& p : report.problems) message += "\n  " + p;
  return rhp::fail(message);
}

rhp::Expected<PackLibrary> PackLibrary::load(const std::string& avatars_dir, const PackContext& context) {
  PackLibrary library;
  std::error_code ec;
  std::vector<fs::path> folders;
  for (fs::directory_iterator it(avatars_dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_directory(ec)) folders.push_back(it->path());
  }
  if (ec) return rhp::fail(avatars_dir + ": cannot list the avatar packs: " + ec.message());
  std::sort(folders.begin(), folders.end());
  for (const auto& folder : folders) {
    PackReport report = check_pack(folder.string(), context);
    if (!report.pack) {
      library.refused_.insert(library.refused_.end(), report.problems.begin(), report.problems.end());
      continue;
    }
    const std::string name = report.pack->manifest.name;
    if (library.packs_.count(name) != 0) {
      library.refused_.push_back(folder.string() + ": another pack is already named \"" + name + "\"");
      continue;
    }
    library.packs_.emplace(name, std::move(*report.pack));
  }
  if (library.packs_.count("human") == 0) {
    std::string message = avatars_dir + ": the fallback pack \"human\" did not load";
    for (const auto& p : library.refused_) message += "\n  " + p;
    return rhp::fail(message);
  }
  return library;
}

const AvatarPack* PackLibrary::find(std::string_view name) const {
  auto it = packs_.find(name);
  return it == packs_.end() ? nullptr : &it->second;
}

const AvatarPack& PackLibrary::resolve(std::string_view declared, std::string_view site_override,
                                       std::string* note) const {
  if (!site_override.empty()) {
    if (const AvatarPack* p = find(site_override)) return *p;
    if (note) *note = "this site has no pack \"" + std::string(site_override) + "\"";
  }
  if (const AvatarPack* p = find(declared)) return *p;
  if (note && !declared.empty())
    *note = (note->empty() ? "" : *note + "; ") + "this site has no pack \"" + std::string(declared) +
            "\": showing \"human\"";
  return packs_.find("human")->second;
}

std::vector<std::string> PackLibrary::names() const {
  std::vector<std::string> out;
  for (const auto& [name, pack] : packs_) out.push_back(name);
  return out;
}

}  // namespace game::present
