// conversions_nav_test.cpp — issue 13's navigation, marker and tf conversions: MarkerArray
// geometry, colours, stable ids and DELETEs; round trips for every two-way conversion; bad
// messages as errors naming the field.
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "conversions_nav.hpp"
#include "dds.hpp"
#include "dds_loopback.hpp"
#include "plexus/error.hpp"

namespace plexus::ros2 {
namespace {

using MarkerMsg = visualization_msgs_msg_dds__Marker_;
constexpr std::int32_t kAdd = visualization_msgs_msg_dds__Marker_Constants_ADD;
constexpr std::int32_t kDelete = visualization_msgs_msg_dds__Marker_Constants_DELETE;
constexpr std::int32_t kSphere = visualization_msgs_msg_dds__Marker_Constants_SPHERE;
constexpr std::int32_t kCylinder = visualization_msgs_msg_dds__Marker_Constants_CYLINDER;

// The error `f` throws names every one of `words`.
template <class F>
void expect_error_naming(F&& f, const std::vector<std::string>& words) {
  try {
    f();
    ADD_FAILURE() << "no plexus::Error thrown";
  } catch (const Error& e) {
    for (const std::string& w : words)
      EXPECT_NE(std::string(e.what()).find(w), std::string::npos)
          << "'" << e.what() << "' does not name '" << w << "'";
  }
}

Eigen::Quaterniond quaternion_of(const MarkerMsg& m) {
  return {m.pose.orientation.w, m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z};
}

void expect_position(const MarkerMsg& m, const Eigen::Vector3d& p) {
  EXPECT_DOUBLE_EQ(m.pose.position.x, p.x());
  EXPECT_DOUBLE_EQ(m.pose.position.y, p.y());
  EXPECT_DOUBLE_EQ(m.pose.position.z, p.z());
}

void expect_scale(const MarkerMsg& m, const Eigen::Vector3d& s) {
  EXPECT_DOUBLE_EQ(m.scale.x, s.x());
  EXPECT_DOUBLE_EQ(m.scale.y, s.y());
  EXPECT_NEAR(m.scale.z, s.z(), 1e-12);
}

Obstacle point_obstacle(std::int64_t id, ObstacleState state, Eigen::Vector3d centre,
                        double radius) {
  Obstacle o;
  o.id = id;
  o.state = state;
  o.point_ssvs.push_back({centre, radius});
  return o;
}

Obstacle line_obstacle(std::int64_t id, ObstacleState state, Eigen::Vector3d p1,
                       Eigen::Vector3d p2, double radius) {
  Obstacle o;
  o.id = id;
  o.state = state;
  o.line_ssvs.push_back({p1, p2, radius});
  return o;
}

std::map<std::int32_t, const MarkerMsg*> by_id(const visualization_msgs_msg_dds__MarkerArray_& a,
                                               std::int32_t action) {
  std::map<std::int32_t, const MarkerMsg*> out;
  for (std::uint32_t i = 0; i < a.markers._length; ++i)
    if (a.markers._buffer[i].action == action) out[a.markers._buffer[i].id] = &a.markers._buffer[i];
  return out;
}

TEST(Ros2Nav, PointSsvIsASphereWithHeaderAndNamespace) {
  Obstacles obstacles;
  obstacles.frame_id = "world";
  obstacles.stamp = 12.25;
  obstacles.objects.push_back(
      point_obstacle(7, ObstacleState::real, Eigen::Vector3d(1.0, -2.0, 0.3), 0.05));
  MarkerTracker tracker;
  const auto array = tracker.update(obstacles);
  ASSERT_EQ(array->markers._length, 1u);
  const MarkerMsg& m = array->markers._buffer[0];
  EXPECT_EQ(m.type, kSphere);
  EXPECT_EQ(m.action, kAdd);
  EXPECT_EQ(m.id, 7 * kMarkersPerObstacle);
  EXPECT_STREQ(m.ns, "plexus_obstacles");
  EXPECT_STREQ(m.header.frame_id, "world");
  EXPECT_EQ(m.header.stamp.sec, 12);
  EXPECT_EQ(m.header.stamp.nanosec, 250000000u);
  expect_position(m, Eigen::Vector3d(1.0, -2.0, 0.3));
  EXPECT_DOUBLE_EQ(m.pose.orientation.w, 1.0);
  expect_scale(m, Eigen::Vector3d(0.1, 0.1, 0.1));
  EXPECT_EQ(m.lifetime.sec, 0);
  EXPECT_EQ(m.lifetime.nanosec, 0u);
  EXPECT_STREQ(m.text, "");  // every string allocated, none NULL on the wire
}

TEST(Ros2Nav, LineSsvIsACylinderAlongTheSegmentAndTwoEndSpheres) {
  const Eigen::Vector3d p1(1.0, 1.0, 0.0), p2(1.0, 3.0, 2.0);  // length 2*sqrt(2), 45 deg up
  Obstacles obstacles;
  obstacles.objects.push_back(line_obstacle(3, ObstacleState::phantom, p1, p2, 0.1));
  MarkerTracker tracker;
  const auto array = tracker.update(obstacles);
  ASSERT_EQ(array->markers._length, 3u);
  const auto adds = by_id(*array, kAdd);
  ASSERT_EQ(adds.size(), 3u);  // three distinct ids
  const std::int32_t first = marker_id(3, kMaxPointSsvs);
  ASSERT_TRUE(adds.count(first) && adds.count(first + 1) && adds.count(first + 2));

  const MarkerMsg& cylinder = *adds.at(first);
  EXPECT_EQ(cylinder.type, kCylinder);
  expect_position(cylinder, Eigen::Vector3d(1.0, 2.0, 1.0));  // the midpoint
  expect_scale(cylinder, Eigen::Vector3d(0.2, 0.2, 2.0 * std::sqrt(2.0)));
  const Eigen::Quaterniond q = quaternion_of(cylinder);
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
  const Eigen::Vector3d axis = q * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR((axis - (p2 - p1).normalized()).norm(), 0.0, 1e-12);

  const MarkerMsg& s1 = *adds.at(first + 1);
  const MarkerMsg& s2 = *adds.at(first + 2);
  EXPECT_EQ(s1.type, kSphere);
  EXPECT_EQ(s2.type, kSphere);
  expect_position(s1, p1);
  expect_position(s2, p2);
  expect_scale(s1, Eigen::Vector3d(0.2, 0.2, 0.2));
  expect_scale(s2, Eigen::Vector3d(0.2, 0.2, 0.2));
}

TEST(Ros2Nav, CylinderPointingDownIsNotFlipped) {
  // FromTwoVectors' antiparallel case: the segment along -z.
  Obstacles obstacles;
  obstacles.objects.push_back(line_obstacle(1, ObstacleState::real, Eigen::Vector3d(0, 0, 1),
                                            Eigen::Vector3d(0, 0, 0), 0.1));
  MarkerTracker tracker;
  const auto array = tracker.update(obstacles);
  const Eigen::Vector3d axis = quaternion_of(array->markers._buffer[0]) * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(axis.z(), -1.0, 1e-9);
}

TEST(Ros2Nav, ColourByState) {
  Obstacles obstacles;
  obstacles.objects.push_back(point_obstacle(1, ObstacleState::real, Eigen::Vector3d::Zero(), 0.1));
  obstacles.objects.push_back(
      point_obstacle(2, ObstacleState::phantom, Eigen::Vector3d::Ones(), 0.1));
  MarkerTracker tracker;
  const auto array = tracker.update(obstacles);
  const auto adds = by_id(*array, kAdd);
  const MarkerStyle style;
  const auto& real = adds.at(marker_id(1, 0))->color;
  const auto& phantom = adds.at(marker_id(2, 0))->color;
  EXPECT_FLOAT_EQ(real.r, style.real.r);
  EXPECT_FLOAT_EQ(real.g, style.real.g);
  EXPECT_FLOAT_EQ(real.a, style.real.a);
  EXPECT_FLOAT_EQ(phantom.g, style.phantom.g);
  EXPECT_FLOAT_EQ(phantom.a, style.phantom.a);
  EXPECT_NE(real.g, phantom.g);
  EXPECT_LT(phantom.a, real.a);
}

TEST(Ros2Nav, IdsStableAcrossCallsAndVanishedObstaclesDeletedOnce) {
  Obstacles frame1;
  frame1.objects.push_back(point_obstacle(5, ObstacleState::phantom, Eigen::Vector3d(1, 0, 0), 0.1));
  frame1.objects.push_back(line_obstacle(9, ObstacleState::real, Eigen::Vector3d(0, 0, 0),
                                         Eigen::Vector3d(0, 1, 0), 0.05));
  Obstacles frame2 = frame1;  // obstacle 5 moves and turns real: same id, updated in place
  frame2.objects[0].point_ssvs[0].center.x() = 1.2;
  frame2.objects[0].state = ObstacleState::real;

  MarkerTracker tracker;
  const auto a1 = tracker.update(frame1);
  const auto a2 = tracker.update(frame2);
  auto ids1 = by_id(*a1, kAdd), ids2 = by_id(*a2, kAdd);
  ASSERT_EQ(ids1.size(), 4u);
  ASSERT_EQ(ids2.size(), 4u);
  for (const auto& [id, m] : ids1) EXPECT_TRUE(ids2.count(id)) << id;
  EXPECT_TRUE(by_id(*a2, kDelete).empty());
  EXPECT_DOUBLE_EQ(ids2.at(marker_id(5, 0))->pose.position.x, 1.2);

  Obstacles frame3;  // obstacle 9 died
  frame3.objects.push_back(frame2.objects[0]);
  const auto a3 = tracker.update(frame3);
  const auto deletes = by_id(*a3, kDelete);
  ASSERT_EQ(deletes.size(), 3u);  // its cylinder and both end spheres
  const std::int32_t first = marker_id(9, kMaxPointSsvs);
  for (int part = 0; part < 3; ++part) {
    ASSERT_TRUE(deletes.count(first + part));
    EXPECT_STREQ(deletes.at(first + part)->ns, "plexus_obstacles");
  }
  EXPECT_EQ(by_id(*a3, kAdd).size(), 1u);

  const auto a4 = tracker.update(frame3);  // nothing deleted twice
  EXPECT_TRUE(by_id(*a4, kDelete).empty());
  const auto a5 = tracker.update(Obstacles{});
  const auto last = by_id(*a5, kDelete);
  ASSERT_EQ(last.size(), 1u);
  EXPECT_TRUE(last.count(marker_id(5, 0)));
  EXPECT_TRUE(tracker.live_ids().empty());
  EXPECT_EQ(tracker.update(Obstacles{})->markers._length, 0u);
}

TEST(Ros2Nav, LostSsvOfALiveObstacleIsDeleted) {
  Obstacles frame1;
  frame1.objects.push_back(point_obstacle(4, ObstacleState::real, Eigen::Vector3d::Zero(), 0.1));
  frame1.objects[0].point_ssvs.push_back({Eigen::Vector3d(0.3, 0, 0), 0.1});
  Obstacles frame2 = frame1;
  frame2.objects[0].point_ssvs.pop_back();
  MarkerTracker tracker;
  tracker.update(frame1);
  const auto deletes = by_id(*tracker.update(frame2), kDelete);
  ASSERT_EQ(deletes.size(), 1u);
  EXPECT_TRUE(deletes.count(marker_id(4, 1)));
}

TEST(Ros2Nav, MarkerIdsDistinctForNeighbouringAndLargeObstacleIds) {
  EXPECT_NE(marker_id(1, kMaxPointSsvs + 3 * (kMaxLineSsvs - 1) + 2), marker_id(2, 0));
  EXPECT_GE(marker_id(std::int64_t{1} << 40, 5), 0);
  EXPECT_GE(marker_id(-3, 0), 0);
  EXPECT_EQ(marker_id(kObstacleIdModulus + 8, 1), marker_id(8, 1));
}

TEST(Ros2Nav, BadObstaclesAreErrorsAndLeaveTheTrackerAsItWas) {
  MarkerTracker tracker;
  Obstacles good;
  good.objects.push_back(point_obstacle(1, ObstacleState::real, Eigen::Vector3d::Zero(), 0.1));
  tracker.update(good);
  Obstacles bad = good;
  bad.objects.push_back(line_obstacle(2, ObstacleState::real, Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d(NAN, 0, 0), 0.1));
  expect_error_naming([&] { tracker.update(bad); },
                      {"MarkerArray", "obstacle 2", "line_ssvs[0].p2.x"});
  Obstacles negative = good;
  negative.objects[0].point_ssvs[0].radius = -1.0;
  expect_error_naming([&] { tracker.update(negative); }, {"obstacle 1", "radius"});
  Obstacles twice = good;
  twice.objects.push_back(good.objects[0]);
  expect_error_naming([&] { tracker.update(twice); }, {"same marker ids"});
  EXPECT_EQ(tracker.live_ids().size(), 1u);
}

// ---- OccupancyGrid -----------------------------------------------------------------------------

OccupancyGrid small_grid() {
  OccupancyGrid g = OccupancyGrid::unknown(3, 2, 0.05, -1.5, 2.25);
  g.cells = {-1, 0, 100, 50, 0, -1};
  g.cost.assign(6, 7);
  g.frame_id = "map";
  g.stamp = 100.5;
  return g;
}

TEST(Ros2Nav, OccupancyGridRoundTrip) {
  const OccupancyGrid g = small_grid();
  const auto msg = to_ros(g);
  EXPECT_EQ(msg->info.width, 3u);
  EXPECT_EQ(msg->info.height, 2u);
  EXPECT_FLOAT_EQ(msg->info.resolution, 0.05f);
  EXPECT_DOUBLE_EQ(msg->info.origin.position.x, -1.5);
  EXPECT_DOUBLE_EQ(msg->info.origin.position.y, 2.25);
  EXPECT_DOUBLE_EQ(msg->info.origin.orientation.w, 1.0);
  ASSERT_EQ(msg->data._length, 6u);
  EXPECT_EQ(msg->data._buffer[2], 100);  // row-major from the origin cell: cell (2, 0)
  EXPECT_EQ(msg->data._buffer[3], 50);   // cell (0, 1)
  EXPECT_STREQ(msg->header.frame_id, "map");
  EXPECT_EQ(msg->header.stamp.sec, 100);
  EXPECT_EQ(msg->header.stamp.nanosec, 500000000u);

  const OccupancyGrid back = from_ros(*msg);
  EXPECT_EQ(back.width, g.width);
  EXPECT_EQ(back.height, g.height);
  EXPECT_EQ(back.cells, g.cells);
  EXPECT_DOUBLE_EQ(back.resolution, static_cast<double>(0.05f));  // float32 on the wire
  EXPECT_DOUBLE_EQ(back.origin_x, g.origin_x);
  EXPECT_DOUBLE_EQ(back.origin_y, g.origin_y);
  EXPECT_EQ(back.frame_id, "map");
  EXPECT_EQ(back.stamp, g.stamp);
  EXPECT_TRUE(back.cost.empty());  // no place for the costmap in nav_msgs/OccupancyGrid
}

TEST(Ros2Nav, BadOccupancyGrids) {
  OccupancyGrid wrong = small_grid();
  wrong.cells.pop_back();
  expect_error_naming([&] { to_ros(wrong); }, {"OccupancyGrid", "data", "6"});

  auto msg = to_ros(small_grid());
  msg->info.width = 4;  // data now shorter than width x height
  expect_error_naming([&] { from_ros(*msg); }, {"nav_msgs/OccupancyGrid", "data", "4 x 2"});
  msg->info.width = 3;

  msg->info.origin.orientation = {0, 0, 0, 0};
  expect_error_naming([&] { from_ros(*msg); }, {"info.origin.orientation", "zero norm"});
  msg->info.origin.orientation = {0, 0, std::sin(0.2), std::cos(0.2)};
  expect_error_naming([&] { from_ros(*msg); }, {"info.origin.orientation", "rotated"});
  msg->info.origin.orientation = {0, 0, 0, 1};

  msg->info.resolution = NAN;
  expect_error_naming([&] { from_ros(*msg); }, {"info.resolution", "finite"});
  msg->info.resolution = 0.05f;
  msg->info.origin.position.x = INFINITY;
  expect_error_naming([&] { from_ros(*msg); }, {"info.origin.position.x"});
  msg->info.origin.position.x = 0;

  msg->data._buffer[1] = 101;
  expect_error_naming([&] { from_ros(*msg); }, {"data[1]", "101"});
  msg->data._buffer[1] = 0;
  EXPECT_NO_THROW(from_ros(*msg));
}

// ---- Path --------------------------------------------------------------------------------------

TEST(Ros2Nav, PathRoundTrip) {
  Path path;
  path.poses = {{0.0, 0.0, 0.0}, {3.0, 4.0, M_PI / 2}, {3.0, 5.0, -2.5}};
  path.length = 6.0;
  path.cost = 42.0;
  path.frame_id = "world";
  path.stamp = 3.75;
  const auto msg = to_ros(path);
  ASSERT_EQ(msg->poses._length, 3u);
  const auto& second = msg->poses._buffer[1];
  EXPECT_STREQ(second.header.frame_id, "world");
  EXPECT_EQ(second.header.stamp.sec, 3);
  EXPECT_DOUBLE_EQ(second.pose.position.x, 3.0);
  EXPECT_DOUBLE_EQ(second.pose.position.z, 0.0);
  EXPECT_NEAR(second.pose.orientation.z, std::sin(M_PI / 4), 1e-12);  // yaw about z
  EXPECT_NEAR(second.pose.orientation.w, std::cos(M_PI / 4), 1e-12);
  EXPECT_DOUBLE_EQ(second.pose.orientation.x, 0.0);

  const Path back = from_ros(*msg);
  ASSERT_EQ(back.poses.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(back.poses[i].x, path.poses[i].x);
    EXPECT_DOUBLE_EQ(back.poses[i].y, path.poses[i].y);
    EXPECT_NEAR(back.poses[i].yaw, path.poses[i].yaw, 1e-12);
  }
  EXPECT_DOUBLE_EQ(back.length, 6.0);
  EXPECT_EQ(back.cost, 0.0);  // no field for it
  EXPECT_EQ(back.frame_id, "world");
  EXPECT_EQ(back.stamp, 3.75);
}

TEST(Ros2Nav, BadPaths) {
  Path path;
  path.poses = {{0, 0, 0}, {1, 0, 0}};
  auto msg = to_ros(path);
  msg->poses._buffer[1].pose.orientation = {0, 0, 0, 0};
  expect_error_naming([&] { from_ros(*msg); }, {"nav_msgs/Path", "poses[1].pose.orientation"});
  msg->poses._buffer[1].pose.orientation = {0, 0, 0, 1};
  msg->poses._buffer[0].pose.position.y = NAN;
  expect_error_naming([&] { from_ros(*msg); }, {"poses[0].pose.position.y"});
  msg->poses._buffer[0].pose.position.y = 0;
  dds_free(msg->poses._buffer[1].header.frame_id);
  msg->poses._buffer[1].header.frame_id = dds_string_dup("odom");
  expect_error_naming([&] { from_ros(*msg); }, {"poses[1].header.frame_id", "odom"});
  path.poses[0].yaw = INFINITY;
  expect_error_naming([&] { to_ros(path); }, {"poses[0].yaw"});
}

// ---- Twist -------------------------------------------------------------------------------------

TEST(Ros2Nav, TwistRoundTrip) {
  Twist cmd;
  cmd.linear = {0.2, -0.05, 0.0};
  cmd.angular = {0.0, 0.0, 0.4};
  const auto msg = to_ros(cmd);
  EXPECT_DOUBLE_EQ(msg->linear.x, 0.2);
  EXPECT_DOUBLE_EQ(msg->angular.z, 0.4);
  const Twist back = from_ros(*msg, "base_link", 8.5);
  EXPECT_EQ(back.linear, cmd.linear);
  EXPECT_EQ(back.angular, cmd.angular);
  EXPECT_EQ(back.frame_id, "base_link");
  EXPECT_EQ(back.stamp, 8.5);
  cmd.angular.z() = NAN;
  expect_error_naming([&] { to_ros(cmd); }, {"geometry_msgs/Twist", "angular.z"});
}

// ---- /tf and PoseWithCovarianceStamped ---------------------------------------------------------

Pose camera_pose() {
  Pose p;
  p.world_from_sensor = Eigen::Translation3d(0.5, -0.2, 1.75) *
                        Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  p.frame_id = "world";
  p.sensor_frame_id = "camera";
  p.stamp = 1700000000.125;
  return p;
}

void expect_same_transform(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  EXPECT_NEAR((a.matrix() - b.matrix()).norm(), 0.0, 1e-12) << a.matrix() << "\n" << b.matrix();
}

TEST(Ros2Nav, PoseTransformStampedRoundTrip) {
  const Pose p = camera_pose();
  const auto msg = to_transform(p);
  EXPECT_STREQ(msg->header.frame_id, "world");
  EXPECT_STREQ(msg->child_frame_id, "camera");
  EXPECT_EQ(msg->header.stamp.sec, 1700000000);
  EXPECT_EQ(msg->header.stamp.nanosec, 125000000u);
  EXPECT_DOUBLE_EQ(msg->transform.translation.z, 1.75);
  const Pose back = from_ros(*msg);
  expect_same_transform(back.world_from_sensor, p.world_from_sensor);
  EXPECT_EQ(back.frame_id, "world");
  EXPECT_EQ(back.sensor_frame_id, "camera");
  EXPECT_EQ(back.stamp, p.stamp);

  Pose orphan = p;
  orphan.sensor_frame_id.clear();
  expect_error_naming([&] { to_transform(orphan); }, {"TransformStamped", "child_frame_id"});
  auto zero = to_transform(p);
  zero->transform.rotation = {0, 0, 0, 0};
  expect_error_naming([&] { from_ros(*zero); }, {"transform.rotation", "zero norm"});
}

TEST(Ros2Nav, TfMessageRoundTripAndFind) {
  Pose base = camera_pose();
  base.frame_id = "odom";
  base.sensor_frame_id = "base_link";
  base.world_from_sensor = Eigen::Translation3d(2, 0, 0) * Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ());
  Pose older = camera_pose();
  older.stamp -= 1.0;
  older.world_from_sensor.translation().x() = 99.0;
  const Pose newer = camera_pose();
  const auto msg = to_tf_message({base, older, newer});
  ASSERT_EQ(msg->transforms._length, 3u);

