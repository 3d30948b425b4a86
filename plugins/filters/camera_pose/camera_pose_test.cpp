// camera_pose_test.cpp — the base's pose times the mount, checked on a known geometry.
#include <cmath>

#include <gtest/gtest.h>

#include "plexus/error.hpp"
#include "plexus/testing/stage_harness.hpp"
#include "plexus/types/pose.hpp"

namespace {

TEST(CameraPose, ComposesTheBaseWithTheMount) {
  plexus::testing::StageHarness mount("camera_pose",
                                      "{position: [0.1, 0, 1.2], roll_pitch_yaw: [0, 90, 0]}");
  plexus::Pose base;  // at (2, 3), turned 90° left
  base.world_from_sensor = Eigen::Translation3d(2, 3, 0) *
                           Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  base.stamp = 4.5;
  mount.set_input("pose", base);
  mount.run();
  const auto camera = mount.output<plexus::Pose>("pose");
  const Eigen::Isometry3d& t = camera->world_from_sensor;
  // The camera sits 0.1 m ahead of the base (world +y after the turn), 1.2 m up.
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(2, 3.1, 1.2), 1e-12));
  // Pitched 90° down, its optical z (forward) looks straight down, its x (right) is world +x
  // (the base's right, -y in base axes, is world +x after the 90° turn).
  EXPECT_TRUE((t.linear() * Eigen::Vector3d::UnitZ()).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE((t.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_EQ(camera->sensor_frame_id, "camera");
  EXPECT_EQ(camera->stamp, 4.5);

  base.world_from_sensor.translation().x() = std::nan("");
  mount.set_input("pose", base);
  EXPECT_THROW(mount.run(), plexus::Error);
}

}  // namespace
