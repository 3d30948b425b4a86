// trajectory_tum_test.cpp — the TUM line format, and the sink through StageHarness: the file
// parses back to the poses written (to the printed precision), whole lines only, from `pose` or
// from `poses`, and both or neither connected refused.
#include "tum_line.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/odometry.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::sinks {
namespace {

using plexus::testing::ScratchDir;
using plexus::testing::StageHarness;

struct TumPose {
  double stamp;
  Eigen::Vector3d t;
  Eigen::Quaterniond q;
};

Eigen::Isometry3d planar(double x, double y, double yaw) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translate(Eigen::Vector3d(x, y, 0.1));
  p.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return p;
}

// The file's lines parsed as evo does (8 numbers each); fails on a partial last line.
std::vector<TumPose> read_tum(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(all.empty() || all.back() == '\n') << "the last line is not whole";
  std::vector<TumPose> out;
  std::istringstream lines(all);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    double v[8];
    for (double& x : v) EXPECT_TRUE(static_cast<bool>(fields >> x)) << line;
    std::string rest;
    EXPECT_FALSE(static_cast<bool>(fields >> rest)) << "more than 8 numbers: " << line;
    out.push_back({v[0], {v[1], v[2], v[3]}, Eigen::Quaterniond(v[7], v[4], v[5], v[6])});
  }
  return out;
}

void expect_same(const TumPose& read, double stamp, const Eigen::Isometry3d& pose) {
  EXPECT_NEAR(read.stamp, stamp, 0.5e-9);
  EXPECT_LE((read.t - pose.translation()).cwiseAbs().maxCoeff(), 0.5e-6 + 1e-12);
  Eigen::Quaterniond q(pose.rotation());
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  EXPECT_LE((read.q.coeffs() - q.coeffs()).cwiseAbs().maxCoeff(), 0.5e-6 + 1e-12);
  EXPECT_GE(read.q.w(), 0.0);
}

TEST(TumLine, FixedDecimals) {
  EXPECT_EQ(tum_line(12.5, planar(1, 2, M_PI / 4), "t"),
            "12.500000000 1.000000 2.000000 0.100000 0.000000 0.000000 0.382683 0.923880\n");
}

TEST(TumLine, OneRotationOneSign) {
  // yaw 3 pi / 2 is yaw -pi / 2: Eigen may give either sign of the quaternion, the line one.
  EXPECT_EQ(tum_line(0, planar(0, 0, 1.5 * M_PI), "t"), tum_line(0, planar(0, 0, -M_PI / 2), "t"));
}

TEST(TumLine, RefusesNaN) {
  EXPECT_THROW(tum_line(NAN, planar(0, 0, 0), "t"), plexus::Error);
  EXPECT_THROW(tum_line(1, planar(NAN, 0, 0), "t"), plexus::Error);
}

TEST(TrajectoryTumStage, PosesParseBackFromPose) {
  ScratchDir dir;
  std::vector<std::pair<double, Eigen::Isometry3d>> written;
  {
    StageHarness sink("trajectory_tum", "{path: g1/est.txt}", dir.path());
    for (int i = 0; i < 50; ++i) {
      plexus::Pose p;
      p.stamp = 1700000000.0 + i / 30.0;
      p.world_from_sensor = planar(0.0123456789 * i, -0.3 * std::sin(i * 0.1), 0.07 * i);
      written.emplace_back(p.stamp, p.world_from_sensor);
      sink.set_input("pose", p);
      sink.run();
    }
    sink.finish();
    EXPECT_EQ(sink.results().counters().at("poses"), 50);
  }
  const std::vector<TumPose> read = read_tum(dir / "g1" / "est.txt");
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i)
    expect_same(read[i], written[i].first, written[i].second);
}

TEST(TrajectoryTumStage, EverySampleOfTheBatchesWithAPose) {
  ScratchDir dir;
  StageHarness sink("trajectory_tum", "{}", dir.path());
  plexus::Odometry batch;
  batch.frame_id = "world";
  for (int i = 0; i < 4; ++i) {
    plexus::OdometrySample s;
    s.stamp = 0.01 * (i + 1);
    s.pose = planar(i, 0, 0);
    s.has_pose = i != 2;  // a twist-only sample writes no line
    batch.samples.push_back(s);
  }
  sink.set_input("poses", batch);
  sink.run();
  sink.set_input("poses", plexus::Odometry{});  // an empty batch: nothing this tick
  sink.run();
  sink.finish();
  const std::vector<TumPose> read = read_tum(dir / "trajectory.txt");
  ASSERT_EQ(read.size(), 3u);
  expect_same(read[2], 0.04, planar(3, 0, 0));
  EXPECT_EQ(sink.results().counters().at("samples_without_pose"), 1);
}

TEST(TrajectoryTumStage, BothInputsAreRefused) {
  ScratchDir dir;
  StageHarness sink("trajectory_tum", "{}", dir.path());
  sink.set_input("pose", plexus::Pose{});
  sink.set_input("poses", plexus::Odometry{});
  try {
    sink.run();
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("connect exactly one"), std::string::npos) << e.what();
  }
}

TEST(TrajectoryTumStage, NeitherInputIsAnErrorAtTheEnd) {
  ScratchDir dir;
  StageHarness sink("trajectory_tum", "{}", dir.path());
  sink.run();
  sink.run();
  try {
    sink.finish();
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("neither 'pose' nor 'poses' carried data in 2 ticks"),
              std::string::npos)
        << e.what();
  }
}

TEST(TrajectoryTumStage, MixingTheInputsIsRefused) {
  ScratchDir dir;
  StageHarness sink("trajectory_tum", "{}", dir.path());
  plexus::Pose p;
  p.stamp = 1.0;
  sink.set_input("pose", p);
  sink.run();
  sink.clear_inputs();
  plexus::Odometry batch;
  batch.frame_id = "world";
  plexus::OdometrySample s;
  s.stamp = 2.0;
  batch.samples.push_back(s);
  sink.set_input("poses", batch);
  EXPECT_THROW(sink.run(), plexus::Error);  // 'pose' carried the first tick's
  sink.finish();
  EXPECT_EQ(read_tum(dir / "trajectory.txt").size(), 1u);
}

TEST(TrajectoryTumStage, AStampThatDoesNotIncreaseIsRefused) {
  ScratchDir dir;
  StageHarness sink("trajectory_tum", "{}", dir.path());
  plexus::Odometry batch;
  batch.frame_id = "world";
  plexus::OdometrySample s;
  s.stamp = 2.0;
  batch.samples.push_back(s);
  s.stamp = 3.0;
  batch.samples.push_back(s);
  s.stamp = 3.0;
  batch.samples.push_back(s);
  sink.set_input("poses", batch);
  try {
    sink.run();
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("stamp 3.000000000 does not follow 3.000000000"),
              std::string::npos)
        << e.what();
  }
  sink.finish();
  EXPECT_EQ(read_tum(dir / "trajectory.txt").size(), 0u);  // none of the tick's lines
}

}  // namespace
}  // namespace plexus::sinks
