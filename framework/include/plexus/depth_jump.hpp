// plexus/depth_jump.hpp — whether two neighbouring pixels of an organized cloud can lie on one
// surface, the rule the segmenters that walk the image grid share (depth_map, normal_region).
//
//   const float jump2 = plexus::squared(options.depth_jump);
//   const float limit2 = plexus::depth_jump_limit2(jump2, (p - origin).squaredNorm());
//   const bool one_surface = (q - p).squaredNorm() <= limit2;
//
// Neighbours may be `jump` × range apart up to 1 m from the sensor, and `jump` × range² / 1 m
// beyond. Within a metre the spacing of the pixels on a slanted surface dominates, and it grows
// with the range; farther out a structured-light sensor's depth noise dominates, and it grows
// with the square of the range (the synthetic source's model: 2.4 cm at 4 m). A rule linear in
// the range, tuned on tabletops at 1 m, split the synthetic walk's objects at 2–3 m into
// pieces: depth_map's mean F1 there went from 0.515 to 1.000 with this rule, and stayed 0.969
// on the mOSD tabletops.
#pragma once

#include <algorithm>

namespace plexus {

inline float squared(double x) { return static_cast<float>(x * x); }

// The largest squared distance between neighbours on one surface, for `jump2` = jump² and a
// point at squared range `range2` (m²) from the sensor.
inline float depth_jump_limit2(float jump2, float range2) {
  return jump2 * range2 * std::max(1.0f, range2);
}

}  // namespace plexus
