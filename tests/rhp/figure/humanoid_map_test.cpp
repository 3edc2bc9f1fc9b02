#include "rhp/figure/humanoid_map.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "rhp/figure/gltf_loader.h"
#include "test_support.h"

namespace rhp::figure {
namespace {

using body::Bone;
using test::GltfDoc;

// A chain-of-nodes figure (no skin: every node is a joint) with these names;
// each name's parent is given by index (-1: a root).
GltfDoc named_figure(const std::vector<std::pair<std::string, int>>& joints) {
  GltfDoc d;
  d.bin.assign(4, 0);  // tinygltf refuses a GLB whose buffer is empty
  d.json["nodes"] = nlohmann::json::array();
  for (const auto& [name, parent] : joints) d.json["nodes"].push_back({{"name", name}});
  nlohmann::json roots = nlohmann::json::array();
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const int p = joints[i].second;
    if (p < 0)
      roots.push_back(i);
    else
      d.json["nodes"][static_cast<std::size_t>(p)]["children"].push_back(i);
  }
  d.json["scenes"] = {{{"nodes", roots}}};
  d.json["scene"] = 0;
  return d;
}

Figure load(const GltfDoc& d, const std::string& name = "test.glb") {
  auto f = load_figure_from_memory(d.glb(), name, "");
  EXPECT_TRUE(f.ok()) << (f.ok() ? "" : f.error().message);
  return std::move(f).value();
}

// The 15 required bones (plus a few more) in a rig's own naming, listed in
// the order hips, spine, head, L/R upper leg, lower leg, foot, L/R upper arm, lower arm, hand.
std::vector<std::pair<std::string, int>> rig(const std::vector<std::string>& n) {
  // 0 hips, 1 spine, 2 chest, 3 neck, 4 head,
  // 5 lul 6 lll 7 lfoot, 8 rul 9 rll 10 rfoot, 11 lsh 12 lua 13 lla 14 lhand, 15 rsh 16 rua 17 rla 18 rhand
  const int parents[] = {-1, 0, 1, 2, 3, 0, 5, 6, 0, 8, 9, 2, 11, 12, 13, 2, 15, 16, 17};
  std::vector<std::pair<std::string, int>> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.emplace_back(n[i], parents[i]);
  return out;
}

// Joints are reordered parent-first by the builder, so compare by name.
std::string joint_name(const Figure& f, const HumanoidMap& m, Bone b) {
  return m[b] == kNone ? std::string("(none)") : f.joints()[static_cast<std::size_t>(m[b])].name;
}

void expect_standard(const Figure& f, const HumanoidMap& m, const std::vector<std::string>& n) {
  EXPECT_TRUE(m.complete()) << missing_names(m);
  const Bone order[] = {Bone::hips,
                        Bone::spine,
                        Bone::chest,
                        Bone::neck,
                        Bone::head,
                        Bone::left_upper_leg,
                        Bone::left_lower_leg,
                        Bone::left_foot,
                        Bone::right_upper_leg,
                        Bone::right_lower_leg,
                        Bone::right_foot,
                        Bone::left_shoulder,
                        Bone::left_upper_arm,
                        Bone::left_lower_arm,
                        Bone::left_hand,
                        Bone::right_shoulder,
                        Bone::right_upper_arm,
                        Bone::right_lower_arm,
                        Bone::right_hand};
  for (std::size_t i = 0; i < n.size(); ++i)
    EXPECT_EQ(joint_name(f, m, order[i]), n[i]) << body::vrm_name(order[i]);
}

TEST(HumanoidMap, MixamoNames) {
  const std::vector<std::string> names = {
      "mixamorig:Hips",       "mixamorig:Spine",        "mixamorig:Spine1",    "mixamorig:Neck",
      "mixamorig:Head",       "mixamorig:LeftUpLeg",    "mixamorig:LeftLeg",   "mixamorig:LeftFoot",
      "mixamorig:RightUpLeg", "mixamorig:RightLeg",     "mixamorig:RightFoot", "mixamorig:LeftShoulder",
      "mixamorig:LeftArm",    "mixamorig:LeftForeArm",  "mixamorig:LeftHand",  "mixamorig:RightShoulder",
      "mixamorig:RightArm",   "mixamorig:RightForeArm", "mixamorig:RightHand"};
  const Figure f = load(named_figure(rig(names)));
  const HumanoidMap m = map_from_joint_names(f);
  EXPECT_EQ(m.source, "auto");
  expect_standard(f, map_from_joint_names(f), names);
}

TEST(HumanoidMap, RigifyNames) {
  const std::vector<std::string> names = {"hips",       "spine",       "chest",       "neck",      "head",
                                          "thigh.L",    "shin.L",      "foot.L",      "thigh.R",   "shin.R",
                                          "foot.R",     "shoulder.L",  "upper_arm.L", "forearm.L", "hand.L",
                                          "shoulder.R", "upper_arm.R", "forearm.R",   "hand.R"};
  const Figure f = load(named_figure(rig(names)));
  expect_standard(f, map_from_joint_names(f), names);
}

TEST(HumanoidMap, VrmNamesAndSuffixStyles) {
  const std::vector<std::string> names = {"Hips",          "Spine",         "Chest",        "Neck",
                                          "Head",          "leftUpperLeg",  "leftLowerLeg", "leftFoot",
                                          "UpperLeg_R",    "LowerLegR",     "R_Foot",       "LeftShoulder",
                                          "L_UpperArm",    "LowerArm_L",    "HandL",        "rightShoulder",
                                          "rightUpperArm", "RightLowerArm", "J_Bip_R_Hand"};
  const Figure f = load(named_figure(rig(names)));
  expect_standard(f, map_from_joint_names(f), names);
}

TEST(HumanoidMap, MixamoSpinesAndFingers) {
  const Figure f = load(named_figure({{"Hips", -1},
                                      {"Spine", 0},
                                      {"Spine1", 1},
                                      {"Spine2", 2},
                                      {"LeftHand", 3},
                                      {"LeftHandIndex1", 4},
                                      {"LeftHandIndex2", 5},
                                      {"LeftHandIndex3", 6},
                                      {"LeftHandThumb1", 4},
                                      {"f_pinky.02.R", 3},
                                      {"LHipJoint", 0}}));
  const HumanoidMap m = map_from_joint_names(f);
  EXPECT_EQ(joint_name(f, m, Bone::spine), "Spine");
  EXPECT_EQ(joint_name(f, m, Bone::chest), "Spine1");
  EXPECT_EQ(joint_name(f, m, Bone::upper_chest), "Spine2");
  EXPECT_EQ(joint_name(f, m, Bone::left_index_proximal), "LeftHandIndex1");
  EXPECT_EQ(joint_name(f, m, Bone::left_index_intermediate), "LeftHandIndex2");
  EXPECT_EQ(joint_name(f, m, Bone::left_index_distal), "LeftHandIndex3");
  EXPECT_EQ(joint_name(f, m, Bone::left_thumb_metacarpal), "LeftHandThumb1");
  EXPECT_EQ(joint_name(f, m, Bone::right_little_intermediate), "f_pinky.02.R");
  for (std::int32_t j : m.joint)
    EXPECT_NE(j, f.find_joint("LHipJoint"));  // CMU's LHipJoint is no humanoid bone
}

TEST(HumanoidMap, CmuSpineIsOneStepEarlier) {
  const Figure f =
      load(named_figure({{"Hips", -1}, {"LowerBack", 0}, {"Spine", 1}, {"Spine1", 2}, {"Neck", 3}}));
  const HumanoidMap m = map_from_joint_names(f);
  EXPECT_EQ(joint_name(f, m, Bone::spine), "LowerBack");
  EXPECT_EQ(joint_name(f, m, Bone::chest), "Spine");
  EXPECT_EQ(joint_name(f, m, Bone::upper_chest), "Spine1");
}

TEST(HumanoidMap, ReportsExactlyTheMissingRequiredBone) {
  auto joints = rig({"Hips", "Spine", "Spine1", "Neck", "Head", "LeftUpLeg", "LeftLeg", "LeftFoot",
                     "RightUpLeg", "RightLeg", "RightFoot", "LeftShoulder", "LeftArm", "LeftForeArm",
                     "LeftHandle", "RightShoulder", "RightArm", "RightForeArm", "RightHand"});
  const HumanoidMap m = map_from_joint_names(load(named_figure(joints)));
  ASSERT_EQ(m.missing_required.size(), 1u);
  EXPECT_EQ(m.missing_required[0], Bone::left_hand);
  EXPECT_EQ(missing_names(m), "leftHand");
}

TEST(HumanoidMap, NoJointIsMappedTwice) {
  const Figure f = load(named_figure({{"Hips", -1}, {"Head", 0}, {"head", 1}}));
  const HumanoidMap m = map_from_joint_names(f);
  EXPECT_EQ(m[Bone::head], f.find_joint("Head"));
}

GltfDoc vrm1_doc() {
  GltfDoc d = named_figure({{"a", -1}, {"b", 0}, {"c", 1}});
  d.json["extensionsUsed"] = {"VRMC_vrm"};
  d.json["extensions"]["VRMC_vrm"] = {
      {"specVersion", "1.0"},
      {"humanoid",
       {{"humanBones", {{"hips", {{"node", 0}}}, {"spine", {{"node", 1}}}, {"head", {{"node", 2}}}}}}}};
  return d;
}

TEST(HumanoidMap, Vrm1Extension) {
  const Figure f = load(vrm1_doc(), "a.vrm");
  EXPECT_EQ(f.vrm_version(), VrmVersion::vrm1);
  auto m = map_humanoid(f);
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->source, "VRMC_vrm");
  EXPECT_FALSE(m->vrm0_facing_minus_z);
  EXPECT_EQ((*m)[Bone::hips], f.joint_of_node(0));
  EXPECT_EQ((*m)[Bone::head], f.joint_of_node(2));
  EXPECT_EQ(m->missing_required.size(), 12u);
}

