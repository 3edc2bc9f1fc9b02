#include "tools/packgen/figures.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "rhp/body/pose.h"
#include "rhp/figure/gltf_loader.h"
#include "rhp/figure/humanoid_map.h"

namespace rhp::packgen {
namespace {

using body::Bone;
using figure::Figure;

std::string source_dir() {
  const char* dir = std::getenv("RHP_SOURCE_DIR");
  return dir != nullptr ? dir : RHP_SOURCE_DIR;
}

std::string committed(Avatar a) {
  const std::string name(avatar_name(a));
  return source_dir() + "/assets/avatars/" + name + "/" + name + ".glb";
}

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Figure load(Avatar a) {
  Expected<Figure> f = figure::load_figure(committed(a));
  if (!f) ADD_FAILURE() << f.error().message;
  return f ? std::move(f).value() : Figure();
}

// Model-space rest transform of joint j (the joints come parent-first).
glm::mat4 rest_model(const Figure& f, std::int32_t j) {
  glm::mat4 m(1.0f);
  for (std::int32_t k = j; k != figure::kNoParent; k = f.joints()[static_cast<std::size_t>(k)].parent) {
    const figure::Joint& joint = f.joints()[static_cast<std::size_t>(k)];
    m = glm::translate(glm::mat4(1.0f), joint.translation) * glm::mat4_cast(joint.rotation) *
        glm::scale(glm::mat4(1.0f), joint.scale) * m;
  }
  return m;
}

glm::vec3 rest_position(const Figure& f, std::string_view joint) {
  const std::int32_t j = f.find_joint(joint);
  EXPECT_NE(j, figure::kNone) << "no joint " << joint;
  return j == figure::kNone ? glm::vec3(0.0f) : glm::vec3(rest_model(f, j)[3]);
}

std::size_t vertex_count(const Figure& f) {
  std::size_t n = 0;
  for (const auto& m : f.skinned_meshes()) n += m.positions.size();
  for (const auto& m : f.rigid_meshes()) n += m.positions.size();
  return n;
}

std::int32_t material(const Figure& f, std::string_view name) {
  for (std::size_t m = 0; m < f.materials().size(); ++m) {
    if (f.materials()[m].name == name) return static_cast<std::int32_t>(m);
  }
  ADD_FAILURE() << f.name() << " has no material " << name;
  return figure::kNone;
}

// Weights sum to 1, every influence names a joint, and inverse bind matrices
// undo the rest pose (so the bind pose draws the mesh where the file has it).
void expect_valid_skin(const Figure& f) {
  ASSERT_FALSE(f.skinned_meshes().empty());
  for (const auto& mesh : f.skinned_meshes()) {
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size()) << mesh.name;
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      const glm::vec4 w = mesh.weights[v];
      ASSERT_NEAR(w.x + w.y + w.z + w.w, 1.0f, 1e-6f) << mesh.name << " vertex " << v;
      for (std::size_t k = 0; k < figure::kMaxInfluences; ++k) {
        ASSERT_LT(mesh.joints[v][k], f.joints().size());
        ASSERT_GE(w[static_cast<glm::length_t>(k)], 0.0f);
      }
    }
  }
  for (std::size_t j = 0; j < f.joints().size(); ++j) {
    const glm::mat4 m = f.joints()[j].inverse_bind * rest_model(f, static_cast<std::int32_t>(j));
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) EXPECT_NEAR(m[c][r], c == r ? 1.0f : 0.0f, 1e-5f) << f.joints()[j].name;
    }
  }
}

// True when some vertex of `f` is weighted between joints a and b, neither above 90 %.
bool blends(const Figure& f, std::string_view a, std::string_view b) {
  const std::int32_t ja = f.find_joint(a), jb = f.find_joint(b);
  for (const auto& mesh : f.skinned_meshes()) {
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      float wa = 0.0f, wb = 0.0f;
      for (std::size_t k = 0; k < figure::kMaxInfluences; ++k) {
        const float w = mesh.weights[v][static_cast<glm::length_t>(k)];
        if (mesh.joints[v][k] == ja) wa += w;
        if (mesh.joints[v][k] == jb) wb += w;
      }
      if (wa > 0.1f && wb > 0.1f) return true;
    }
  }
  return false;
}