  const auto found = find_transform(*msg, "world", "camera");
  ASSERT_TRUE(found.has_value());
  expect_same_transform(found->world_from_sensor, newer.world_from_sensor);  // the latest stamp
  EXPECT_EQ(found->stamp, newer.stamp);

  const auto inverse = find_transform(*msg, "base_link", "odom");
  ASSERT_TRUE(inverse.has_value());
  expect_same_transform(inverse->world_from_sensor, base.world_from_sensor.inverse());
  EXPECT_EQ(inverse->frame_id, "base_link");
  EXPECT_EQ(inverse->sensor_frame_id, "odom");

  EXPECT_FALSE(find_transform(*msg, "world", "base_link").has_value());  // no chains
  EXPECT_FALSE(find_transform(*msg, "odom", "camera").has_value());
}

TEST(Ros2Nav, PoseWithCovarianceRoundTripKeepsTheOrder) {
  Pose p = camera_pose();
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) p.covariance(r, c) = 10 * r + c + (r == c ? 100 : 0);
  const auto msg = to_pose_with_covariance(p);
  // Row-major, (x, y, z, rotX, rotY, rotZ): row 5 column 2 is cov(yaw, z).
  EXPECT_DOUBLE_EQ(msg->pose.covariance[6 * 5 + 2], 52.0);
  EXPECT_DOUBLE_EQ(msg->pose.covariance[6 * 3 + 3], 133.0);  // var(roll) = rotation about X
  EXPECT_DOUBLE_EQ(msg->pose.pose.position.x, 0.5);
  const Pose back = from_ros(*msg, "camera");
  EXPECT_EQ(back.covariance, p.covariance);
  expect_same_transform(back.world_from_sensor, p.world_from_sensor);
  EXPECT_EQ(back.sensor_frame_id, "camera");
  EXPECT_EQ(back.frame_id, "world");
  EXPECT_EQ(back.stamp, p.stamp);

