// Tests of static_pose: the optical frame's axes land where the camera body says.
#include <gtest/gtest.h>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::sources {
namespace {

TEST(StaticPose, LevelCameraLooksAlongWorldX) {
  plexus::testing::StageHarness s("static_pose", "{position: [1, 2, 0.5]}");
  s.run();
  const auto pose = s.output<plexus::Pose>("pose");
  const Eigen::Isometry3d& T = pose->world_from_sensor;
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(1, 2, 0.5)));
  // Optical z (forward) is world x, optical x (right) is world -y, optical y (down) world -z.
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_NO_THROW(plexus::require_valid(*pose, "test"));
  EXPECT_EQ(pose->sensor_frame_id, "camera");
  EXPECT_FALSE(s.ended());
}

TEST(StaticPose, PitchLooksDownAndYawTurnsLeft) {
  plexus::testing::StageHarness down("static_pose", "{roll_pitch_yaw: [0, 90, 0]}");
  down.run();
  const Eigen::Matrix3d r = down.output<plexus::Pose>("pose")->world_from_sensor.linear();
  EXPECT_TRUE((r * Eigen::Vector3d::UnitZ()).isApprox(-Eigen::Vector3d::UnitZ(), 1e-9));
  plexus::testing::StageHarness left("static_pose", "{roll_pitch_yaw: [0, 0, 90]}");
  left.run();
  const Eigen::Matrix3d l = left.output<plexus::Pose>("pose")->world_from_sensor.linear();
  EXPECT_TRUE((l * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitY(), 1e-9));
}

TEST(StaticPose, StampsFollowTheRateAndParamsAreChecked) {
  plexus::testing::StageHarness s("static_pose", "{rate_hz: 10}");
  s.run();
  s.run();
  EXPECT_EQ(s.output<plexus::Pose>("pose")->stamp, 0.1);
  EXPECT_THROW(plexus::testing::StageHarness("static_pose", "{position: [1, 2]}"), plexus::Error);
  EXPECT_THROW(plexus::testing::StageHarness("static_pose", "{roll_pitch_yaw: [0, 400, 0]}"),
               plexus::Error);
}

}  // namespace
}  // namespace plexus::sources
