#include "rhp/figure/gltf_loader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <system_error>
#include <utility>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wpedantic"
#include "rhp/body/humanoid.h"
#include "rhp/figure/tiny_gltf_config.h"
#pragma GCC diagnostic pop

namespace rhp::figure {
namespace {

namespace fs = std::filesystem;

std::string num(std::size_t v) { return std::to_string(v); }

bool ends_with(std::string_view s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    const char a = s[s.size() - suffix.size() + i];
    const char lower = (a >= 'A' && a <= 'Z') ? static_cast<char>(a - 'A' + 'a') : a;
    if (lower != suffix[i]) return false;
  }
  return true;
}

// ---------------------------------------------------------------------------
// The GLB container, checked before tinygltf sees it: its own checks have had
// overflow bugs (tinygltf issue 372), and a clear message beats "Invalid glTF binary".

std::uint32_t le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;
constexpr std::uint32_t kChunkBin = 0x004E4942;

struct GlbLayout {
  std::size_t length = 0;  // bytes of the container proper
  std::string_view json;
};

Expected<GlbLayout> check_glb(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < 20)
    return fail("not a GLB file: " + num(bytes.size()) + " bytes is shorter than its header");
  if (le32(bytes.data()) != kGlbMagic) return fail("not a GLB file: it does not start with \"glTF\"");
  if (const std::uint32_t version = le32(bytes.data() + 4); version != 2) {
    return fail("GLB version " + std::to_string(version) + ", only glTF 2 is supported");
  }
  const std::uint64_t length = le32(bytes.data() + 8);
  if (length > bytes.size()) {
    return fail("GLB header says " + std::to_string(length) + " bytes but the file has " + num(bytes.size()));
  }
  const std::uint64_t json_length = le32(bytes.data() + 12);
  if (le32(bytes.data() + 16) != kChunkJson) return fail("GLB first chunk is not JSON");
  if (json_length == 0 || 20 + json_length > length) {
    return fail("GLB JSON chunk of " + std::to_string(json_length) + " bytes does not fit in the file");
  }
  std::uint64_t at = 20 + json_length;
  if (at < length) {
    if (at + 8 > length) return fail("GLB has a truncated chunk header after the JSON chunk");
    const std::uint64_t bin_length = le32(bytes.data() + at);
    if (le32(bytes.data() + at + 4) != kChunkBin) return fail("GLB second chunk is not BIN");
    if (at + 8 + bin_length > length) {
      return fail("GLB BIN chunk of " + std::to_string(bin_length) + " bytes runs past the end of the file");
    }
    if (bin_length < 4 || bin_length % 4 != 0) {
      return fail("GLB BIN chunk of " + std::to_string(bin_length) +
                  " bytes is not a positive multiple of 4");
    }
  }
  GlbLayout out;
  out.length = static_cast<std::size_t>(length);
  out.json = std::string_view(reinterpret_cast<const char*>(bytes.data() + 20),
                              static_cast<std::size_t>(json_length));
  return out;
}

// ---------------------------------------------------------------------------
// External URIs. Checked on the JSON before loading, for a message that names
// the URI, and again in the file callbacks, which tinygltf also calls with the
// current directory as a search path.

std::string percent_decoded(std::string_view uri) {
  std::string out;
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
      out.push_back(static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2])));
      i += 2;
    } else {
      out.push_back(uri[i]);
    }
  }
  return out;
}

Status check_uri(std::string_view uri, const std::string& base_dir, const std::string& what) {
  if (uri.rfind("data:", 0) == 0) return {};
  const std::string path = percent_decoded(uri);
  const std::string quoted = what + " URI \"" + std::string(uri) + "\"";
  if (base_dir.empty())
    return fail(quoted + " names an external file, but there is no pack folder to read it from");
  if (path.empty()) return fail(quoted + " is empty");
  if (path.find('\0') != std::string::npos) return fail(quoted + " contains a NUL byte");
  if (path.find(':') != std::string::npos) {
    return fail(quoted +
                " has a scheme or drive; only data: URIs and files inside the pack folder are allowed");
  }
  if (path[0] == '/' || path[0] == '\\') return fail(quoted + " is an absolute path outside the pack folder");
  if (path.find("..") != std::string::npos)
    return fail(quoted + " contains \"..\"; files must be inside the pack folder");
  return {};
}