  auto bad = to_pose_with_covariance(p);
  bad->pose.covariance[7] = NAN;
  expect_error_naming([&] { from_ros(*bad); }, {"PoseWithCovarianceStamped", "covariance[7]"});
  bad->pose.covariance[7] = 0;
  bad->pose.pose.orientation = {0, 0, 0, 0};
  expect_error_naming([&] { from_ros(*bad); }, {"pose.pose.orientation", "zero norm"});
}

TEST(Ros2Nav, RosQuaternionIsNormalized) {
  auto msg = to_transform(camera_pose());
  msg->transform.rotation = {0, 0, 2.0, 2.0};  // 90 deg about z, not unit
  const Pose back = from_ros(*msg);
  expect_same_transform(
      Eigen::Isometry3d(back.world_from_sensor.linear()),
      Eigen::Isometry3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())));
}

// ---- Goal --------------------------------------------------------------------------------------

TEST(Ros2Nav, GoalPoseRoundTrip) {
  Goal goal;
  goal.pose = {4.0, -1.0, 2.0};
  goal.frame_id = "world";
  goal.stamp = 5.5;
  goal.tolerance = 0.1;
  const auto msg = to_goal_pose(goal);
  EXPECT_STREQ(msg->header.frame_id, "world");
  EXPECT_DOUBLE_EQ(msg->pose.position.x, 4.0);
  EXPECT_NEAR(msg->pose.orientation.z, std::sin(1.0), 1e-12);
  const Goal back = goal_from_ros(*msg);
  EXPECT_DOUBLE_EQ(back.pose.x, 4.0);
  EXPECT_DOUBLE_EQ(back.pose.y, -1.0);
  EXPECT_NEAR(back.pose.yaw, 2.0, 1e-12);
  EXPECT_EQ(back.frame_id, "world");
  EXPECT_EQ(back.stamp, 5.5);
  EXPECT_DOUBLE_EQ(back.tolerance, Goal{}.tolerance);  // not on the wire
}

