#include "rhp/body/body_frame.h"

namespace rhp::body {

std::string_view joint_name(Joint j) {
  constexpr std::array<std::string_view, kJointCount> kNames = {
      "head",        "torso",     "left_hand",  "right_hand", "left_elbow",
      "right_elbow", "left_knee", "right_knee", "left_foot",  "right_foot"};
  return kNames[static_cast<int>(j)];
}

}  // namespace rhp::body