// tinygltf turns "extras" and "extensions" into its Value type recursively, so a
// deeply nested array would exhaust the stack; no real glTF nests this deep.
constexpr std::size_t kMaxJsonDepth = 64;

std::size_t json_depth(const nlohmann::json& root) {
  std::size_t deepest = 0;
  std::vector<std::pair<const nlohmann::json*, std::size_t>> stack = {{&root, 1}};
  while (!stack.empty()) {
    const auto [node, depth] = stack.back();
    stack.pop_back();
    deepest = std::max(deepest, depth);
    if (depth > kMaxJsonDepth) break;
    if (node->is_structured()) {
      for (const nlohmann::json& child : *node) stack.emplace_back(&child, depth + 1);
    }
  }
  return deepest;
}

// Checks the JSON before tinygltf parses it: nesting depth and external URIs.
Status check_json(std::string_view json_text, const std::string& base_dir) {
  const nlohmann::json doc = nlohmann::json::parse(json_text.begin(), json_text.end(), nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return {};  // tinygltf reports the parse error
  if (json_depth(doc) > kMaxJsonDepth)
    return fail("JSON nested deeper than " + num(kMaxJsonDepth) + " levels");
  for (const char* section : {"buffers", "images"}) {
    const auto it = doc.find(section);
    if (it == doc.end() || !it->is_array()) continue;
    for (std::size_t i = 0; i < it->size(); ++i) {
      const nlohmann::json& entry = (*it)[i];
      if (!entry.is_object()) continue;
      const auto uri = entry.find("uri");
      if (uri == entry.end() || !uri->is_string()) continue;
      const std::string what = std::string(section == std::string("buffers") ? "buffer " : "image ") + num(i);
      if (Status s = check_uri(uri->get_ref<const std::string&>(), base_dir, what); !s) return s;
    }
  }
  return {};
}

struct PackFolder {
  fs::path root;  // canonical, empty when there is none
};

bool inside_pack(const std::string& file, const PackFolder& pack) {
  if (pack.root.empty()) return false;
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::path(file), ec);
  if (ec) return false;
  auto r = pack.root.begin();
  auto q = p.begin();
  for (; r != pack.root.end(); ++r, ++q) {
    if (q == p.end() || *q != *r) return false;
  }
  return q != p.end();
}

bool pack_file_exists(const std::string& file, void* user) {
  const auto& pack = *static_cast<const PackFolder*>(user);
  std::error_code ec;
  return inside_pack(file, pack) && fs::is_regular_file(file, ec);
}

// No "~" or environment expansion: a URI means a path under the pack folder.
std::string pack_expand(const std::string& file, void*) { return file; }

bool pack_read(std::vector<unsigned char>* out, std::string* err, const std::string& file, void* user) {
  const auto& pack = *static_cast<const PackFolder*>(user);
  if (!inside_pack(file, pack)) {
    if (err) *err = "outside the pack folder";
    return false;
  }
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (ec || size > kMaxFigureFileBytes) {
    if (err) *err = ec ? "cannot stat" : "larger than the size cap";
    return false;
  }
  std::ifstream in(file, std::ios::binary);
  out->resize(static_cast<std::size_t>(size));
  if (!in || !in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size))) {
    if (err) *err = "cannot read";
    return false;
  }
  return true;
}

bool pack_write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

// Images stay encoded: the renderer decodes the textures it draws.
bool keep_image_encoded(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                        const unsigned char*, int, void*) {
  return true;
}

// ---------------------------------------------------------------------------
// Accessors. tinygltf checks that indices refer to existing objects but not that
// byteOffset + count·stride stays inside the buffer view and buffer; this does.