float lowest_y(const Figure& f) {
  float y = 1e9f;
  for (const auto& m : f.skinned_meshes())
    for (const glm::vec3& p : m.positions) y = std::min(y, p.y);
  for (const auto& m : f.rigid_meshes()) {
    const glm::mat4 at = m.joint == figure::kNone ? glm::mat4(1.0f) : rest_model(f, m.joint);
    for (const glm::vec3& p : m.positions) y = std::min(y, (at * glm::vec4(p, 1.0f)).y);
  }
  return y;
}

TEST(Packgen, RegeneratesTheCommittedFilesByteForByte) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("rhp-packgen-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const Status s = write_figures(dir.string());
  ASSERT_TRUE(s) << s.error().message;
  for (Avatar a : kAvatars) {
    const std::string name(avatar_name(a));
    const std::vector<std::uint8_t> made = read_bytes(dir / name / (name + ".glb"));
    const std::vector<std::uint8_t> kept = read_bytes(committed(a));
    ASSERT_FALSE(made.empty()) << name;
    EXPECT_TRUE(made == kept) << committed(a)
                              << " differs from the generator's output; run rhp-packgen assets/avatars "
                                 "(tools/packgen/README.md)";
    EXPECT_LT(made.size(), 1u << 20) << name;
  }
  std::filesystem::remove_all(dir);
}

TEST(Packgen, IsDeterministic) {
  for (Avatar a : kAvatars) {
    Expected<std::vector<std::uint8_t>> first = figure_glb(a), second = figure_glb(a);
    ASSERT_TRUE(first && second);
    EXPECT_TRUE(first.value() == second.value()) << avatar_name(a);
  }
}

TEST(Packgen, RefusesAnOutputFolderItCannotMake) {
  const Status s = write_figures("/proc/rhp-packgen-cannot-be-here");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("/proc/rhp-packgen-cannot-be-here/human"), std::string::npos)
      << s.error().message;
}

TEST(HumanFigure, MapsEveryVrmBoneByName) {
  const Figure f = load(Avatar::human);
  Expected<figure::HumanoidMap> map = figure::map_humanoid(f);
  ASSERT_TRUE(map);
  EXPECT_TRUE(map->complete()) << figure::missing_names(*map);
  for (int b = 0; b < body::kBoneCount; ++b) {
    const auto bone = static_cast<Bone>(b);
    ASSERT_NE((*map)[bone], figure::kNone) << body::vrm_name(bone);
    EXPECT_EQ(f.joints()[static_cast<std::size_t>((*map)[bone])].name, body::vrm_name(bone));
  }
}

TEST(HumanFigure, IsOneValidSkinWithBlendedElbowsKneesShouldersAndNeck) {
  const Figure f = load(Avatar::human);
  expect_valid_skin(f);
  EXPECT_TRUE(f.rigid_meshes().empty());
  std::set<std::string> names;
  for (const auto& m : f.skinned_meshes()) names.insert(m.name);
  EXPECT_EQ(names, std::set<std::string>{"human"});
  EXPECT_TRUE(blends(f, "leftUpperArm", "leftLowerArm"));
  EXPECT_TRUE(blends(f, "rightUpperArm", "rightLowerArm"));
  EXPECT_TRUE(blends(f, "leftUpperLeg", "leftLowerLeg"));
  EXPECT_TRUE(blends(f, "leftShoulder", "leftUpperArm"));
  EXPECT_TRUE(blends(f, "neck", "head"));
  EXPECT_TRUE(blends(f, "leftIndexProximal", "leftIndexIntermediate"));
  EXPECT_LT(vertex_count(f), 20000u);
}

TEST(HumanFigure, StandsInTPoseFacingPlusZAtTheDefaultProportions) {
  const Figure f = load(Avatar::human);
  const body::Skeleton& skeleton = body::Skeleton::default_humanoid();
  EXPECT_EQ(f.joints()[static_cast<std::size_t>(f.find_joint("hips"))].translation,
            skeleton.rest_offset[body::index(Bone::hips)]);
  const glm::vec3 left_hand = rest_position(f, "leftHand"), right_hand = rest_position(f, "rightHand");
  EXPECT_NEAR(left_hand.x, 0.68f, 1e-5f);  // left is +X, arms straight out
  EXPECT_NEAR(right_hand.x, -0.68f, 1e-5f);
  EXPECT_NEAR(left_hand.y, rest_position(f, "leftUpperArm").y, 1e-6f);
  EXPECT_GT(rest_position(f, "leftEye").z, rest_position(f, "head").z);  // faces +Z
  EXPECT_GT(rest_position(f, "leftToes").z, rest_position(f, "leftFoot").z);
  EXPECT_NEAR(lowest_y(f), 0.0f, 1e-4f);  // soles on the ground
}

