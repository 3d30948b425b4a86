// Tests of planar_pose: the x, y and heading of tilted poses, the covariance kept for them
// only, the frames, and a pose without a heading.
#include <gtest/gtest.h>

#include <cmath>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::filters {
namespace {

using plexus::testing::StageHarness;

TEST(PlanarPose, KeepsXYAndHeadingOfATiltedPose) {
  StageHarness s("planar_pose", "{ sensor_frame: ground }");
  Pose in;
  in.frame_id = "odom";
  in.sensor_frame_id = "head";
  in.world_from_sensor = Eigen::Translation3d(1.5, -0.25, 1.2) *
                         Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(-0.03, Eigen::Vector3d::UnitX());
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) in.covariance(i, j) = 1 + i * 6 + j;
  s.set_input("pose", in);
  s.run();
  const auto out = s.output<Pose>("pose");
  ASSERT_TRUE(out);
  const Eigen::Isometry3d& t = out->world_from_sensor;
  EXPECT_NEAR(t.translation().x(), 1.5, 1e-12);
  EXPECT_NEAR(t.translation().y(), -0.25, 1e-12);
  EXPECT_NEAR(t.translation().z(), 0.0, 1e-12);
  EXPECT_NEAR(std::atan2(t.linear()(1, 0), t.linear()(0, 0)), 0.7, 1e-12);
  EXPECT_NEAR((t.linear().col(2) - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);  // level
  EXPECT_EQ(out->frame_id, "odom");
  EXPECT_EQ(out->sensor_frame_id, "ground");
  EXPECT_EQ(out->covariance(0, 5), in.covariance(0, 5));
  EXPECT_EQ(out->covariance(5, 5), in.covariance(5, 5));
  EXPECT_EQ(out->covariance(2, 2), 0.0);
  EXPECT_EQ(out->covariance(3, 0), 0.0);
}

TEST(PlanarPose, APoseLookingStraightDownHasNoHeading) {
  StageHarness s("planar_pose");
  Pose in;
  in.world_from_sensor = Eigen::Isometry3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  s.set_input("pose", in);
  EXPECT_THROW(s.run(), Error);
  Pose nan;
  nan.world_from_sensor.translation().x() = std::nan("");
  s.set_input("pose", nan);
  EXPECT_THROW(s.run(), Error);
}

}  // namespace
}  // namespace plexus::filters