struct Reader {
  const tinygltf::Model& model;

  int component_size(int component_type) const {
    switch (component_type) {
      case TINYGLTF_COMPONENT_TYPE_BYTE:
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return 1;
      case TINYGLTF_COMPONENT_TYPE_SHORT:
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return 2;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return 4;
      default:
        return 0;
    }
  }

  static const char* component_name(int component_type) {
    switch (component_type) {
      case TINYGLTF_COMPONENT_TYPE_BYTE:
        return "BYTE";
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return "UNSIGNED_BYTE";
      case TINYGLTF_COMPONENT_TYPE_SHORT:
        return "SHORT";
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return "UNSIGNED_SHORT";
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        return "UNSIGNED_INT";
      case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return "FLOAT";
      default:
        return "an unknown component type";
    }
  }

  static const char* type_name(int type) {
    switch (type) {
      case TINYGLTF_TYPE_SCALAR:
        return "SCALAR";
      case TINYGLTF_TYPE_VEC2:
        return "VEC2";
      case TINYGLTF_TYPE_VEC3:
        return "VEC3";
      case TINYGLTF_TYPE_VEC4:
        return "VEC4";
      case TINYGLTF_TYPE_MAT4:
        return "MAT4";
      default:
        return "another type";
    }
  }

  static int components(int type) {
    switch (type) {
      case TINYGLTF_TYPE_SCALAR:
        return 1;
      case TINYGLTF_TYPE_VEC3:
        return 3;
      case TINYGLTF_TYPE_VEC4:
        return 4;
      case TINYGLTF_TYPE_MAT4:
        return 16;
      default:
        return 0;
    }
  }

  // Reads accessor `index` as `type` with one of `allowed` component types into
  // doubles (normalized integers scaled to [0, 1]); `max_count` caps elements.
  Expected<std::vector<double>> read(int index, const std::string& what, int type,
                                     std::initializer_list<int> allowed, std::size_t max_count,
                                     std::size_t* count_out) const {
    const std::string acc_name = "accessor " + std::to_string(index) + " (" + what + ")";
    if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) {
      return fail(what + " refers to accessor " + std::to_string(index) + " of " +
                  num(model.accessors.size()));
    }
    const tinygltf::Accessor& acc = model.accessors[static_cast<std::size_t>(index)];
    if (acc.type != type)
      return fail(acc_name + " is " + type_name(acc.type) + ", expected " + type_name(type));
    bool ok_component = false;
    for (int c : allowed) ok_component = ok_component || acc.componentType == c;
    if (!ok_component) {
      return fail(acc_name + " has component type " + component_name(acc.componentType) +
                  ", not allowed here");
    }
    if (acc.sparse.isSparse) return fail(acc_name + " is sparse; sparse accessors are not supported");
    if (acc.count > max_count) {
      return fail(acc_name + " has " + num(acc.count) + " elements, more than the " + num(max_count) +
                  " allowed");
    }
    if (acc.bufferView < 0 || static_cast<std::size_t>(acc.bufferView) >= model.bufferViews.size()) {
      return fail(acc_name + " has no valid buffer view");
    }
    const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(acc.bufferView)];
    if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size()) {
      return fail("buffer view " + std::to_string(acc.bufferView) + " has no valid buffer");
    }
    const std::vector<unsigned char>& data = model.buffers[static_cast<std::size_t>(view.buffer)].data;
    if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset) {
      return fail("buffer view " + std::to_string(acc.bufferView) + " (offset " + num(view.byteOffset) +
                  ", length " + num(view.byteLength) + ") runs past the end of buffer " +
                  std::to_string(view.buffer) + " (" + num(data.size()) + " bytes)");
    }
    const std::size_t csize = static_cast<std::size_t>(component_size(acc.componentType));
    const std::size_t ncomp = static_cast<std::size_t>(components(type));
    const std::size_t elem = csize * ncomp;
    const std::size_t stride = view.byteStride != 0 ? view.byteStride : elem;
    if (stride < elem || stride > 252 || stride % csize != 0) {
      return fail("buffer view " + std::to_string(acc.bufferView) + " has byteStride " +
                  num(view.byteStride) + ", invalid for " + acc_name);
    }
    if (acc.byteOffset % csize != 0)
      return fail(acc_name + " byteOffset " + num(acc.byteOffset) + " is misaligned");
    // count ≤ max_count (≤ 2^23) and stride ≤ 252, so this cannot overflow.
    const std::size_t span = acc.count == 0 ? 0 : (acc.count - 1) * stride + elem;
    if (acc.byteOffset > view.byteLength || span > view.byteLength - acc.byteOffset) {
      return fail(acc_name + " reads " + num(acc.count) + " elements from offset " + num(acc.byteOffset) +
                  " with stride " + num(stride) + ", past the end of buffer view " +
                  std::to_string(acc.bufferView) + " (" + num(view.byteLength) + " bytes)");
    }
    const unsigned char* base = data.data() + view.byteOffset + acc.byteOffset;
    std::vector<double> out(acc.count * ncomp);
    for (std::size_t e = 0; e < acc.count; ++e) {
      const unsigned char* p = base + e * stride;
      for (std::size_t c = 0; c < ncomp; ++c) {
        out[e * ncomp + c] = decode(p + c * csize, acc.componentType, acc.normalized);
      }
    }
    if (count_out) *count_out = acc.count;
    return out;
  }

  static double decode(const unsigned char* p, int component_type, bool normalized) {
    switch (component_type) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return normalized ? p[0] / 255.0 : p[0];
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? v / 65535.0 : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        std::uint32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      }
      default:
        return 0.0;  // other types are refused before decoding
    }
  }
};

