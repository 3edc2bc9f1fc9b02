#include "tools/packgen/mesh_builder.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>
#include <optional>

namespace rhp::packgen {

Influence rigid(int joint) {
  Influence i;
  i.joint[0] = static_cast<std::uint8_t>(joint);
  return i;
}

Influence blend(int a, int b, float t_b) {
  t_b = std::clamp(t_b, 0.0f, 1.0f);
  if (t_b <= 0.0f || a == b) return rigid(a);
  if (t_b >= 1.0f) return rigid(b);
  Influence i;
  const float w_a = 1.0f - t_b;
  const bool a_first = w_a >= t_b;
  i.joint[0] = static_cast<std::uint8_t>(a_first ? a : b);
  i.joint[1] = static_cast<std::uint8_t>(a_first ? b : a);
  i.weight = a_first ? glm::vec4(w_a, t_b, 0.0f, 0.0f) : glm::vec4(t_b, w_a, 0.0f, 0.0f);
  // Sum exactly 1 in float, whatever the rounding of 1 - t.
  i.weight.y = 1.0f - i.weight.x;
  return i;
}

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

std::uint32_t vertex(Primitive& out, const glm::vec3& p, const glm::vec3& n, const WeightFn& weights) {
  out.positions.push_back(p);
  out.normals.push_back(glm::normalize(n));
  out.influences.push_back(weights(p));
  return static_cast<std::uint32_t>(out.positions.size() - 1);
}

void triangle(Primitive& out, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  out.indices.insert(out.indices.end(), {a, b, c});
}

// A right-handed frame: u × v = d.
struct Frame {
  glm::vec3 u, v, d;
};

// One ring of a swept surface. The vertex at angle θ sits at
// centre + u·ru·cosθ + v·rv·sinθ and has normal u·nu·cosθ + v·nv·sinθ + d·nd.
struct Ring {
  glm::vec3 centre;
  float ru, rv;
  float nu, nv, nd;
};

struct Pole {
  glm::vec3 position;
  glm::vec3 normal;
};

// Stitches rings (along +d) into quads, closing the ends with poles when given.
void sweep(Primitive& out, const Frame& f, const std::vector<Ring>& rings, int sides,
           const std::optional<Pole>& start, const std::optional<Pole>& end, const WeightFn& weights) {
  const auto n = static_cast<std::uint32_t>(sides);
  std::vector<std::uint32_t> first(rings.size());
  for (std::size_t k = 0; k < rings.size(); ++k) {
    const Ring& r = rings[k];
    for (int i = 0; i < sides; ++i) {
      const float theta = 2.0f * kPi * static_cast<float>(i) / static_cast<float>(sides);
      const float c = std::cos(theta);
      const float s = std::sin(theta);
      const glm::vec3 p = r.centre + f.u * (r.ru * c) + f.v * (r.rv * s);
      const glm::vec3 normal = f.u * (r.nu * c) + f.v * (r.nv * s) + f.d * r.nd;
      const std::uint32_t idx = vertex(out, p, normal, weights);
      if (i == 0) first[k] = idx;
    }
  }
  for (std::size_t k = 0; k + 1 < rings.size(); ++k) {
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t j = (i + 1) % n;
      const std::uint32_t a = first[k] + i, b = first[k] + j;
      const std::uint32_t c = first[k + 1] + j, d = first[k + 1] + i;
      triangle(out, a, b, c);
      triangle(out, a, c, d);
    }
  }
  if (start) {
    const std::uint32_t pole = vertex(out, start->position, start->normal, weights);
    for (std::uint32_t i = 0; i < n; ++i) triangle(out, pole, first.front() + (i + 1) % n, first.front() + i);
  }
  if (end) {
    const std::uint32_t pole = vertex(out, end->position, end->normal, weights);
    for (std::uint32_t i = 0; i < n; ++i) triangle(out, pole, first.back() + i, first.back() + (i + 1) % n);
  }
}

// Rings of a half-ellipsoid cap, the pole left out: φ from near -90° up to 0
// at the start, from 0 up to near 90° at the end.
void cap_rings(std::vector<Ring>& rings, const glm::vec3& centre, const glm::vec3& d, glm::vec2 r,
               float length, int count, bool at_start) {
  for (int k = 0; k < count; ++k) {
    const float step = static_cast<float>(at_start ? k - (count - 1) : k) / static_cast<float>(count);
    const float phi = (kPi / 2.0f) * step;
    const float cp = std::cos(phi), sp = std::sin(phi);
    rings.push_back(Ring{centre + d * (length * sp), r.x * cp, r.y * cp, cp / r.x, cp / r.y, sp / length});
  }
}

}  // namespace

