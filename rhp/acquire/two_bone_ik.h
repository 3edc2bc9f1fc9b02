// rhp::acquire — analytic two-bone IK: where an elbow or knee is, given the
// shoulder/hip, the hand/foot and the bone lengths. The camera rig sees hands
// and feet far more reliably than elbows and knees; this places the middle
// joint on the limb's bending circle, on the side the swivel hint asks for.
#pragma once

#include <glm/vec3.hpp>

namespace rhp::acquire {

// Swivel hints the rig uses, in the site frame for a person facing +Z with their
// left along +X (rotate them by the torso's facing when the person turns):
// elbows bend down, back and a little outward; knees bend forward and a little
// outward. Any length will do: solve_middle_joint uses only the direction.
inline constexpr double kElbowHintDown = -1.0, kElbowHintBack = -0.5, kElbowHintOut = 0.3;
inline constexpr double kKneeHintForward = 1.0, kKneeHintOut = 0.1;
inline glm::dvec3 left_elbow_hint() { return {kElbowHintOut, kElbowHintDown, kElbowHintBack}; }
inline glm::dvec3 right_elbow_hint() { return {-kElbowHintOut, kElbowHintDown, kElbowHintBack}; }
inline glm::dvec3 left_knee_hint() { return {kKneeHintOut, 0.0, kKneeHintForward}; }
inline glm::dvec3 right_knee_hint() { return {-kKneeHintOut, 0.0, kKneeHintForward}; }

// The middle joint (elbow/knee) for a limb from `root` (shoulder/hip) to `end`
// (hand/foot), with |mid − root| = upper_len always, and |end − mid| = lower_len
// whenever the end is reachable (|upper − lower| <= |end − root| <= upper + lower).
// The joint lies in the plane through root→end that is closest to
// `swivel_hint` (the hint's component perpendicular to root→end picks the side
// the limb bends to). Out of reach: the straight limb from root toward end.
// Too close: the distance is clamped to |upper − lower| (a fully folded limb).
// Degenerate input still gives a finite answer: a hint parallel to root→end (or
// zero) falls back to a fixed perpendicular, and end == root aims the limb along
// the hint's perpendicular fallback. Lengths must be > 0 and finite (asserted).
glm::dvec3 solve_middle_joint(glm::dvec3 root, glm::dvec3 end, double upper_len, double lower_len,
                              glm::dvec3 swivel_hint);

}  // namespace rhp::acquire