TEST(Ros2Nav, StampsCarryAndBadStampsAreErrors) {
  Goal goal;
  goal.stamp = 2.9999999999;  // rounds to 3 s 0 ns, not 2 s 1e9 ns
  auto msg = to_goal_pose(goal);
  EXPECT_EQ(msg->header.stamp.sec, 3);
  EXPECT_EQ(msg->header.stamp.nanosec, 0u);
  msg->header.stamp.nanosec = 1000000000u;
  expect_error_naming([&] { goal_from_ros(*msg); }, {"header.stamp", "nanosec 1000000000"});
  goal.stamp = 5e9;  // a Stamp, but past int32 seconds
  expect_error_naming([&] { to_goal_pose(goal); }, {"header.stamp", "int32"});
}

// ---- through Cyclone's serializer ---------------------------------------------------------------
// The messages as built here (every string allocated, sequences owned) go through Cyclone's
// serializer and back unchanged: in one process, on the loopback configuration.

Participant& participant() {
  static Participant p(unique_test_domain(), loopback_config());
  return p;
}

template <class Msg, class Check>
void send_and_check(const Owned<Msg>& msg, const char* name, Check&& check) {
  const std::string topic = unique_test_topic(name);
  const dds_topic_descriptor_t& type = MessageDescriptor<Msg>::get();
  Writer<Msg> writer(participant(), topic, type, QosProfile::reliable_keep_all);
  Reader<Msg> reader(participant(), topic, type, QosProfile::reliable_keep_all);
  ASSERT_TRUE(writer.wait_for_readers(1, std::chrono::seconds(5)));
  writer.write(*msg);
  auto loan = reader.take(std::chrono::seconds(5));
  ASSERT_TRUE(loan.has_value()) << "nothing arrived on " << topic;
  check(**loan);
}