TEST(HumanFigure, HasAChinOnTheJawHingedBelowTheEars) {
  const Figure f = load(Avatar::human);
  const std::int32_t jaw = f.find_joint("jaw");
  ASSERT_NE(jaw, figure::kNone);
  EXPECT_EQ(f.joints()[static_cast<std::size_t>(jaw)].parent, f.find_joint("head"));
  const glm::vec3 hinge = rest_position(f, "jaw");
  EXPECT_GT(hinge.y, rest_position(f, "head").y);
  EXPECT_LT(hinge.y, rest_position(f, "leftEye").y);
  // Skin moves with the jaw alone, all of it in front of and below the hinge
  // (the chin), so turning the jaw opens the mouth.
  const std::int32_t skin = material(f, "skin");
  std::size_t on_jaw = 0;
  for (const auto& m : f.skinned_meshes()) {
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
      if (m.joints[v][0] != jaw || m.weights[v].x != 1.0f) continue;
      EXPECT_EQ(m.material, skin);
      EXPECT_LT(m.positions[v].y, hinge.y);
      ++on_jaw;
    }
  }
  EXPECT_GT(on_jaw, 100u);
}

TEST(HumanFigure, HasWhiteEyesOnTheEyeJoints) {
  const Figure f = load(Avatar::human);
  const std::int32_t white = material(f, "eye_white");
  const std::int32_t left_eye = f.find_joint("leftEye");
  bool found = false;
  for (const auto& m : f.skinned_meshes()) {
    if (m.material != white) continue;
    found = true;
    EXPECT_GT(f.materials()[static_cast<std::size_t>(white)].base_color_factor.r, 0.9f);
    std::size_t on_left = 0;
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
      EXPECT_EQ(m.weights[v].x, 1.0f);
      if (m.joints[v][0] == left_eye) ++on_left;
    }
    EXPECT_EQ(on_left * 2, m.positions.size());  // half of the eye white is the left eye
  }
  EXPECT_TRUE(found);
  for (const char* name : {"skin", "shirt", "trousers", "shoes", "pupil"}) material(f, name);
}

TEST(RobotFigure, IsRigidAndMapsTheRequiredBonesFromMixamoNames) {
  const Figure f = load(Avatar::robot);
  EXPECT_TRUE(f.skinned_meshes().empty());
  ASSERT_FALSE(f.rigid_meshes().empty());
  for (const auto& m : f.rigid_meshes()) {
    EXPECT_NE(m.joint, figure::kNone) << m.name;
    EXPECT_EQ(m.normals.size(), m.positions.size()) << m.name;
  }
  const figure::HumanoidMap map = figure::map_from_joint_names(f);
  EXPECT_TRUE(map.complete()) << figure::missing_names(map);
  auto joint_of = [&](Bone b) {
    const std::int32_t j = map[b];
    return j == figure::kNone ? std::string("(none)") : f.joints()[static_cast<std::size_t>(j)].name;
  };
  EXPECT_EQ(joint_of(Bone::chest), "mixamorig:Spine1");
  EXPECT_EQ(joint_of(Bone::left_upper_arm), "mixamorig:LeftArm");
  EXPECT_EQ(joint_of(Bone::right_lower_arm), "mixamorig:RightForeArm");
  EXPECT_EQ(joint_of(Bone::left_lower_leg), "mixamorig:LeftLeg");
  EXPECT_EQ(joint_of(Bone::left_toes), "mixamorig:LeftToeBase");
  EXPECT_EQ(joint_of(Bone::left_index_proximal), "mixamorig:LeftHandIndex1");
  EXPECT_EQ(joint_of(Bone::right_thumb_distal), "mixamorig:RightHandThumb3");
  // Every robot joint plays some bone: no name the guesser does not know.
  std::set<std::int32_t> mapped(map.joint.begin(), map.joint.end());
  mapped.erase(figure::kNone);
  EXPECT_EQ(mapped.size(), f.joints().size());
  EXPECT_GT(rest_position(f, "mixamorig:LeftHand").x, 0.8f);  // long arms, left at +X
  EXPECT_LT(rest_position(f, "mixamorig:RightHand").x, -0.8f);
  EXPECT_NEAR(lowest_y(f), 0.0f, 1e-4f);
  EXPECT_LT(vertex_count(f), 20000u);
  for (const char* name : {"metal", "accent"}) material(f, name);
}

