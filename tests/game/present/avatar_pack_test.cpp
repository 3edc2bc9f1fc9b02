#include "game/present/avatar_pack.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../../rhp/figure/test_support.h"
#include "game/present/avatar_presenter.h"
#include "rhp/body/humanoid.h"

namespace game::present {
namespace {

namespace fs = std::filesystem;
using rhp::body::Bone;

// A node-only humanoid whose joints carry the VRM bone names, at the normalised
// skeleton's rest offsets (so name mapping finds every bone).
std::vector<std::uint8_t> humanoid_glb(bool drop_left_hand = false) {
  rhp::figure::test::GltfDoc d;
  d.bin.assign(4, 0);
  const auto& skeleton = rhp::body::Skeleton::default_humanoid();
  nlohmann::json nodes = nlohmann::json::array();
  std::vector<int> node_of(rhp::body::kBoneCount, -1);
  for (int b = 0; b < rhp::body::kBoneCount; ++b) {
    const Bone bone = static_cast<Bone>(b);
    if (drop_left_hand && bone == Bone::left_hand) break;  // and every bone after it
    const auto& t = skeleton.rest_offset[static_cast<std::size_t>(b)];
    node_of[b] = static_cast<int>(nodes.size());
    nodes.push_back({{"name", std::string(rhp::body::vrm_name(bone))}, {"translation", {t.x, t.y, t.z}}});
    if (auto p = rhp::body::parent(bone))
      nodes[static_cast<std::size_t>(node_of[rhp::body::index(*p)])]["children"].push_back(node_of[b]);
  }
  d.json["nodes"] = nodes;
  d.json["scenes"] = {{{"nodes", {0}}}};
  d.json["scene"] = 0;
  return d.glb();
}

std::string manifest(const std::string& name, const std::string& extra = "") {
  return R"({"format": "rhp.avatar", "version": 1, "name": ")" + name +
         R"(", "figure": "figure.glb", "licence": "CC0-1.0", "display_colour": "#ff8000")" + extra + "}";
}

class PackDir : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("rhp_pack_test_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string make_pack(const std::string& folder, const std::string& manifest,
                        const std::vector<std::uint8_t>& glb = humanoid_glb()) {
    const fs::path dir = root_ / folder;
    fs::create_directories(dir);
    std::ofstream(dir / "avatar.json") << manifest;
    std::ofstream out(dir / "figure.glb", std::ios::binary);
    out.write(reinterpret_cast<const char*>(glb.data()), static_cast<std::streamsize>(glb.size()));
    return dir.string();
  }

  fs::path root_;
};

bool mentions(const std::vector<std::string>& problems, const std::string& text) {
  for (const auto& p : problems)
    if (p.find(text) != std::string::npos) return true;
  return false;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

TEST(Manifest, ReadsEveryField) {
  PackManifest m;
  const auto problems =
      parse_manifest(R"({"format": "rhp.avatar", "version": 1, "name": "fish", "kind": "creature",
      "figure": "fish.glb", "motion_model": "motion.json", "bones": {"hips": "body", "leftUpperArm": "fin_L"},
      "licence": "CC0-1.0", "author": "me", "display_colour": "#FF8000"})",
                     "fish/avatar.json", m);
  ASSERT_TRUE(problems.empty()) << joined(problems);
  EXPECT_EQ(m.name, "fish");
  EXPECT_EQ(m.kind, FigureKind::creature);
  EXPECT_EQ(m.figure, "fish.glb");
  EXPECT_EQ(m.motion_model, "motion.json");
  ASSERT_EQ(m.bones.size(), 2u);
  EXPECT_EQ(m.bones[0].first, "hips");
  EXPECT_EQ(m.bones[0].second, "body");
  EXPECT_FLOAT_EQ(m.display_colour.r, 1.0f);
  EXPECT_NEAR(m.display_colour.g, 128.0f / 255.0f, 1e-6f);
  EXPECT_FLOAT_EQ(m.display_colour.b, 0.0f);
}

