// test_arms.hpp — the hand-made two-arm skeleton the robot segmenters' tests and benches use,
// header-only.
//
//   const plexus::Skeleton s = straight_arms(0.2f, 1.0f, 6, 0.1f, true);
#pragma once

#include "plexus/types/robot.hpp"

namespace plexus::segmenters {

// Chains "left" at y = +y and "right" at y = -y, straight along +x from x = 0 at height z, with
// `points` interpolation points x_k `spacing` apart. With `fixed_first_link`, x_0 lies on a
// fixed link 0 (x_0 -> x_1) and the others on movable link 1; otherwise every x_k lies on
// movable link 0. The end-effector X_n is the last x_k.
inline Skeleton straight_arms(float y, float z, int points, float spacing, bool fixed_first_link) {
  Skeleton s;
  for (const float side : {y, -y}) {
    SkeletonChain c;
    c.name = side > 0 ? "left" : "right";
    const Eigen::Vector3f base(0, side, z), step(spacing, 0, 0);
    const Eigen::Vector3f end = base + static_cast<float>(points - 1) * step;
    c.joints = fixed_first_link ? std::vector<Eigen::Vector3f>{base, base + step, end}
                                : std::vector<Eigen::Vector3f>{base, end};
    c.link_movable = fixed_first_link ? std::vector<std::uint8_t>{0, 1}
                                      : std::vector<std::uint8_t>{1};
    for (int k = 0; k < points; ++k) {
      c.points.push_back(base + static_cast<float>(k) * step);
      c.point_link.push_back(fixed_first_link && k > 0 ? 1u : 0u);
    }
    c.end_effector = c.points.back();
    s.chains.push_back(c);
  }
  return s;
}

}  // namespace plexus::segmenters