TEST(Ros2Nav, MessagesSurviveCycloneSerialization) {
  Obstacles obstacles;
  obstacles.objects.push_back(line_obstacle(3, ObstacleState::real, Eigen::Vector3d(0, 0, 0),
                                            Eigen::Vector3d(1, 0, 0), 0.1));
  MarkerTracker tracker;
  send_and_check(tracker.update(obstacles), "markers",
                 [](const visualization_msgs_msg_dds__MarkerArray_& got) {
                   ASSERT_EQ(got.markers._length, 3u);
                   EXPECT_EQ(got.markers._buffer[0].type, kCylinder);
                   EXPECT_STREQ(got.markers._buffer[2].ns, "plexus_obstacles");
                   EXPECT_DOUBLE_EQ(got.markers._buffer[2].pose.position.x, 1.0);
                 });
  const OccupancyGrid grid = small_grid();
  send_and_check(to_ros(grid), "map", [&](const nav_msgs_msg_dds__OccupancyGrid_& got) {
    EXPECT_EQ(from_ros(got).cells, grid.cells);
  });
  Path path;
  path.poses = {{0, 0, 0}, {1, 2, 0.5}};
  send_and_check(to_ros(path), "path", [](const nav_msgs_msg_dds__Path_& got) {
    const Path back = from_ros(got);
    ASSERT_EQ(back.poses.size(), 2u);
    EXPECT_NEAR(back.poses[1].yaw, 0.5, 1e-12);
  });
  send_and_check(to_tf_message({camera_pose()}), "tf", [](const tf2_msgs_msg_dds__TFMessage_& got) {
    const auto found = find_transform(got, "world", "camera");
    ASSERT_TRUE(found.has_value());
    expect_same_transform(found->world_from_sensor, camera_pose().world_from_sensor);
  });
}

}  // namespace
}  // namespace plexus::ros2
