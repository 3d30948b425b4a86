// imu_csv_test.cpp — IMU samples batched by the clock's ticks, columns found by name, and the
// file errors with their line.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/testing/stage_harness.hpp"
#include "plexus/types/imu.hpp"

namespace {

using plexus::testing::ScratchDir;
using plexus::testing::StageHarness;

std::filesystem::path write(const ScratchDir& dir, const std::string& text) {
  std::ofstream(dir / "imu.csv") << text;
  return dir / "imu.csv";
}

// 200 Hz from 0 to 0.095 s; gz = the sample's index, az = 9.81.
std::string imu_table() {
  std::string text = "# a D435i\nstamp,ax,ay,az,gx,gy,gz,temperature\n";
  for (int i = 0; i < 20; ++i)
    text += std::to_string(0.005 * i) + ",0,0,9.81,0,0," + std::to_string(i) + ",31\n";
  return text;
}

TEST(ImuCsv, EachTickEmitsTheSamplesSinceThePreviousTick) {
  ScratchDir dir;
  StageHarness imu("imu_csv", "{path: " + write(dir, imu_table()).string() + "}");
  std::vector<std::size_t> counts;
  for (double tick : {0.0, 1.0 / 30, 2.0 / 30}) {  // a 30 Hz camera
    imu.set_tick_stamp(tick);
    imu.run();
    const auto out = imu.output<plexus::ImuSamples>("imu");
    counts.push_back(out->samples.size());
    for (const auto& s : out->samples) {
      EXPECT_GT(s.stamp, out->from);
      EXPECT_LE(s.stamp, out->to);
      EXPECT_DOUBLE_EQ(s.linear_acceleration.z(), 9.81);
      EXPECT_DOUBLE_EQ(s.angular_velocity.z(), std::round(s.stamp / 0.005));
    }
  }
  // (−inf, 0]: sample 0; (0, 0.0333]: 1–6; (0.0333, 0.0667]: 7–13.
  EXPECT_EQ(counts, (std::vector<std::size_t>{1, 6, 7}));
  imu.set_tick_stamp(0.1);
  imu.run();
  EXPECT_EQ(imu.output<plexus::ImuSamples>("imu")->samples.size(), 6u);  // 14–19
  imu.set_tick_stamp(0.2);
  imu.run();
  EXPECT_TRUE(imu.ended());
}

TEST(ImuCsv, AccelerometerColumnsAreOptional) {
  ScratchDir dir;
  StageHarness imu("imu_csv", "{path: " + write(dir, "stamp,gx,gy,gz\n0.1,1,2,3\n").string() + "}");
  imu.run();  // no clock: one sample per tick, stamping it
  EXPECT_EQ(imu.stamp(), 0.1);
  const auto out = imu.output<plexus::ImuSamples>("imu");
  ASSERT_EQ(out->samples.size(), 1u);
  EXPECT_EQ(out->samples[0].angular_velocity, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(out->samples[0].linear_acceleration, Eigen::Vector3d::Zero());
}

TEST(ImuCsv, BadTablesAreErrorsWithTheirLine) {
  ScratchDir dir;
  auto message = [&](const std::string& text) {
    try {
      StageHarness imu("imu_csv", "{path: " + write(dir, text).string() + "}");
      return std::string("no error");
    } catch (const plexus::Error& e) {
      return std::string(e.what());
    }
  };
  EXPECT_NE(message("stamp,gx,gy\n0,1,2\n").find("no column 'gz' in the header (it has gx, gy)"),
            std::string::npos) << message("stamp,gx,gy\n0,1,2\n");
  EXPECT_NE(message("stamp,gx,gy,gz\n0,1,2,x\n").find("imu.csv:2: column 'gz': 'x' is not a number"),
            std::string::npos) << message("stamp,gx,gy,gz\n0,1,2,x\n");
  EXPECT_NE(message("stamp,gx,gy,gz\n1,0,0,0\n0.5,0,0,0\n").find("imu.csv:3: stamp 0.5 does not increase"),
            std::string::npos);
  EXPECT_NE(message("gx,gy,gz\n0,0,0\n").find("no `stamp` column"), std::string::npos);
  EXPECT_NE(message("stamp,gx,gy,gz,ax\n0,0,0,0,1\n").find("no column 'ay'"), std::string::npos);
}

}  // namespace
