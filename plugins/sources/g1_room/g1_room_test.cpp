// g1_room_test.cpp — tests of the G1 room simulation (g1_room.hpp) and of the `g1_room` source
// stage as a pipeline loads it: determinism, the streams' rates and latency, the odometry's
// drift, the unicycle under a command, contacts at a wall, the camera's geometry, the visual
// dropouts and outliers.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "g1_room.hpp"
#include "plexus/testing/stage_harness.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/imu.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::sources {
namespace {

using plexus::testing::StageHarness;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Twist command(double v, double w) {
  Twist t;
  t.linear.x() = v;
  t.angular.z() = w;
  return t;
}

G1RoomConfig still_config(double x, double y, double yaw) {
  G1RoomConfig c;
  c.start_x = x;
  c.start_y = y;
  c.start_yaw = yaw;
  c.person_speed = 0.0;
  c.camera = camera_from_fov(160, 120, 87.0 * kDeg, 58.0 * kDeg);
  return c;
}

// Runs `room` to `seconds` at 15 Hz under a constant command.
void walk(G1Room& room, double seconds, const VelocityCommand& cmd, G1RoomStreams& all) {
  for (int k = 0; k <= static_cast<int>(std::lround(seconds * 15.0)); ++k)
    room.advance(k / 15.0, cmd, all);
}

TEST(G1Room, SameSeedGivesIdenticalOutputs) {
  const std::string params = "{seed: 7, person_speed: 0.8}";
  StageHarness a("g1_room", params), b("g1_room", params);
  for (int k = 0; k < 20; ++k) {
    for (StageHarness* h : {&a, &b}) {
      if (k > 0) h->set_input("cmd_vel", command(0.3, 0.2));
      h->run();
    }
    const auto ca = a.output<Cloud>("cloud"), cb = b.output<Cloud>("cloud");
    ASSERT_EQ(ca->size(), cb->size());
    EXPECT_EQ(std::memcmp(ca->points.points.data(), cb->points.points.data(),
                          ca->size() * sizeof(pcl::PointXYZ)),
              0);
    const auto ia = a.output<ImuSamples>("imu"), ib = b.output<ImuSamples>("imu");
    ASSERT_EQ(ia->samples.size(), ib->samples.size());
    for (std::size_t i = 0; i < ia->samples.size(); ++i) {
      EXPECT_EQ(ia->samples[i].angular_velocity, ib->samples[i].angular_velocity);
      EXPECT_EQ(ia->samples[i].linear_acceleration, ib->samples[i].linear_acceleration);
    }
    for (const char* port : {"odometry", "visual", "truth"}) {
      const auto oa = a.output<Odometry>(port), ob = b.output<Odometry>(port);
      ASSERT_EQ(oa->samples.size(), ob->samples.size()) << port;
      for (std::size_t i = 0; i < oa->samples.size(); ++i)
        EXPECT_TRUE(oa->samples[i].pose.matrix() == ob->samples[i].pose.matrix()) << port;
    }
    EXPECT_TRUE(a.output<Pose>("camera_pose")->world_from_sensor.matrix() ==
                b.output<Pose>("camera_pose")->world_from_sensor.matrix());
  }
  EXPECT_GT(a.results().series().at("speed").values().back(), 0.1);
  StageHarness other("g1_room", "{seed: 8}"), same("g1_room", "{seed: 7}");
  other.run();
  same.run();
  const auto co = other.output<Cloud>("cloud"), cs = same.output<Cloud>("cloud");
  EXPECT_NE(std::memcmp(co->points.points.data(), cs->points.points.data(),
                        co->size() * sizeof(pcl::PointXYZ)),
            0);
}

TEST(G1Room, BatchesFollowTheRatesAndTheLatency) {
  StageHarness sim("g1_room", "{seed: 3}");
  std::size_t imu = 0, odometry = 0, visual = 0, ticks_with_visual = 0;
  for (int k = 0; k <= 30; ++k) {  // 0 .. 2 s
    sim.run();
    ASSERT_TRUE(sim.stamp());
    const double tick = *sim.stamp();
    EXPECT_EQ(*sim.stamp(), k / 15.0);
    const auto i = sim.output<ImuSamples>("imu");
    const auto o = sim.output<Odometry>("odometry");
    const auto v = sim.output<Odometry>("visual");
    const auto t = sim.output<Odometry>("truth");
    EXPECT_EQ(t->samples.size(), 1u);
    EXPECT_EQ(t->samples[0].stamp, tick);
    EXPECT_DOUBLE_EQ(i->to, tick);
    for (const ImuSample& s : i->samples) {
      EXPECT_LE(s.stamp, tick + 1e-9);
      if (k > 0) {
        EXPECT_GT(s.stamp, i->from);
      }
    }
    if (k > 0) {
      EXPECT_GE(i->samples.size(), 13u);  // 200 / 15 = 13.3 per tick
      EXPECT_LE(i->samples.size(), 14u);
      EXPECT_GE(o->samples.size(), 3u);   // 50 / 15 = 3.3
      EXPECT_LE(o->samples.size(), 4u);
    }
    for (const OdometrySample& s : v->samples) EXPECT_LE(s.stamp, tick - 0.1 + 1e-9);
    if (!v->samples.empty()) ++ticks_with_visual;
    imu += i->samples.size();
    odometry += o->samples.size();
    visual += v->samples.size();
  }
  EXPECT_EQ(imu, 401u);       // stamps 0, 0.005, .., 2.0
  EXPECT_EQ(odometry, 101u);  // 0, 0.02, .., 2.0
  EXPECT_EQ(visual, 10u);     // 0, 0.2, .., 1.8 (2.0 arrives at 2.1)
  EXPECT_EQ(ticks_with_visual, 10u);
}

TEST(G1Room, OdometryDriftsAtItsScaleAndYawRateBias) {
  G1Room room(still_config(-0.5, 1.0, 0.0));
  G1RoomStreams all;
  walk(room, 8.0, {0.4, 0.0}, all);
  EXPECT_EQ(room.contacts(), 0);
  double odom_length = 0.0;
  for (std::size_t i = 1; i < all.odometry.samples.size(); ++i)
    odom_length += (all.odometry.samples[i].pose.translation() -
                    all.odometry.samples[i - 1].pose.translation()).norm();
  ASSERT_GT(room.distance_walked(), 2.5);
  const double scale = odom_length / room.distance_walked() - 1.0;
  EXPECT_NEAR(scale, 0.03, 0.01);
  const Eigen::Matrix3d r = all.odometry.samples.back().pose.linear();
  const double odom_yaw = std::atan2(r(1, 0), r(0, 0));
  const double rate = (odom_yaw - room.yaw()) / all.odometry.samples.back().stamp;
  EXPECT_NEAR(rate / kDeg, 0.5, 0.05);
}

TEST(G1Room, FollowsATwistAsALaggedUnicycle) {
  G1RoomConfig c = still_config(0.0, 1.0, 0.0);
  c.max_linear_accel = 10.0;
  c.max_angular_accel = 10.0;
  G1Room room(c);
  G1RoomStreams all;
  walk(room, 3.0, {0.3, 0.2}, all);
  // The reference: v(t) = v_c (1 - exp(-t / tau)), same for w, integrated finely.
  double x = 0.0, y = 1.0, yaw = 0.0;
  const double dt = 1e-5;
  for (double t = 0.0; t < 3.0 - 1e-12; t += dt) {
    const double lag = 1.0 - std::exp(-(t + 0.5 * dt) / c.velocity_lag);
    yaw += 0.2 * lag * dt;
    x += 0.3 * lag * dt * std::cos(yaw);
    y += 0.3 * lag * dt * std::sin(yaw);
  }
  EXPECT_NEAR(room.x(), x, 0.01);
  EXPECT_NEAR(room.y(), y, 0.01);
  EXPECT_NEAR(room.yaw(), yaw, 0.01);
  EXPECT_NEAR(room.speed(), 0.3, 1e-3);
  EXPECT_EQ(room.contacts(), 0);
  // The truth stream carries the base with its sway: within a few cm of the unicycle's point.
  const Eigen::Vector3d base = all.truth.samples.back().pose.translation();
  EXPECT_NEAR(base.x(), room.x(), 0.03);
  EXPECT_NEAR(base.y(), room.y(), 0.03);
}

TEST(G1Room, StopsAtAWallAndCountsAContact) {
  StageHarness sim("g1_room", "{start: [0.0, 2.0, 180.0], person_speed: 0}");
  for (int k = 0; k <= 60; ++k) {  // 4 s at 0.5 m/s towards the wall 1 m away
    if (k > 0) sim.set_input("cmd_vel", command(0.5, 0.0));
    sim.run();
  }
  const double x = sim.output<Odometry>("truth")->samples.back().pose.translation().x();
  EXPECT_GE(x, -1.0 + 0.25 - 1e-3);  // the wall's face is at x = -1
  EXPECT_LE(x, -1.0 + 0.25 + 0.01);
  EXPECT_EQ(sim.results().counters().at("contacts"), 1);
  EXPECT_LT(sim.results().series().at("speed").values().back(), 0.05);
}

TEST(G1Room, EndsOnceTheGoalListIsDoneOrAtItsDuration) {
  StageHarness sim("g1_room", "{duration: 10}");
  Goal goal;
  goal.count = 2;
  goal.index = 1;
  sim.set_input("goal", goal);
  sim.run();
  EXPECT_FALSE(sim.ended());
  goal.all_reached = true;
  sim.set_input("goal", goal);
  sim.run();
  EXPECT_TRUE(sim.ended());

  StageHarness timed("g1_room", "{duration: 0.1, rate_hz: 10}");
  timed.run();  // t = 0
  timed.run();  // t = 0.1
  EXPECT_FALSE(timed.ended());
  timed.run();  // t = 0.2 > duration
  EXPECT_TRUE(timed.ended());
}

TEST(G1Room, CloudSeesTheFloorAndTheWallWhereTheRaysMeetThem) {
  G1RoomConfig c = still_config(1.0, 2.0, 180.0 * kDeg);  // facing the west wall, 2 m away
  c.depth.noise_k = 0.0;
  c.depth.resolution = 0.0;
  G1Room room(c);
  G1RoomStreams all;
  room.advance(0.0, {}, all);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  room.render(0, cloud);
  ASSERT_EQ(cloud.width, 160u);
  ASSERT_EQ(cloud.height, 120u);
  const Eigen::Isometry3d camera = room.world_from_camera();
  EXPECT_NEAR(camera.translation().z(), 1.2, 1e-9);
  const PixelRays rays(c.camera);
  int floor = 0, wall = 0;
  for (const auto& [u, v] : std::vector<std::pair<int, int>>{
           {80, 60}, {80, 0}, {80, 119}, {20, 60}, {140, 60}, {80, 110}, {40, 100}}) {
    const Eigen::Vector3d d = camera.linear() * rays.direction(u, v);
    const Eigen::Vector3d o = camera.translation();
    const double to_wall = (-1.0 - o.x()) / d.x();
    const double to_floor = d.z() < 0.0 ? -o.z() / d.z() : 1e9;
    const double expected = std::min(to_wall, to_floor);
    (to_floor < to_wall ? floor : wall) += 1;
    EXPECT_NEAR(cloud.at(u, v).z, expected, 1e-4) << u << ", " << v;
  }
  EXPECT_GE(floor, 2);
  EXPECT_GE(wall, 4);
  // The optical axis, 20 deg down, meets the wall 2 m ahead at depth 2 / cos(20 deg).
  EXPECT_NEAR(cloud.at(80, 60).z, 2.0 / std::cos(20.0 * kDeg), 0.02);
}

TEST(G1Room, VisualDropoutsAndOutliersHappenAtTheirRates) {
  G1Room room(still_config(0.0, 0.0, 0.0));
  G1RoomStreams all;
  walk(room, 300.0, {}, all);
  const double produced = static_cast<double>(all.visual.samples.size());
  const double total = produced + static_cast<double>(all.visual_dropped);
  EXPECT_NEAR(total, 1500.0, 2.0);
  EXPECT_NEAR(all.visual_dropped / total, 2.0 / 15.0, 0.01);
  EXPECT_NEAR(all.visual_outliers / produced, 0.02, 0.01);
  std::int64_t jumped = 0;
  double error2 = 0.0;
  for (const OdometrySample& s : all.visual.samples) {
    EXPECT_LT(std::fmod(s.stamp, 15.0), 13.0 - 1e-9);  // none in a dropout [13, 15) mod 15
    const double error = s.pose.translation().head<2>().norm();
    if (error > 0.3) {
      ++jumped;
    } else {
      error2 += s.pose.translation().squaredNorm();
    }
    EXPECT_NEAR(s.pose_covariance(0, 0), 0.03 * 0.03, 1e-12);
  }
  EXPECT_EQ(jumped, all.visual_outliers);
  const double sigma = std::sqrt(error2 / (3.0 * (produced - jumped)));
  EXPECT_NEAR(sigma, 0.03, 0.003);
}

}  // namespace
}  // namespace plexus::sources