std::vector<glm::vec3> to_vec3(const std::vector<double>& v) {
  std::vector<glm::vec3> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = glm::vec3(static_cast<float>(v[3 * i]), static_cast<float>(v[3 * i + 1]),
                       static_cast<float>(v[3 * i + 2]));
  }
  return out;
}

Expected<glm::vec3> vec3_property(const std::vector<double>& v, glm::vec3 fallback, const std::string& what) {
  if (v.empty()) return fallback;
  if (v.size() != 3) return fail(what + " has " + num(v.size()) + " numbers, expected 3");
  return glm::vec3(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
}

// Node matrix → TRS, assuming no shear (the glTF spec requires decomposable matrices).
void decompose(const std::vector<double>& m, RawNode& node) {
  glm::mat4 mat;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) mat[c][r] = static_cast<float>(m[static_cast<std::size_t>(c * 4 + r)]);
  }
  node.translation = glm::vec3(mat[3]);
  glm::vec3 axis[3] = {glm::vec3(mat[0]), glm::vec3(mat[1]), glm::vec3(mat[2])};
  for (int i = 0; i < 3; ++i) {
    node.scale[i] = glm::length(axis[i]);
    if (node.scale[i] > 0.0f) axis[i] /= node.scale[i];
  }
  node.rotation = glm::quat_cast(glm::mat3(axis[0], axis[1], axis[2]));
}

class RawFigureReader {
 public:
  RawFigureReader(const tinygltf::Model& model, std::string source) : model_(model), reader_{model} {
    raw_.source = std::move(source);
  }