TEST(HumanoidMap, Vrm0ExtensionFacesMinusZAndRenamesThumbs) {
  GltfDoc d = named_figure({{"a", -1}, {"b", 0}, {"c", 1}});
  d.json["extensions"]["VRM"] = {{"humanoid",
                                  {{"humanBones",
                                    {{{"bone", "hips"}, {"node", 0}},
                                     {{"bone", "leftThumbProximal"}, {"node", 1}},
                                     {{"bone", "leftThumbIntermediate"}, {"node", 2}}}}}}};
  const Figure f = load(d, "a.vrm");
  auto m = map_humanoid(f);
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->source, "VRM 0.x");
  EXPECT_TRUE(m->vrm0_facing_minus_z);
  EXPECT_EQ((*m)[Bone::left_thumb_metacarpal], f.joint_of_node(1));
  EXPECT_EQ((*m)[Bone::left_thumb_proximal], f.joint_of_node(2));
}

std::string load_error(const GltfDoc& d) {
  auto f = load_figure_from_memory(d.glb(), "bad.vrm", "");
  return f.ok() ? std::string("loaded") : f.error().message;
}

TEST(HumanoidMap, BadExtensionDataIsRefused) {
  GltfDoc d = vrm1_doc();
  d.json["extensions"]["VRMC_vrm"]["humanoid"]["humanBones"]["head"]["node"] = 9;
  EXPECT_EQ(load_error(d),
            "bad.vrm: extensions.VRMC_vrm.humanoid.humanBones.head.node is 9, not a node index (the file has "
            "3 nodes)");
  d = vrm1_doc();
  d.json["extensions"]["VRMC_vrm"]["humanoid"]["humanBones"]["tail"] = {{"node", 1}};
  EXPECT_EQ(load_error(d),
            "bad.vrm: extensions.VRMC_vrm.humanoid.humanBones.tail.node: unknown humanoid bone \"tail\"");
  d = vrm1_doc();
  d.json["extensions"]["VRMC_vrm"]["humanoid"]["humanBones"]["neck"] = {{"node", 1}};
  EXPECT_NE(load_error(d).find("node 1 is already humanoid bone"), std::string::npos) << load_error(d);
  d = vrm1_doc();
  d.json["extensions"]["VRMC_vrm"]["humanoid"] = 3;
  EXPECT_EQ(load_error(d), "bad.vrm: extensions.VRMC_vrm.humanoid.humanBones is missing or not an object");
  GltfDoc z = named_figure({{"a", -1}});
  z.json["extensions"]["VRM"] = {
      {"humanoid", {{"humanBones", {{{"bone", "hips"}, {"node", 0}}, {{"bone", "hips"}, {"node", 0}}}}}}};
  EXPECT_EQ(load_error(z),
            "bad.vrm: extensions.VRM.humanoid.humanBones[1].node: humanoid bone hips is given twice");
}

TEST(HumanoidMap, FromManifestNames) {
  const Figure f = load(named_figure({{"root", -1}, {"torso", 0}, {"skull", 1}}));
  const std::vector<std::pair<std::string, std::string>> good = {{"hips", "root"}, {"head", "skull"}};
  auto m = map_from_names(f, good);
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ((*m)[Bone::head], f.find_joint("skull"));
  EXPECT_EQ(m->source, "manifest");
  const std::vector<std::pair<std::string, std::string>> bad_joint = {{"hips", "pelvis"}};
  auto e = map_from_names(f, bad_joint);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().message, "bone map: hips names joint \"pelvis\", which test.glb does not have");
  const std::vector<std::pair<std::string, std::string>> bad_bone = {{"tail", "root"}};
  auto b = map_from_names(f, bad_bone);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().message, "bone map: unknown humanoid bone \"tail\"");
  const std::vector<std::pair<std::string, std::string>> twice = {{"hips", "root"}, {"spine", "root"}};
  EXPECT_FALSE(map_from_names(f, twice).ok());
}

}  // namespace
}  // namespace rhp::figure
