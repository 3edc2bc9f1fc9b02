// Test helpers: glTF documents assembled in the test (nlohmann JSON + a BIN
// blob), written out as GLB bytes or as .gltf text with a data: URI buffer, so
// every hostile variant is one edit of a known-good file.
#pragma once

#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rhp::figure::test {

struct GltfDoc {
  nlohmann::json json = {{"asset", {{"version", "2.0"}}}};
  std::vector<std::uint8_t> bin;

  template <typename T>
  int add_view(const std::vector<T>& values) {
    while (bin.size() % 4 != 0) bin.push_back(0);
    const std::size_t offset = bin.size();
    bin.resize(offset + values.size() * sizeof(T));
    if (!values.empty()) std::memcpy(bin.data() + offset, values.data(), values.size() * sizeof(T));
    json["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(T)}});
    return static_cast<int>(json["bufferViews"].size()) - 1;
  }

  template <typename T>
  int add_accessor(const std::vector<T>& values, int component_type, std::size_t count, const char* type) {
    const int view = add_view(values);
    json["accessors"].push_back(
        {{"bufferView", view}, {"componentType", component_type}, {"count", count}, {"type", type}});
    return static_cast<int>(json["accessors"].size()) - 1;
  }

  nlohmann::json with_buffer(const nlohmann::json& buffer) const {
    nlohmann::json j = json;
    j["buffers"] = nlohmann::json::array({buffer});
    return j;
  }

  std::vector<std::uint8_t> glb() const {
    std::string text = with_buffer({{"byteLength", bin.size()}}).dump();
    while (text.size() % 4 != 0) text.push_back(' ');
    std::vector<std::uint8_t> b = bin;
    while (b.size() % 4 != 0) b.push_back(0);
    std::vector<std::uint8_t> out;
    auto u32 = [&out](std::uint32_t v) {
      for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    };
    // push_back, not insert of an initializer list: gcc 12 at -O2 reports a
    // false stringop-overflow for the latter on an empty vector.
    for (char c : {'g', 'l', 'T', 'F'}) out.push_back(static_cast<std::uint8_t>(c));
    u32(2);
    u32(static_cast<std::uint32_t>(12 + 8 + text.size() + (b.empty() ? 0 : 8 + b.size())));
    u32(static_cast<std::uint32_t>(text.size()));
    u32(0x4E4F534A);
    out.insert(out.end(), text.begin(), text.end());
    if (!b.empty()) {
      u32(static_cast<std::uint32_t>(b.size()));
      u32(0x004E4942);
      out.insert(out.end(), b.begin(), b.end());
    }
    return out;
  }

  static std::string base64(const std::vector<std::uint8_t>& data) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < data.size(); i += 3) {
      const std::uint32_t a = data[i];
      const std::uint32_t b = i + 1 < data.size() ? data[i + 1] : 0;
      const std::uint32_t c = i + 2 < data.size() ? data[i + 2] : 0;
      const std::uint32_t v = (a << 16) | (b << 8) | c;
      out.push_back(k[(v >> 18) & 63]);
      out.push_back(k[(v >> 12) & 63]);
      out.push_back(i + 1 < data.size() ? k[(v >> 6) & 63] : '=');
      out.push_back(i + 2 < data.size() ? k[v & 63] : '=');
    }
    return out;
  }

  // .gltf text whose buffer is `uri`, or the BIN blob as a data: URI.
  std::string gltf(const std::string& uri = "") const {
    const std::string u = uri.empty() ? "data:application/octet-stream;base64," + base64(bin) : uri;
    return with_buffer({{"byteLength", bin.size()}, {"uri", u}}).dump();
  }
};

inline std::vector<std::uint8_t> bytes_of(const std::string& s) {
  return std::vector<std::uint8_t>(s.begin(), s.end());
}

constexpr int kFloat = 5126;
constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedShort = 5123;

// hips (0) → spine (1) → head (2), plus node 3 "body" carrying a 4-vertex,
// 2-triangle mesh skinned to all three; inverse binds undo each joint's height.
inline GltfDoc skinned_figure() {
  GltfDoc d;
  d.json["nodes"] = {
      {{"name", "hips"}, {"translation", {0.0, 1.0, 0.0}}, {"children", {1}}},
      {{"name", "spine"}, {"translation", {0.0, 0.5, 0.0}}, {"children", {2}}},
      {{"name", "head"}, {"translation", {0.0, 0.25, 0.0}}, {"rotation", {0.0, 0.0, 0.0, 1.0}}},
      {{"name", "body"}, {"mesh", 0}, {"skin", 0}},
  };
  d.json["scenes"] = {{{"nodes", {0, 3}}}};
  d.json["scene"] = 0;
  const std::vector<float> positions = {0, 1, 0, 0, 1.5f, 0, 0, 1.75f, 0, 1, 1, 0};
  const std::vector<float> normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const std::vector<std::uint8_t> joints = {0, 0, 0, 0, 1, 0, 0, 0, 2, 1, 0, 0, 0, 1, 0, 0};
  const std::vector<float> weights = {1, 0, 0, 0, 1, 0, 0, 0, 0.5f, 0.5f, 0, 0, 0.25f, 0.75f, 0, 0};
  const std::vector<std::uint16_t> indices = {0, 1, 2, 0, 2, 3};
  std::vector<float> ibm;
  for (float y : {-1.0f, -1.5f, -1.75f}) {
    const std::vector<float> m = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, y, 0, 1};
    ibm.insert(ibm.end(), m.begin(), m.end());
  }
  const int pos = d.add_accessor(positions, kFloat, 4, "VEC3");
  d.json["accessors"][pos]["min"] = {0.0, 1.0, 0.0};
  d.json["accessors"][pos]["max"] = {1.0, 1.75, 0.0};
  const int nrm = d.add_accessor(normals, kFloat, 4, "VEC3");
  const int jnt = d.add_accessor(joints, kUnsignedByte, 4, "VEC4");
  const int wgt = d.add_accessor(weights, kFloat, 4, "VEC4");
  const int idx = d.add_accessor(indices, kUnsignedShort, 6, "SCALAR");
  const int inv = d.add_accessor(ibm, kFloat, 3, "MAT4");
  d.json["meshes"] = {
      {{"name", "skin_mesh"},
       {"primitives",
        {{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"JOINTS_0", jnt}, {"WEIGHTS_0", wgt}}},
          {"indices", idx},
          {"material", 0}}}}}};
  d.json["skins"] = {{{"joints", {0, 1, 2}}, {"inverseBindMatrices", inv}}};
  d.json["materials"] = {
      {{"name", "skin"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.6, 0.5, 1.0}}}}}};
  return d;
}

// Accessor numbers in skinned_figure(), in the order they were added.
enum Acc { kPosition = 0, kNormal, kJoints, kWeights, kIndices, kInverseBind };

}  // namespace rhp::figure::test
