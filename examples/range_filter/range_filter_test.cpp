// examples/range_filter/range_filter_test.cpp — the range_filter stage as a pipeline loads it.
//
// StageHarness loads it from the plugin this project builds: plexus_add_plugin_test puts that
// folder on PLEXUS_PLUGIN_PATH. Run with `ctest --test-dir <build folder>`.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <plexus/error.hpp>
#include <plexus/testing/gtest.hpp>
#include <plexus/types/cloud.hpp>

namespace plexus::filters {
namespace {

using plexus::testing::StageHarness;

// The message of the plexus::Error making a range_filter with these parameters throws, or "".
std::string params_error(const std::string& params_yaml) {
  return plexus::testing::params_error("range_filter", params_yaml);
}

// Points 0.2, 1, 2.5, 3.5 and 5 m from the sensor in five directions, and one the sensor
// missed.
Cloud camera_cloud() {
  Cloud cloud;
  cloud.frame_id = "camera";
  cloud.stamp = 4.5;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.points.push_back(pcl::PointXYZ(0.0f, 0.0f, 0.2f));
  cloud.points.push_back(pcl::PointXYZ(1.0f, 0.0f, 0.0f));
  cloud.points.push_back(pcl::PointXYZ(0.0f, -2.5f, 0.0f));
  cloud.points.push_back(pcl::PointXYZ(nan, nan, nan));
  cloud.points.push_back(pcl::PointXYZ(0.0f, 2.1f, 2.8f));
  cloud.points.push_back(pcl::PointXYZ(-3.0f, 0.0f, 4.0f));
  return cloud;
}

float range_of(const pcl::PointXYZ& p) { return std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z); }

TEST(RangeFilter, KeepsOnlyThePointsWithinTheBand) {
  StageHarness filter("range_filter", "{min_range: 0.5, max_range: 3}");
  filter.set_input("cloud", camera_cloud());
  filter.run();
  const auto out = filter.output<Cloud>("cloud");
  ASSERT_TRUE(out);
  ASSERT_EQ(out->size(), 2u);
  EXPECT_FLOAT_EQ(range_of(out->points[0]), 1.0f);
  EXPECT_FLOAT_EQ(range_of(out->points[1]), 2.5f);
  EXPECT_EQ(out->frame_id, "camera");
  EXPECT_EQ(out->stamp, 4.5);
  EXPECT_EQ(filter.results().series().at("kept").values(), std::vector<double>{2.0});
}

TEST(RangeFilter, TheDefaultsKeepThePointsFrom30CmTo4M) {
  StageHarness filter("range_filter");
  filter.set_input("cloud", camera_cloud());
  filter.run();
  const auto out = filter.output<Cloud>("cloud");
  ASSERT_EQ(out->size(), 3u);
  EXPECT_FLOAT_EQ(range_of(out->points[2]), 3.5f);
}

TEST(RangeFilter, KeepsThePointsOnTheBandsEdges) {
  StageHarness filter("range_filter", "{min_range: 1, max_range: 2.5}");
  filter.set_input("cloud", camera_cloud());
  filter.run();
  const auto out = filter.output<Cloud>("cloud");
  ASSERT_EQ(out->size(), 2u);
  EXPECT_EQ(range_of(out->points[0]), 1.0f);
  EXPECT_EQ(range_of(out->points[1]), 2.5f);
}

TEST(RangeFilter, RefusesABandWhoseMinimumIsNotBelowItsMaximum) {
  const std::string reversed = params_error("{min_range: 3, max_range: 1}");
  EXPECT_NE(reversed.find("must be greater than min_range"), std::string::npos) << reversed;
  EXPECT_NE(params_error("{min_range: 2, max_range: 2}").find("must be greater than min_range"),
            std::string::npos);
  EXPECT_EQ(params_error("{min_range: 1.9, max_range: 2}"), "");
}

TEST(RangeFilter, RefusesANegativeRangeAndAnUnknownParameter) {
  EXPECT_NE(params_error("{min_range: -1}").find("min_range"), std::string::npos);
  EXPECT_NE(params_error("{max_rang: 2}").find("max_rang"), std::string::npos);
}

TEST(RangeFilter, RefusesAWorldFrameCloud) {
  StageHarness filter("range_filter");
  Cloud world = camera_cloud();
  world.frame_id = kWorldFrame;
  filter.set_input("cloud", world);
  try {
    filter.run();
    FAIL() << "a world-frame cloud went through";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("camera-frame cloud"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace plexus::filters
