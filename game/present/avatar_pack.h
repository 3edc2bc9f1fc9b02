// game::present — avatar packs: a folder with a manifest (avatar.json), a
// figure (.glb/.vrm/.gltf) and optionally the pack's own motion model. Packs
// come from users, so they are untrusted: a bad pack is refused with every
// problem named (file and place), and the site goes on with the `human` pack.
// The manifest's format is documented in assets/avatars/README.md and
// assets/avatars/avatar.schema.json.
#pragma once

#include <cstddef>
#include <glm/vec3.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rhp/behavior/behavior_model.h"
#include "rhp/core/expected.h"
#include "rhp/figure/figure.h"
#include "rhp/figure/humanoid_map.h"
#include "rhp/figure/retarget.h"
#include "rhp/motion/motion_model.h"

namespace game::present {

inline constexpr std::size_t kMaxManifestBytes = 64u << 10;
// How far a speaking avatar's jaw opens at full voice ("mouth": {"jaw_open_degrees"}),
// when the manifest does not say, and the most a manifest may ask for (past it
// the lower face folds into the neck).
inline constexpr float kDefaultJawOpenDegrees = 20.0f;
inline constexpr float kMaxJawOpenDegrees = 60.0f;

// A humanoid plays the shared humanoid motion model unless it brings its own,
// and must map the 15 required bones; a creature maps what it has and brings
// its own motion model (a fish's fins are its arms).
enum class FigureKind : std::uint8_t { humanoid, creature };

struct PackManifest {
  std::string source;  // path of avatar.json, for messages
  std::string name;
  FigureKind kind = FigureKind::humanoid;
  std::string figure;        // file name inside the pack folder
  std::string motion_model;  // file name inside the pack folder; empty: the shared humanoid model
  std::vector<std::pair<std::string, std::string>> bones;  // VRM bone → joint; empty: VRM extension or names
  std::string licence;
  std::string author;
  glm::vec3 display_colour{0.5f};
  float jaw_open_degrees = kDefaultJawOpenDegrees;  // "mouth": {"jaw_open_degrees"}, 0..kMaxJawOpenDegrees
};

// Reads a manifest, checking each member on its own so that every problem is
// reported, not only the first: "<source>: /display_colour: must be \"#rrggbb\"".
// Returns the problems; `out` is complete only when there are none.
std::vector<std::string> parse_manifest(std::string_view text, std::string_view source, PackManifest& out);

// What every pack of a site is checked against.
struct PackContext {
  const rhp::behavior::BehaviorModel* behavior = nullptr;
  std::shared_ptr<const rhp::motion::MotionModel> humanoid_motion;  // the shared one
};

struct AvatarPack {
  PackManifest manifest;
  std::string folder;
  std::shared_ptr<const rhp::figure::Figure> figure;
  rhp::figure::HumanoidMap map;
  std::shared_ptr<const rhp::motion::MotionModel> motion;
  rhp::figure::RetargetOptions retarget;
  std::size_t figure_bytes = 0;
};

// The outcome of checking a pack or a bare figure: every problem, and what
// was found (mapped bones, counts) for `rhp pack check`.
struct PackReport {
  std::vector<std::string> problems;
  std::vector<std::string> notes;
  std::optional<AvatarPack> pack;  // only when there are no problems
};

// Checks and loads the pack in `folder`.
PackReport check_pack(const std::string& folder, const PackContext& context);
// A bare .glb / .vrm / .gltf as a humanoid: which bones it mapped and which it could not.
PackReport check_figure_file(const std::string& path);
// check_pack as a value or one error listing every problem.
rhp::Expected<AvatarPack> load_pack(const std::string& folder, const PackContext& context);

// The packs a site has, by name. Every folder of the avatars directory is
// tried; bad packs are reported and left out, and a name the site lacks
// resolves to `human`.
class PackLibrary {
 public:
  // `human` must load: it is everyone's fallback.
  static rhp::Expected<PackLibrary> load(const std::string& avatars_dir, const PackContext& context);

  // The pack a participant appears as here: the site's override when it has
  // one, else what the participant declared, else `human`. `note`, when given,
  // says why a fallback was taken.
  const AvatarPack& resolve(std::string_view declared, std::string_view site_override = {},
                            std::string* note = nullptr) const;
  const AvatarPack* find(std::string_view name) const;
  // Problems of packs left out, one string per problem.
  const std::vector<std::string>& refused() const { return refused_; }
  std::vector<std::string> names() const;

 private:
  std::map<std::string, AvatarPack, std::less<>> packs_;
  std::vector<std::string> refused_;
};

}  // namespace game::present