void add_box(Primitive& out, const glm::vec3& centre, const glm::vec3& half, const WeightFn& weights) {
  // Per face: normal axis and the two in-plane axes with u × v = normal.
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {1.0f, -1.0f}) {
      glm::vec3 n(0.0f), u(0.0f), v(0.0f);
      n[axis] = sign;
      u[(axis + 1) % 3] = 1.0f;
      v[(axis + 2) % 3] = sign;
      const auto base = static_cast<std::uint32_t>(out.positions.size());
      for (auto [su, sv] : {std::pair{-1.0f, -1.0f}, {1.0f, -1.0f}, {1.0f, 1.0f}, {-1.0f, 1.0f}}) {
        vertex(out, centre + half * (n + u * su + v * sv), n, weights);
      }
      triangle(out, base, base + 1, base + 2);
      triangle(out, base, base + 2, base + 3);
    }
  }
}

void add_ellipsoid(Primitive& out, const glm::vec3& centre, const glm::vec3& radii, int sides,
                   const WeightFn& weights) {
  // Axis Y; u = Z, v = X so that u × v = Y.
  const Frame f{{0.0f, 0.0f, 1.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
  const int half_rings = std::max(2, sides / 4);
  std::vector<Ring> rings;
  const glm::vec2 r(radii.z, radii.x);
  cap_rings(rings, centre, f.d, r, radii.y, half_rings, true);
  cap_rings(rings, centre, f.d, r, radii.y, half_rings, false);
  rings.erase(rings.begin() + half_rings);  // the equator appears in both halves
  sweep(out, f, rings, sides, Pole{centre - f.d * radii.y, -f.d}, Pole{centre + f.d * radii.y, f.d}, weights);
}

void add_capsule(Primitive& out, const Capsule& c, const WeightFn& weights) {
  Frame f{};
  f.d = glm::normalize(c.b - c.a);
  f.u = glm::normalize(c.across - f.d * glm::dot(c.across, f.d));
  f.v = glm::cross(f.d, f.u);
  std::vector<Ring> rings;
  cap_rings(rings, c.a, f.d, c.radius_a, c.cap, c.cap_rings, true);
  cap_rings(rings, c.b, f.d, c.radius_b, c.cap, c.cap_rings, false);
  sweep(out, f, rings, c.sides, Pole{c.a - f.d * c.cap, -f.d}, Pole{c.b + f.d * c.cap, f.d}, weights);
}

void add_lathe(Primitive& out, const Lathe& l, const WeightFn& weights) {
  const Frame f{{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}};
  const float dz = (l.z1 - l.z0) / static_cast<float>(l.rings);
  const float h = dz * 0.01f;
  std::optional<Pole> start, end;
  std::vector<Ring> rings;
  for (int k = 0; k <= l.rings; ++k) {
    const float z = l.z0 + dz * static_cast<float>(k);
    const glm::vec3 centre(l.centre.x, l.centre.y, z);
    const float s = l.profile(z);
    if (s <= 0.0f) {
      (k == 0 ? start : end) = Pole{centre, {0.0f, 0.0f, k == 0 ? -1.0f : 1.0f}};
      continue;
    }
    // Central difference; the profile is read past the ends too, so two lathes
    // that meet at one z get the same normals there.
    const float slope = (l.profile(z + h) - l.profile(z - h)) / (2.0f * h);
    // The surface normal of (rx·s·cosθ, ry·s·sinθ, z), divided by s.
    rings.push_back(
        Ring{centre, l.radii.x * s, l.radii.y * s, l.radii.y, l.radii.x, -l.radii.x * l.radii.y * slope});
  }
  sweep(out, f, rings, l.sides, start, end, weights);
}

}  // namespace rhp::packgen

namespace rhp::packgen {

Influence span_influence(const BoneSpan& s, const glm::vec3& p) {
  const glm::vec3 axis = s.b - s.a;
  const float t = glm::dot(p - s.a, axis) / glm::dot(axis, axis);
  auto fade = [](float x) {  // 0.5 at x = 0, 0 from x = 1 on, smooth in between
    const float c = std::clamp(x, 0.0f, 1.0f);
    return 0.5f * (1.0f - c * c * (3.0f - 2.0f * c));
  };
  if (s.parent >= 0 && t < s.blend) return blend(s.self, s.parent, fade(t / s.blend));
  if (s.child >= 0 && t > 1.0f - s.blend) return blend(s.self, s.child, fade((1.0f - t) / s.blend));
  return rigid(s.self);
}

WeightFn along(const BoneSpan& span) {
  return [span](const glm::vec3& p) { return span_influence(span, p); };
}

WeightFn on_joint(int joint) {
  return [joint](const glm::vec3&) { return rigid(joint); };
}

}  // namespace rhp::packgen