TEST(Manifest, ReportsEveryProblemNotOnlyTheFirst) {
  PackManifest m;
  const auto problems = parse_manifest(R"({"format": "rhp.avatar", "version": 1, "name": "Bad Name!",
      "figure": "../../etc/passwd.glb", "display_colour": "orange", "colour": 3, "kind": "ghost"})",
                                       "p/avatar.json", m);
  EXPECT_TRUE(mentions(problems, "p/avatar.json: /name: must be 1 to 64")) << joined(problems);
  EXPECT_TRUE(mentions(problems, "/figure: \"../../etc/passwd.glb\" may not leave the pack folder"))
      << joined(problems);
  EXPECT_TRUE(mentions(problems, "/display_colour: must be \"#rrggbb\", not \"orange\"")) << joined(problems);
  EXPECT_TRUE(mentions(problems, "missing \"licence\"")) << joined(problems);
  EXPECT_TRUE(mentions(problems, "colour")) << joined(problems);  // the unknown key
  EXPECT_TRUE(mentions(problems, "/kind: must be \"humanoid\" or \"creature\"")) << joined(problems);
  EXPECT_GE(problems.size(), 6u);
}

TEST(Manifest, RefusesAbsolutePathsWrongExtensionsAndAWrongFormat) {
  PackManifest m;
  auto problems =
      parse_manifest(manifest("a").replace(manifest("a").find("figure.glb"), 10, "/tmp/x.glb"), "a.json", m);
  EXPECT_TRUE(mentions(problems, "must be relative to the pack folder")) << joined(problems);
  problems =
      parse_manifest(manifest("a").replace(manifest("a").find("figure.glb"), 10, "figure.fbx"), "a.json", m);
  EXPECT_TRUE(mentions(problems, "must be a .glb, .vrm or .gltf file")) << joined(problems);
  problems = parse_manifest(R"({"format": "rhp.motion", "version": 1})", "a.json", m);
  EXPECT_TRUE(mentions(problems, "unknown format")) << joined(problems);
  problems = parse_manifest(R"({"format": "rhp.avatar", "version": 2})", "a.json", m);
  EXPECT_TRUE(mentions(problems, "unsupported version 2")) << joined(problems);
  problems = parse_manifest("{\"format\": ", "a.json", m);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("a.json: "), std::string::npos);
}

TEST(Manifest, ACreatureMustBringItsMotionModel) {
  PackManifest m;
  const auto problems = parse_manifest(manifest("fish", R"(, "kind": "creature")"), "fish.json", m);
  EXPECT_TRUE(mentions(problems, "a creature needs its own \"motion_model\"")) << joined(problems);
}

TEST_F(PackDir, AGoodPackLoadsAndMapsItsBonesByName) {
  const std::string dir = make_pack("alice", manifest("alice"));
  const PackReport report = check_pack(dir, {});
  ASSERT_TRUE(report.pack) << joined(report.problems);
  EXPECT_EQ(report.pack->map.source, "auto");
  EXPECT_TRUE(report.pack->map.complete());
  EXPECT_TRUE(mentions(report.notes, "55 mapped")) << joined(report.notes);
  EXPECT_TRUE(mentions(report.notes, "plays the shared humanoid motion model"));
}

TEST_F(PackDir, AHumanoidMissingRequiredBonesIsRefusedNamingThem) {
  const std::string dir = make_pack("nohands", manifest("nohands"), humanoid_glb(/*drop_left_hand=*/true));
  const PackReport report = check_pack(dir, {});
  EXPECT_FALSE(report.pack);
  EXPECT_TRUE(mentions(report.problems, "required humanoid bones not mapped: leftHand"))
      << joined(report.problems);
}

TEST_F(PackDir, ABoneMapNamingAMissingJointIsRefused) {
  const std::string dir = make_pack("mapped", manifest("mapped", R"(, "bones": {"hips": "pelvis"})"));
  const PackReport report = check_pack(dir, {});
  EXPECT_FALSE(report.pack);
  EXPECT_TRUE(mentions(report.problems, "pelvis")) << joined(report.problems);
}