  Expected<RawFigure> read() {
    if (model_.nodes.size() > kMaxNodes)
      return fail(num(model_.nodes.size()) + " nodes, more than the " + num(kMaxNodes) + " allowed");
    if (model_.meshes.size() > kMaxMeshes)
      return fail(num(model_.meshes.size()) + " meshes, more than the " + num(kMaxMeshes) + " allowed");
    if (model_.materials.size() > kMaxMaterials) {
      return fail(num(model_.materials.size()) + " materials, more than the " + num(kMaxMaterials) +
                  " allowed");
    }
    if (model_.skins.size() > kMaxNodes)
      return fail(num(model_.skins.size()) + " skins, more than the " + num(kMaxNodes) + " allowed");
    for (std::size_t i = 0; i < model_.nodes.size(); ++i) {
      if (Status s = read_node(i); !s) return s.error();
    }
    for (std::size_t i = 0; i < model_.skins.size(); ++i) {
      if (Status s = read_skin(i); !s) return s.error();
    }
    for (std::size_t i = 0; i < model_.meshes.size(); ++i) {
      if (Status s = read_mesh(i); !s) return s.error();
    }
    for (const tinygltf::Material& m : model_.materials) {
      RawMaterial out;
      out.name = m.name;
      const std::vector<double>& f = m.pbrMetallicRoughness.baseColorFactor;
      if (f.size() != 4)
        return fail("material \"" + m.name + "\" base colour has " + num(f.size()) + " numbers, expected 4");
      out.base_color_factor = glm::vec4(static_cast<float>(f[0]), static_cast<float>(f[1]),
                                        static_cast<float>(f[2]), static_cast<float>(f[3]));
      out.base_color_texture = m.pbrMetallicRoughness.baseColorTexture.index;
      if (out.base_color_texture < 0) out.base_color_texture = kNone;
      raw_.materials.push_back(std::move(out));
    }
    raw_.texture_count = model_.textures.size();
    if (Status s = read_vrm_humanoid(); !s) return s.error();
    return std::move(raw_);
  }

