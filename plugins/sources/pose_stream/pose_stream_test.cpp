// pose_stream_test.cpp — a trajectory replayed at the clock's ticks: batches in
// (previous tick, this tick], a delay, the end of the stream, playing as the clock, and the
// file errors with their line.
#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/testing/stage_harness.hpp"
#include "plexus/types/odometry.hpp"

namespace {

using plexus::testing::ScratchDir;
using plexus::testing::StageHarness;

std::filesystem::path write(const ScratchDir& dir, const std::string& name,
                            const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

// 10 Hz samples from 1.0 to 1.9 s, moving 0.1 m along x each.
std::string trajectory() {
  std::string text = "# timestamp tx ty tz qx qy qz qw\n";
  for (int i = 0; i < 10; ++i)
    text += std::to_string(1.0 + 0.1 * i) + " " + std::to_string(0.1 * i) + " 0 0 0 0 0 1\n";
  return text;
}

std::string params(const std::filesystem::path& file, const std::string& more = "") {
  return "{path: " + file.string() + (more.empty() ? "" : ", " + more) + "}";
}

std::vector<double> stamps_of(const plexus::Odometry& o) {
  std::vector<double> s;
  for (const auto& sample : o.samples) s.push_back(sample.stamp);
  return s;
}

TEST(PoseStream, EachTickEmitsTheSamplesSinceThePreviousTick) {
  ScratchDir dir;
  const auto file = write(dir, "traj.txt", trajectory());
  StageHarness stream("pose_stream", params(file, "frame_id: world, position_sigma: 0.03"));
  // A 3.3 Hz camera: ticks at 1.05, 1.35, 1.65, 1.95, 2.25 s.
  std::vector<std::size_t> counts;
  for (double tick : {1.05, 1.35, 1.65, 1.95}) {
    stream.set_tick_stamp(tick);
    stream.run();
    ASSERT_FALSE(stream.ended());
    const auto out = stream.output<plexus::Odometry>("poses");
    counts.push_back(out->samples.size());
    for (double s : stamps_of(*out)) {
      EXPECT_GT(s, out->from);
      EXPECT_LE(s, out->to);
    }
    EXPECT_DOUBLE_EQ(out->to, tick);
    EXPECT_EQ(out->frame_id, "world");
  }
  // (−inf, 1.05]: 1.0; (1.05, 1.35]: 1.1 1.2 1.3; (1.35, 1.65]: 1.4 1.5 1.6; (1.65, 1.95]: 1.7–1.9.
  EXPECT_EQ(counts, (std::vector<std::size_t>{1, 3, 3, 3}));
  stream.set_tick_stamp(2.25);
  stream.run();
  EXPECT_TRUE(stream.ended()) << "every sample was delivered: the stream ran dry";

  // The poses and their covariance.
  StageHarness again("pose_stream", params(file, "position_sigma: 0.03, rotation_sigma: 0.01"));
  again.set_tick_stamp(1.25);
  again.run();
  const auto out = again.output<plexus::Odometry>("poses");
  ASSERT_EQ(out->samples.size(), 3u);
  EXPECT_NEAR(out->samples[2].pose.translation().x(), 0.2, 1e-9);
  EXPECT_NEAR(out->samples[2].pose_covariance(0, 0), 0.03 * 0.03, 1e-15);
  EXPECT_NEAR(out->samples[2].pose_covariance(5, 5), 1e-4, 1e-15);
  EXPECT_EQ(out->frame_id, "odom");
  EXPECT_EQ(out->child_frame_id, "base");
}

TEST(PoseStream, ADelayedSampleArrivesLateWithItsOwnStamp) {
  ScratchDir dir;
  const auto file = write(dir, "traj.txt", trajectory());
  StageHarness stream("pose_stream", params(file, "delay: 0.1, time_offset: 10"));
  stream.set_tick_stamp(11.05);  // 11.0 + 0.1 > 11.05: not yet
  stream.run();
  EXPECT_TRUE(stream.output<plexus::Odometry>("poses")->samples.empty());
  stream.set_tick_stamp(11.15);  // 11.0 has arrived (11.1 has not: 11.2 > 11.15)
  stream.run();
  EXPECT_EQ(stamps_of(*stream.output<plexus::Odometry>("poses")), (std::vector<double>{11.0}));
}

TEST(PoseStream, WithoutAClockItPlaysOneSamplePerTickAndStampsIt) {
  ScratchDir dir;
  const auto file = write(dir, "traj.txt", trajectory());
  StageHarness stream("pose_stream", params(file));
  for (int i = 0; i < 10; ++i) {
    stream.run();
    ASSERT_FALSE(stream.ended());
    ASSERT_TRUE(stream.stamp());
    EXPECT_NEAR(*stream.stamp(), 1.0 + 0.1 * i, 1e-9);
    EXPECT_EQ(stream.output<plexus::Odometry>("poses")->samples.size(), 1u);
  }
  stream.run();
  EXPECT_TRUE(stream.ended());
}

TEST(PoseStream, TimeRunningBackIsAnError) {
  ScratchDir dir;
  const auto file = write(dir, "traj.txt", trajectory());
  StageHarness stream("pose_stream", params(file));
  stream.set_tick_stamp(1.5);
  stream.run();
  stream.set_tick_stamp(1.2);
  try {
    stream.run();
    FAIL() << "no error";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("time ran back"), std::string::npos) << e.what();
  }
}

TEST(PoseStream, BadFilesAreErrorsWithTheirLine) {
  ScratchDir dir;
  auto message = [&](const std::string& text) {
    const auto file = write(dir, "bad.txt", text);
    try {
      StageHarness stream("pose_stream", params(file));
      return std::string("no error");
    } catch (const plexus::Error& e) {
      return std::string(e.what());
    }
  };
  EXPECT_NE(message("1.0 0 0 0 0 0 0 1\n1.0 0 0 0 0 0 0 1\n").find("bad.txt:2: stamp 1 does not increase"),
            std::string::npos) << message("1.0 0 0 0 0 0 0 1\n1.0 0 0 0 0 0 0 1\n");
  EXPECT_NE(message("1.0 0 0 0 0 0 0 1\n1.1 0 0 zero 0 0 0 1\n").find("bad.txt:2:"), std::string::npos);
  EXPECT_NE(message("0 0 0 0 0 0 1\n").find("a pose without a stamp"), std::string::npos);
  EXPECT_NE(message("1.0 0 0 0 0 0 0 2\n").find("bad.txt:1: quaternion"), std::string::npos);
  EXPECT_NE(message("# nothing\n").find("holds no pose"), std::string::npos);
}

}  // namespace