TEST(FishFigure, HasTheNamedJointsFinsOnTheirSidesAndFloats) {
  const Figure f = load(Avatar::fish);
  for (const char* name : {"root", "body", "body_front", "head", "tail", "tail_fin", "fin_L", "fin_L_tip",
                           "fin_R", "fin_R_tip", "eye_L", "eye_R", "brow_L", "brow_R", "jaw"}) {
    EXPECT_NE(f.find_joint(name), figure::kNone) << name;
  }
  EXPECT_EQ(f.joints().size(), 15u);
  EXPECT_EQ(rest_position(f, "root"), glm::vec3(0.0f));
  EXPECT_NEAR(rest_position(f, "body").y, 1.0f, 1e-6f);
  EXPECT_GT(rest_position(f, "fin_L").x, 0.0f);
  EXPECT_GT(rest_position(f, "fin_L_tip").x, rest_position(f, "fin_L").x);
  EXPECT_LT(rest_position(f, "fin_R").x, 0.0f);
  EXPECT_LT(rest_position(f, "fin_R_tip").x, rest_position(f, "fin_R").x);
  EXPECT_GT(rest_position(f, "eye_L").x, 0.0f);
  EXPECT_GT(rest_position(f, "brow_L").y, rest_position(f, "eye_L").y);
  EXPECT_GT(rest_position(f, "head").z, rest_position(f, "body").z);  // faces +Z
  EXPECT_LT(rest_position(f, "tail_fin").z, rest_position(f, "tail").z);
  expect_valid_skin(f);
  EXPECT_TRUE(blends(f, "body", "tail"));
  EXPECT_TRUE(blends(f, "fin_L", "fin_L_tip"));
  float z_lo = 1e9f, z_hi = -1e9f;
  for (const auto& m : f.skinned_meshes()) {
    for (const glm::vec3& p : m.positions) {
      z_lo = std::min(z_lo, p.z);
      z_hi = std::max(z_hi, p.z);
    }
  }
  EXPECT_NEAR(z_hi - z_lo, 0.6f, 0.06f);
  EXPECT_LT(vertex_count(f), 20000u);
}

TEST(FishFigure, HasWhiteEyesAndDarkBrowsOnTheirJoints) {
  const Figure f = load(Avatar::fish);
  const std::int32_t white = material(f, "eye_white");
  ASSERT_NE(white, figure::kNone);
  EXPECT_GT(f.materials()[static_cast<std::size_t>(white)].base_color_factor.g, 0.9f);
  const std::set<std::int32_t> eyes = {f.find_joint("eye_L"), f.find_joint("eye_R")};
  const std::int32_t brow = f.find_joint("brow_L");
  bool eye_found = false, brow_found = false;
  for (const auto& m : f.skinned_meshes()) {
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
      if (m.material == white) {
        eye_found = true;
        EXPECT_TRUE(eyes.count(m.joints[v][0]) == 1 && m.weights[v].x == 1.0f);
      }
      if (m.joints[v][0] == brow && m.weights[v].x == 1.0f) {
        brow_found = true;
        EXPECT_LT(f.materials()[static_cast<std::size_t>(m.material)].base_color_factor.r, 0.2f);
      }
    }
  }
  EXPECT_TRUE(eye_found);
  EXPECT_TRUE(brow_found);
}

TEST(FishFigure, TakesTheLeadsBoneMap) {
  const Figure f = load(Avatar::fish);
  const std::vector<std::pair<std::string, std::string>> bones = {{"hips", "body"},
                                                                  {"spine", "body_front"},
                                                                  {"head", "head"},
                                                                  {"leftUpperArm", "fin_L"},
                                                                  {"leftLowerArm", "fin_L_tip"},
                                                                  {"rightUpperArm", "fin_R"},
                                                                  {"rightLowerArm", "fin_R_tip"},
                                                                  {"leftEye", "eye_L"},
                                                                  {"rightEye", "eye_R"},
                                                                  {"jaw", "jaw"}};
  Expected<figure::HumanoidMap> map = figure::map_from_names(f, bones);
  ASSERT_TRUE(map) << map.error().message;
  EXPECT_EQ((*map)[Bone::left_upper_arm], f.find_joint("fin_L"));
  EXPECT_EQ((*map)[Bone::jaw], f.find_joint("jaw"));
}

}  // namespace
}  // namespace rhp::packgen