 private:
  Status read_node(std::size_t i) {
    const tinygltf::Node& n = model_.nodes[i];
    const std::string where = "node " + num(i);
    RawNode node;
    node.name = n.name.empty() ? where : n.name;
    node.children.assign(n.children.begin(), n.children.end());
    node.mesh = n.mesh < 0 ? kNone : n.mesh;
    node.skin = n.skin < 0 ? kNone : n.skin;
    if (!n.matrix.empty()) {
      if (n.matrix.size() != 16)
        return fail(where + " matrix has " + num(n.matrix.size()) + " numbers, expected 16");
      decompose(n.matrix, node);
    } else {
      auto t = vec3_property(n.translation, glm::vec3(0.0f), where + " translation");
      if (!t) return t.error();
      auto s = vec3_property(n.scale, glm::vec3(1.0f), where + " scale");
      if (!s) return s.error();
      node.translation = *t;
      node.scale = *s;
      if (!n.rotation.empty()) {
        if (n.rotation.size() != 4)
          return fail(where + " rotation has " + num(n.rotation.size()) + " numbers, expected 4");
        node.rotation = glm::quat(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]),
                                  static_cast<float>(n.rotation[1]), static_cast<float>(n.rotation[2]));
      }
    }
    raw_.nodes.push_back(std::move(node));
    return {};
  }

  Status read_skin(std::size_t i) {
    const tinygltf::Skin& s = model_.skins[i];
    RawSkin skin;
    if (s.joints.size() > kMaxJoints) {
      return fail("skin " + num(i) + " has " + num(s.joints.size()) + " joints, more than the " +
                  num(kMaxJoints) + " allowed");
    }
    skin.joints.assign(s.joints.begin(), s.joints.end());
    if (s.inverseBindMatrices >= 0) {
      auto m = reader_.read(s.inverseBindMatrices, "inverse bind matrices of skin " + num(i),
                            TINYGLTF_TYPE_MAT4, {TINYGLTF_COMPONENT_TYPE_FLOAT}, kMaxNodes, nullptr);
      if (!m) return m.error();
      skin.inverse_bind.resize(m->size() / 16);
      for (std::size_t k = 0; k < skin.inverse_bind.size(); ++k) {
        for (int c = 0; c < 4; ++c) {
          for (int r = 0; r < 4; ++r) {
            skin.inverse_bind[k][c][r] =
                static_cast<float>((*m)[k * 16 + static_cast<std::size_t>(c * 4 + r)]);
          }
        }
      }
    }
    raw_.skins.push_back(std::move(skin));
    return {};
  }

  Status read_mesh(std::size_t i) {
    const tinygltf::Mesh& m = model_.meshes[i];
    RawMesh mesh;
    mesh.name = m.name;
    if (m.extras.Has("targetNames") && m.extras.Get("targetNames").IsArray()) {
      const tinygltf::Value& names = m.extras.Get("targetNames");
      for (std::size_t k = 0; k < names.ArrayLen() && k < kMaxMorphTargets; ++k) {
        const tinygltf::Value& name = names.Get(static_cast<int>(k));
        mesh.morph_target_names.push_back(name.IsString() ? name.Get<std::string>() : std::string());
      }
    }
    if (m.primitives.size() > kMaxPrimitives) return fail("mesh " + num(i) + " has too many primitives");
    for (std::size_t p = 0; p < m.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = m.primitives[p];
      const std::string where = "mesh " + num(i) + " primitive " + num(p);
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) {
        return fail(where + " has mode " + std::to_string(prim.mode) + "; only triangles are supported");
      }
      RawPrimitive out;
      out.material = prim.material < 0 ? kNone : prim.material;
      out.morph_target_count = prim.targets.size();
      const auto attr = [&](const char* name) {
        const auto it = prim.attributes.find(name);
        return it == prim.attributes.end() ? -1 : it->second;
      };
      const int pos = attr("POSITION");
      if (pos < 0) return fail(where + " has no POSITION");
      std::size_t n = 0;
      auto positions = reader_.read(pos, "POSITION of " + where, TINYGLTF_TYPE_VEC3,
                                    {TINYGLTF_COMPONENT_TYPE_FLOAT}, kMaxVertices, &n);
      if (!positions) return positions.error();
      out.positions = to_vec3(*positions);
      if (const int nrm = attr("NORMAL"); nrm >= 0) {
        auto normals = reader_.read(nrm, "NORMAL of " + where, TINYGLTF_TYPE_VEC3,
                                    {TINYGLTF_COMPONENT_TYPE_FLOAT}, kMaxVertices, nullptr);
        if (!normals) return normals.error();
        out.normals = to_vec3(*normals);
      }
      const int joints = attr("JOINTS_0");
      const int weights = attr("WEIGHTS_0");
      if (joints >= 0) {
        auto j = reader_.read(joints, "JOINTS_0 of " + where, TINYGLTF_TYPE_VEC4,
                              {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                              kMaxVertices, nullptr);
        if (!j) return j.error();
        if (model_.accessors[static_cast<std::size_t>(joints)].normalized) {
          return fail("accessor " + std::to_string(joints) + " (JOINTS_0 of " + where +
                      ") is normalized; joint indices must not be");
        }
        out.joints.resize(j->size() / 4);
        for (std::size_t v = 0; v < out.joints.size(); ++v) {
          for (std::size_t k = 0; k < 4; ++k) out.joints[v][k] = static_cast<std::uint32_t>((*j)[v * 4 + k]);
        }
      }
      if (weights >= 0) {
        const int ct = model_.accessors.size() > static_cast<std::size_t>(weights)
                           ? model_.accessors[static_cast<std::size_t>(weights)].componentType
                           : 0;
        if (ct != TINYGLTF_COMPONENT_TYPE_FLOAT && ct != 0 &&
            !model_.accessors[static_cast<std::size_t>(weights)].normalized) {
          return fail("accessor " + std::to_string(weights) + " (WEIGHTS_0 of " + where +
                      ") has integer weights that are not normalized");
        }
        auto w = reader_.read(weights, "WEIGHTS_0 of " + where, TINYGLTF_TYPE_VEC4,
                              {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                               TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                              kMaxVertices, nullptr);
        if (!w) return w.error();
        out.weights.resize(w->size() / 4);
        for (std::size_t v = 0; v < out.weights.size(); ++v) {
          out.weights[v] =
              glm::vec4(static_cast<float>((*w)[v * 4]), static_cast<float>((*w)[v * 4 + 1]),
                        static_cast<float>((*w)[v * 4 + 2]), static_cast<float>((*w)[v * 4 + 3]));
        }
      }
      if (prim.indices >= 0) {
        auto idx =
            reader_.read(prim.indices, "indices of " + where, TINYGLTF_TYPE_SCALAR,
                         {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                          TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                         kMaxIndices, nullptr);
        if (!idx) return idx.error();
        out.indices.resize(idx->size());
        for (std::size_t k = 0; k < idx->size(); ++k) out.indices[k] = static_cast<std::uint32_t>((*idx)[k]);
      }
      mesh.primitives.push_back(std::move(out));
    }
    raw_.meshes.push_back(std::move(mesh));
    return {};
  }

  // VRM 1.0 keeps humanBones as an object keyed by bone name, VRM 0.x as an
  // array of {bone, node}; both become (1.0 name, node) pairs.
  Status read_vrm_humanoid() {
    const auto& ext = model_.extensions;
    if (auto it = ext.find("VRMC_vrm"); it != ext.end()) {
      const std::string at = "extensions.VRMC_vrm.humanoid.humanBones";
      const tinygltf::Value& vrm = it->second;
      if (!vrm.IsObject() || !vrm.Get("humanoid").IsObject() ||
          !vrm.Get("humanoid").Get("humanBones").IsObject())
        return fail(at + " is missing or not an object");
      raw_.vrm_version = VrmVersion::vrm1;
      const tinygltf::Value& bones = vrm.Get("humanoid").Get("humanBones");
      for (const std::string& key : bones.Keys()) {
        const tinygltf::Value& b = bones.Get(key);
        const std::string where = at + "." + key;
        if (!b.IsObject()) return fail(where + " is not an object");
        if (Status s = add_vrm_bone(key, b.Get("node"), where + ".node"); !s) return s;
      }
      return {};
    }
    if (auto it = ext.find("VRM"); it != ext.end()) {
      const std::string at = "extensions.VRM.humanoid.humanBones";
      const tinygltf::Value& vrm = it->second;
      if (!vrm.IsObject() || !vrm.Get("humanoid").IsObject() ||
          !vrm.Get("humanoid").Get("humanBones").IsArray())
        return fail(at + " is missing or not an array");
      raw_.vrm_version = VrmVersion::vrm0;
      const tinygltf::Value& bones = vrm.Get("humanoid").Get("humanBones");
      for (std::size_t k = 0; k < bones.ArrayLen(); ++k) {
        const tinygltf::Value& b = bones.Get(static_cast<int>(k));
        const std::string where = at + "[" + num(k) + "]";
        if (!b.IsObject() || !b.Get("bone").IsString())
          return fail(where + ".bone is missing or not a string");
        std::string name = b.Get("bone").Get<std::string>();
        // VRM 0.x counts thumb joints from the proximal; 1.0 from the metacarpal.
        for (const char* side : {"left", "right"}) {
          const std::string s(side);
          if (name == s + "ThumbProximal")
            name = s + "ThumbMetacarpal";
          else if (name == s + "ThumbIntermediate")
            name = s + "ThumbProximal";
        }
        if (Status s = add_vrm_bone(name, b.Get("node"), where + ".node"); !s) return s;
      }
    }
    return {};
  }

  Status add_vrm_bone(const std::string& name, const tinygltf::Value& node, const std::string& where) {
    if (!body::bone_from_vrm_name(name)) return fail(where + ": unknown humanoid bone \"" + name + "\"");
    if (!node.IsNumber()) return fail(where + " is missing or not a number");
    const double v = node.GetNumberAsDouble();
    if (!(v >= 0.0 && v < static_cast<double>(model_.nodes.size())) || v != std::floor(v)) {
      const std::string shown = v == std::floor(v) && std::fabs(v) < 1e15
                                    ? std::to_string(static_cast<long long>(v))
                                    : std::to_string(v);
      return fail(where + " is " + shown + ", not a node index (the file has " + num(model_.nodes.size()) +
                  " nodes)");
    }
    const auto index = static_cast<std::int32_t>(v);
    for (const auto& [other, other_node] : raw_.vrm_human_bones) {
      if (other == name) return fail(where + ": humanoid bone " + name + " is given twice");
      if (other_node == index)
        return fail(where + ": node " + std::to_string(index) + " is already humanoid bone " + other);
    }
    raw_.vrm_human_bones.emplace_back(name, index);
    return {};
  }

  const tinygltf::Model& model_;
  Reader reader_;
  RawFigure raw_;
};

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& c : s) {
    if (c == '\n') c = ';';
  }
  return s;
}

