// depth_jump_test.cpp — the neighbour rule of the grid segmenters: linear in the range up to
// 1 m, quadratic beyond.
#include <cmath>

#include <gtest/gtest.h>

#include "plexus/depth_jump.hpp"

namespace {

double limit(double jump, double range) {
  return std::sqrt(plexus::depth_jump_limit2(plexus::squared(jump), float(range * range)));
}

TEST(DepthJump, LinearInTheRangeWithinAMetreQuadraticBeyond) {
  EXPECT_NEAR(limit(0.01, 0.5), 0.005, 1e-7);   // 1 % of 0.5 m
  EXPECT_NEAR(limit(0.01, 1.0), 0.010, 1e-7);   // both rules meet at 1 m
  EXPECT_NEAR(limit(0.01, 3.0), 0.090, 1e-6);   // 1 % of 3 m, times 3
  EXPECT_NEAR(limit(0.0075, 4.0), 0.12, 1e-6);
}

}  // namespace
