// pose_ekf_stage_test.cpp — the pose_ekf stage as a pipeline loads it, through StageHarness:
// a pose on every tick (visual dropouts included), odometry by twist or by pose differences,
// late visual poses, counters and series, and the errors for NaN and stamps that run backwards.
#include <cmath>
#include <string>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/imu.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::trackers {
namespace {

using plexus::testing::StageHarness;

// Straight ahead along x at 0.5 m/s: odometry twists at 100 Hz in (from, to].
plexus::Odometry twists(double from, double to) {
  plexus::Odometry o;
  o.from = from;
  o.to = to;
  for (int i = static_cast<int>(std::lround(from * 100)) + 1; i <= std::lround(to * 100); ++i) {
    plexus::OdometrySample s;
    s.stamp = 0.01 * i;
    s.has_pose = false;
    s.has_twist = true;
    s.linear.x() = 0.5;
    o.samples.push_back(s);
  }
  return o;
}

plexus::Odometry visual_at(double stamp, double x, double y) {
  plexus::Odometry v;
  v.frame_id = "world";
  plexus::OdometrySample s;
  s.stamp = stamp;
  s.pose = Eigen::Translation3d(x, y, 0);
  v.samples.push_back(s);
  return v;
}

std::string error_of(StageHarness& stage) {
  try {
    stage.run();
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "";
}

TEST(PoseEkfStage, EmitsThePoseOnEveryTickAndFusesLateVisualPoses) {
  StageHarness stage("pose_ekf");
  for (int tick = 1; tick <= 20; ++tick) {
    const double from = 0.05 * (tick - 1), to = 0.05 * tick;
    stage.clear_inputs();
    stage.set_input("odometry", twists(from, to));
    if (tick % 4 == 0) stage.set_input("visual", visual_at(to - 0.1, 0.5 * (to - 0.1), 0.0));
    stage.set_tick_stamp(to);
    stage.run();
    const auto pose = stage.output<plexus::Pose>("pose");
    ASSERT_TRUE(pose) << tick;
    EXPECT_NEAR(pose->stamp, to, 1e-12);
    EXPECT_EQ(pose->frame_id, "world");
    EXPECT_EQ(pose->sensor_frame_id, "base");
  }
  const auto pose = stage.output<plexus::Pose>("pose");
  EXPECT_NEAR(pose->world_from_sensor.translation().x(), 0.5, 0.02);
  EXPECT_NEAR(pose->world_from_sensor.translation().y(), 0.0, 1e-9);
  EXPECT_GT(pose->covariance(0, 0), 0);
  EXPECT_GT(pose->covariance(5, 5), 0);
  EXPECT_EQ(pose->covariance(2, 2), 0);  // z unestimated
  const auto& c = stage.results().counters();
  EXPECT_EQ(c.at("accepted"), 5);
  EXPECT_EQ(c.at("delayed"), 5);
  EXPECT_EQ(c.at("gated"), 0);
  EXPECT_EQ(c.at("dropped"), 0);
  EXPECT_EQ(c.at("recoveries"), 0);
  EXPECT_EQ(stage.results().series().at("innovation").values().size(), 5u);
}

TEST(PoseEkfStage, PoseDifferencesInADriftingOdometryFrameWithAGyro) {
  StageHarness stage("pose_ekf", "{odometry_sigma_w: 1.0}");
  const Eigen::Isometry3d odom_from_start =
      Eigen::Translation3d(3, 4, 0) * Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitZ());
  for (int tick = 1; tick <= 20; ++tick) {
    plexus::Odometry o;
    plexus::ImuSamples imu;
    o.from = imu.from = 0.05 * (tick - 1);
    o.to = imu.to = 0.05 * tick;
    for (int i = 1; i <= 5; ++i) {
      plexus::OdometrySample s;
      s.stamp = o.from + 0.01 * i;
      s.pose = odom_from_start * Eigen::Translation3d(0.5 * s.stamp, 0, 0);  // straight on
      o.samples.push_back(s);
      plexus::ImuSample g;
      g.stamp = s.stamp;
      imu.samples.push_back(g);
    }
    stage.clear_inputs();
    stage.set_input("odometry", o);
    stage.set_input("imu", imu);
    stage.run();
    EXPECT_NEAR(stage.output<plexus::Pose>("pose")->stamp, o.to, 1e-12);  // no clock
  }
  const auto pose = stage.output<plexus::Pose>("pose");
  EXPECT_NEAR(pose->world_from_sensor.translation().x(), 0.5, 0.03);
  EXPECT_NEAR(pose->world_from_sensor.translation().y(), 0.0, 1e-9);
  EXPECT_TRUE(stage.results().counters().at("accepted") == 0);
}

TEST(PoseEkfStage, RefusesNaNAndStampsThatRunBackwards) {
  {
    StageHarness stage("pose_ekf");
    plexus::Odometry o = twists(0, 0.05);
    o.samples[2].linear.x() = std::nan("");
    stage.set_input("odometry", o);
    const std::string e = error_of(stage);
    EXPECT_NE(e.find("pose_ekf '"), std::string::npos) << e;
    EXPECT_NE(e.find("odometry sample holds a NaN"), std::string::npos) << e;
  }
  {
    StageHarness stage("pose_ekf");
    stage.set_input("odometry", twists(0, 0.05));
    stage.run();
    stage.set_input("odometry", twists(0.02, 0.05));
    const std::string e = error_of(stage);
    EXPECT_NE(e.find("odometry stamps run backwards: 0.03 s after 0.05 s"), std::string::npos)
        << e;
  }
  {
    StageHarness stage("pose_ekf");
    stage.set_input("odometry", twists(0, 0.05));
    stage.set_input("visual", visual_at(0.04, std::nan(""), 0));
    EXPECT_NE(error_of(stage).find("visual sample holds a NaN"), std::string::npos);
  }
  {
    StageHarness stage("pose_ekf");
    stage.set_input("odometry", twists(0, 0.05));
    plexus::Odometry v = visual_at(0.04, 0, 0);
    v.frame_id = "odom";
    stage.set_input("visual", v);
    EXPECT_NE(error_of(stage).find("visual poses are in 'odom', not in 'world'"),
              std::string::npos);
  }
  {
    StageHarness stage("pose_ekf");
    stage.set_input("odometry", twists(0, 0.05));
    stage.set_tick_stamp(0.05);
    stage.run();
    stage.set_input("odometry", twists(0.05, 0.1));
    stage.set_tick_stamp(0.04);
    EXPECT_NE(error_of(stage).find("tick stamps run backwards: 0.04 s after 0.05 s"),
              std::string::npos);
  }
}

TEST(PoseEkfStage, GatesAHalfMetreOutlierAndDropsWhatIsOlderThanTheHistory) {
  StageHarness stage("pose_ekf", "{history: 0.5, visual_sigma_xy: 0.03}");
  stage.set_input("odometry", twists(0, 0.05));
  stage.set_input("visual", visual_at(0.03, 0.015, 0));
  stage.run();
  stage.clear_inputs();
  stage.set_input("odometry", twists(0.05, 0.1));
  stage.set_input("visual", visual_at(0.06, 0.03 + 0.5, 0));
  stage.run();
  stage.clear_inputs();
  stage.set_input("odometry", twists(0.1, 1.0));
  stage.run();
  stage.clear_inputs();
  stage.set_input("odometry", twists(1.0, 1.05));
  stage.set_input("visual", visual_at(0.07, 0.035, 0));  // 0.98 s late
  stage.run();
  const auto& c = stage.results().counters();
  EXPECT_EQ(c.at("accepted"), 1);
  EXPECT_EQ(c.at("gated"), 1);
  EXPECT_EQ(c.at("dropped"), 1);
  const auto& innovation = stage.results().series().at("innovation").values();
  ASSERT_EQ(innovation.size(), 2u);
  EXPECT_NEAR(innovation[1], 0.5, 0.02);
  EXPECT_NEAR(stage.output<plexus::Pose>("pose")->world_from_sensor.translation().x(), 0.525, 0.02);
}

TEST(PoseEkfStage, ParametersAreChecked) {
  EXPECT_NE(plexus::testing::params_error("pose_ekf", "{recovery_after: 0}").find("recovery_after"),
            std::string::npos);
  EXPECT_EQ(plexus::testing::params_error("pose_ekf", "{gate: 7.81, history: 0.5}"), "");
}

}  // namespace
}  // namespace plexus::trackers