Expected<RawFigure> read_raw(std::span<const std::uint8_t> bytes, const std::string& name,
                             const std::string& base_dir) {
  if (bytes.size() > kMaxFigureFileBytes) {
    return fail(num(bytes.size()) + " bytes, more than the " + num(kMaxFigureFileBytes) +
                " a figure file may have");
  }
  const bool ascii = ends_with(name, ".gltf");
  std::span<const std::uint8_t> container = bytes;
  std::string_view json_text;
  if (ascii) {
    json_text = std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  } else {
    auto glb = check_glb(bytes);
    if (!glb) return glb.error();
    container = bytes.first(glb->length);
    json_text = glb->json;
  }
  if (Status s = check_json(json_text, base_dir); !s) return s.error();

  PackFolder pack;
  if (!base_dir.empty()) {
    std::error_code ec;
    pack.root = fs::weakly_canonical(fs::path(base_dir), ec);
    if (ec) pack.root.clear();
  }
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&keep_image_encoded, nullptr);
  loader.SetFsCallbacks(
      tinygltf::FsCallbacks{&pack_file_exists, &pack_expand, &pack_read, &pack_write, &pack});
  loader.SetStoreOriginalJSONForExtrasAndExtensions(false);
  tinygltf::Model model;
  std::string err;
  std::string warn;
  bool loaded = false;
  try {
    // base_dir is passed even when empty: every external URI was refused above.
    if (ascii) {
      loaded = loader.LoadASCIIFromString(&model, &err, &warn, json_text.data(),
                                          static_cast<unsigned int>(json_text.size()), base_dir);
    } else {
      loaded = loader.LoadBinaryFromMemory(&model, &err, &warn, container.data(),
                                           static_cast<unsigned int>(container.size()), base_dir);
    }
  } catch (const std::exception& e) {
    return fail(std::string("not a valid glTF: ") + e.what());
  }
  if (!loaded)
    return fail("not a valid glTF: " + (err.empty() ? std::string("tinygltf gave no reason") : trimmed(err)));
  try {
    return RawFigureReader(model, name).read();
  } catch (const std::exception& e) {
    return fail(std::string("cannot read the figure: ") + e.what());
  }
}

}  // namespace

Expected<RawFigure> read_raw_figure(std::span<const std::uint8_t> bytes, std::string_view name,
                                    const std::string& base_dir) {
  const std::string source(name);
  auto raw = read_raw(bytes, source, base_dir);
  if (!raw) return fail(source + ": " + raw.error().message);
  raw->source = source;
  return raw;
}

Expected<Figure> load_figure_from_memory(std::span<const std::uint8_t> bytes, std::string_view name,
                                         const std::string& base_dir) {
  auto raw = read_raw_figure(bytes, name, base_dir);
  if (!raw) return raw.error();
  return build_figure(*raw);
}

Expected<Figure> load_figure(const std::string& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) return fail(path + ": cannot read the figure: " + ec.message());
  if (size > kMaxFigureFileBytes) {
    return fail(path + ": " + std::to_string(size) + " bytes, more than the " + num(kMaxFigureFileBytes) +
                " a figure file may have");
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  std::ifstream in(path, std::ios::binary);
  if (!in || !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size))) {
    return fail(path + ": cannot read the figure file");
  }
  std::string base_dir = fs::path(path).parent_path().string();
  if (base_dir.empty()) base_dir = ".";
  return load_figure_from_memory(bytes, path, base_dir);
}

}  // namespace rhp::figure