TEST_F(PackDir, ACorruptFigureIsRefusedWithTheFileNamed) {
  const std::string dir =
      make_pack("broken", manifest("broken"), {'g', 'l', 'T', 'F', 2, 0, 0, 0, 99, 0, 0, 0});
  const PackReport report = check_pack(dir, {});
  EXPECT_FALSE(report.pack);
  ASSERT_FALSE(report.problems.empty());
  EXPECT_NE(report.problems[0].find("figure.glb"), std::string::npos) << report.problems[0];
  auto loaded = load_pack(dir, {});
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find("refused"), std::string::npos);
}

TEST_F(PackDir, LibraryLeavesBadPacksOutAndFallsBackToHuman) {
  make_pack("human", manifest("human"));
  make_pack("robot", manifest("robot"));
  make_pack("ghost", manifest("ghost", R"(, "author": 5)"));
  auto library = PackLibrary::load(root_.string(), {});
  ASSERT_TRUE(library.ok()) << library.error().message;
  EXPECT_EQ(library.value().names(), (std::vector<std::string>{"human", "robot"}));
  EXPECT_TRUE(mentions(library.value().refused(), "ghost")) << joined(library.value().refused());
  std::string note;
  EXPECT_EQ(library.value().resolve("robot").manifest.name, "robot");
  EXPECT_EQ(library.value().resolve("fish", {}, &note).manifest.name, "human");
  EXPECT_NE(note.find("no pack \"fish\""), std::string::npos) << note;
  // A site that shows everyone as robots.
  EXPECT_EQ(library.value().resolve("human", "robot").manifest.name, "robot");
}

TEST_F(PackDir, LibraryWithoutAHumanPackIsAnError) {
  make_pack("robot", manifest("robot"));
  auto library = PackLibrary::load(root_.string(), {});
  ASSERT_FALSE(library.ok());
  EXPECT_NE(library.error().message.find("\"human\" did not load"), std::string::npos);
}

TEST_F(PackDir, PresenterPlaysPlannerEventsOnThePacksFigure) {
  const std::string assets = std::string(RHP_SOURCE_DIR) + "/assets";
  auto behavior = rhp::behavior::load_behavior_model(assets + "/behavior/default.json");
  ASSERT_TRUE(behavior.ok()) << behavior.error().message;
  auto motion = rhp::motion::load_motion_model(assets + "/motion/humanoid.json", behavior.value());
  ASSERT_TRUE(motion.ok()) << motion.error().message;
  PackContext context{&behavior.value(),
                      std::make_shared<const rhp::motion::MotionModel>(std::move(motion).value())};

  const std::string dir = make_pack("alice", manifest("alice"));
  PackReport report = check_pack(dir, context);
  ASSERT_TRUE(report.pack) << joined(report.problems);
  auto presenter = AvatarPresenter::create(*report.pack);
  ASSERT_TRUE(presenter.ok()) << presenter.error().message;
  AvatarPresenter& p = presenter.value();
  const std::int32_t hand = report.pack->figure->find_joint("rightHand");
  const std::int32_t foot = report.pack->figure->find_joint("leftFoot");
  const glm::vec3 hand_before(p.joint_models()[static_cast<std::size_t>(hand)][3]);
  const glm::vec3 foot_before(p.joint_models()[static_cast<std::size_t>(foot)][3]);

  rhp::behavior::ActionEvent e;
  e.tick = 1;
  e.action = *behavior.value().find("hands_up");
  e.phase = rhp::behavior::Phase::outward;
  e.parts = behavior.value().action(e.action).parts;
  e.duration_ticks = 12;
  p.apply(e, {}, {});
  for (int t = 1; t <= 14; ++t) p.update(t);
  const glm::vec3 hand_after(p.joint_models()[static_cast<std::size_t>(hand)][3]);
  // Hands up: the right hand rises well above the head's rest height; the feet stay.
  EXPECT_GT(hand_after.y, 1.7f) << "hand at " << hand_after.y << ", was " << hand_before.y;
  EXPECT_LT(glm::distance(glm::vec3(p.joint_models()[static_cast<std::size_t>(foot)][3]), foot_before),
            1e-5f);
  // The palette is what skinning uses: joint model · inverse bind (identity here).
  EXPECT_EQ(p.palette()[static_cast<std::size_t>(hand)], p.joint_models()[static_cast<std::size_t>(hand)]);
}

}  // namespace
}  // namespace game::present
