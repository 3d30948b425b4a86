// conversions_both_test.cpp — the sensor and the navigation conversions in one translation unit,
// as the ros2 stages will include them: one Owned<Msg>, one stamp rule, one set of builders
// (message.hpp). It compiling at all is the first check; the tests check that the shared
// pieces behave as one.
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "conversions_nav.hpp"
#include "conversions_sensor.hpp"
#include "message.hpp"

namespace plexus::ros2 {
namespace {

// sensor's pose_to_ros and nav's to_goal_pose return the same holder type.
static_assert(std::is_same_v<OwnedPoseStamped, Owned<geometry_msgs_msg_dds__PoseStamped_>>);
static_assert(std::is_same_v<decltype(pose_to_ros(Pose{})), decltype(to_goal_pose(Goal{}))>);

Path two_pose_path(double x) {
  Path path;
  path.frame_id = "map";
  path.stamp = 4.5;
  path.poses = {{x, 0.0, 0.0}, {x + 1.0, 2.0, 0.5}};
  return path;
}

TEST(Ros2Both, PoseStampedFromEitherSideReadsOnTheOther) {
  Pose pose;
  pose.frame_id = "map";
  pose.stamp = 1700000000.125;
  pose.world_from_sensor = Eigen::Translation3d(1.0, 2.0, 0.0) *
                           Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  const OwnedPoseStamped from_sensor = pose_to_ros(pose);
  const Goal goal = goal_from_ros(*from_sensor);
  EXPECT_DOUBLE_EQ(goal.pose.x, 1.0);
  EXPECT_DOUBLE_EQ(goal.pose.y, 2.0);
  EXPECT_NEAR(goal.pose.yaw, 0.3, 1e-12);
  EXPECT_EQ(goal.stamp, pose.stamp);

  const OwnedPoseStamped from_nav = to_goal_pose(goal);
  const Pose back = pose_from_ros(*from_nav, "base_link");
  EXPECT_EQ(back.frame_id, "map");
  EXPECT_EQ(back.stamp, pose.stamp);
  EXPECT_TRUE(back.world_from_sensor.isApprox(pose.world_from_sensor, 1e-12));
}

// The navigation conversions now use the sensor conversions' stamp rules: a negative stamp is
// an error (the stand-in accepted it), nanosec >= 1e9 a RefusedMessage, and the same Time
// becomes the same double on both sides (sec + nanosec / 1e9, one rounding).
TEST(Ros2Both, OneStampRuleOnBothSides) {
  Goal goal;
  goal.stamp = -0.5;
  EXPECT_THROW(to_goal_pose(goal), Error);
  Path negative;
  negative.stamp = -1.0;
  EXPECT_THROW(to_ros(negative), Error);

  goal.stamp = 0.0;
  OwnedPoseStamped msg = to_goal_pose(goal);
  msg->header.stamp.sec = 1700000000;
  msg->header.stamp.nanosec = 123456789;
  const Stamp expected = Stamp::from_nanoseconds(1700000000123456789);
  EXPECT_EQ(goal_from_ros(*msg).stamp, expected);
  EXPECT_EQ(pose_from_ros(*msg, "base_link").stamp, expected);

  msg->header.stamp.nanosec = 1000000000u;
  EXPECT_THROW(goal_from_ros(*msg), RefusedMessage);
  EXPECT_THROW(pose_from_ros(*msg, "base_link"), RefusedMessage);
}

// Move assignment frees what the target held (nav's first holder swapped it into the source
// instead, keeping it alive until the source died): the source is left empty.
TEST(Ros2Both, MoveAssignmentFreesTheOldContents) {
  Owned<nav_msgs_msg_dds__Path_> a = to_ros(two_pose_path(0.0));
  Owned<nav_msgs_msg_dds__Path_> b = to_ros(two_pose_path(10.0));
  const auto* b_poses = b->poses._buffer;
  a = std::move(b);
  EXPECT_EQ(a->poses._buffer, b_poses);
  EXPECT_EQ(b->poses._buffer, nullptr);  // NOLINT(bugprone-use-after-move): the point of the test
  EXPECT_EQ(b->header.frame_id, nullptr);
  EXPECT_DOUBLE_EQ(from_ros(*a).poses[0].x, 10.0);
}

TEST(Ros2Both, BuildersReplaceWhatTheyOwned) {
  Owned<nav_msgs_msg_dds__OccupancyGrid_> grid;
  resize_sequence(grid->data, 6);
  EXPECT_EQ(grid->data._length, 6u);
  EXPECT_TRUE(grid->data._release);
  for (std::uint32_t i = 0; i < 6; ++i) EXPECT_EQ(grid->data._buffer[i], 0);
  resize_sequence(grid->data, 2);  // the 6-byte buffer is freed (valgrind: no leak)
  EXPECT_EQ(grid->data._length, 2u);
  resize_sequence(grid->data, 0);
  EXPECT_EQ(grid->data._buffer, nullptr);
  EXPECT_EQ(grid->data._length, 0u);

  // Beyond a sequence's uint32 length: refused before anything is freed or allocated.
  resize_sequence(grid->data, 3);
  EXPECT_THROW(resize_sequence(grid->data, std::size_t{1} << 32), Error);
  EXPECT_EQ(grid->data._length, 3u);

  set_string(grid->header.frame_id, "map");
  set_string(grid->header.frame_id, "odom");  // "map" freed
  EXPECT_EQ(get_string(grid->header.frame_id), "odom");
  EXPECT_EQ(get_string(nullptr), "");
}

}  // namespace
}  // namespace plexus::ros2
