// segments_pcd_test.cpp — labels over the original points (directly and through voxel_of), the
// PCD files (read back by pcl::io::loadPCDFile and pcd_sequence), names in frame order, errors.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <pcl/io/pcd_io.h>

#include "plexus/error.hpp"
#include "plexus/frame_files.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"
#include "plexus/types/index_map.hpp"
#include "plexus/types/labels.hpp"
#include "segments_pcd.hpp"

namespace plexus::sinks {
namespace {

namespace fs = std::filesystem;
using plexus::testing::file_names;
using plexus::testing::ScratchDir;
using plexus::testing::StageHarness;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// 4 x 3 organized, point 5 NaN.
std::shared_ptr<const plexus::Cloud> organized_cloud() {
  auto cloud = std::make_shared<plexus::Cloud>();
  cloud->points = pcl::PointCloud<pcl::PointXYZ>(4, 3);
  for (int i = 0; i < 12; ++i) cloud->points[i] = pcl::PointXYZ(0.1f * i, -0.2f * i, 1.f + i);
  cloud->points[5] = pcl::PointXYZ(kNaN, kNaN, kNaN);
  cloud->points.is_dense = false;
  cloud->frame_id = "camera";
  return cloud;
}

// Reads every file of `dir` with the pcd_sequence source, in its (name) order.
std::vector<std::pair<std::shared_ptr<const plexus::Cloud>, std::shared_ptr<const plexus::Labels>>>
replay(const fs::path& dir) {
  StageHarness source("pcd_sequence", "{path: " + dir.string() + "}");
  std::vector<std::pair<std::shared_ptr<const plexus::Cloud>,
                        std::shared_ptr<const plexus::Labels>>> frames;
  for (;;) {
    source.run();
    if (source.ended()) break;
    frames.emplace_back(source.output<plexus::Cloud>("cloud"),
                        source.output<plexus::Labels>("labels"));
  }
  return frames;
}

TEST(SegmentsPcd, WritesLabelsOverTheOriginalPointsThatPclReads) {
  const ScratchDir scratch;
  const fs::path& dir = scratch.path();
  const auto cloud = organized_cloud();
  plexus::Clusters clusters;
  clusters.cloud = cloud;
  clusters.indices = {{0, 1, 2, 5, 7}, {9, 10}, {3}};  // 5 is NaN: labelled 0 anyway

  StageHarness sink("segments_pcd", "{path: out}", dir);
  sink.set_input<plexus::Cloud>("cloud", cloud);
  sink.set_input("clusters", clusters);
  sink.run();
  sink.finish();
  EXPECT_EQ(sink.results().counters().at("files"), 1);
  EXPECT_EQ(std::get<std::string>(sink.results().summaries().at("path")), (dir / "out").string());
  EXPECT_EQ(file_names(dir / "out"), std::vector<std::string>{"frame_000000.pcd"})
      << "and no temporary file left";

  pcl::PointCloud<pcl::PointXYZL> read;
  ASSERT_EQ(pcl::io::loadPCDFile((dir / "out" / "frame_000000.pcd").string(), read), 0);
  ASSERT_EQ(read.width, 4u);
  ASSERT_EQ(read.height, 3u);
  const std::vector<std::uint32_t> expected{1, 1, 1, 3, 0, 0, 0, 1, 0, 2, 2, 0};
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(read[i].label, expected[i]) << i;
    if (i == 5) {
      EXPECT_TRUE(std::isnan(read[i].x) && std::isnan(read[i].y) && std::isnan(read[i].z));
    } else {
      EXPECT_EQ(read[i].x, cloud->points[i].x) << i;
      EXPECT_EQ(read[i].y, cloud->points[i].y) << i;
      EXPECT_EQ(read[i].z, cloud->points[i].z) << i;
    }
  }

  const auto frames = replay(dir / "out");
  ASSERT_EQ(frames.size(), 1u);
  ASSERT_TRUE(frames[0].second);
  EXPECT_EQ(frames[0].second->values, expected);
  EXPECT_EQ(frames[0].first->points.width, 4u);
  EXPECT_EQ(frames[0].first->points.height, 3u);
}

// labels_pcd: the categories of a region of interest over the original points, 0 outside it.
TEST(LabelsPcd, LiftsTheLabelsOfASubsetThroughItsIndexMap) {
  const ScratchDir scratch;
  const fs::path& dir = scratch.path();
  const auto cloud = organized_cloud();
  plexus::IndexMap roi;  // points 1, 5 (NaN), 6 and 11 are in the ROI, in that order
  roi.target.assign(12, -1);
  roi.target[1] = 0;
  roi.target[5] = 1;
  roi.target[6] = 2;
  roi.target[11] = 3;
  roi.target_size = 4;
  plexus::Labels categories;
  categories.values = {1, 2, 5, 6};
  StageHarness sink("labels_pcd", "{path: cats}", dir);
  sink.set_input<plexus::Cloud>("cloud", cloud);
  sink.set_input("labels", categories);
  sink.set_input("index_map", roi);
  sink.run();
  sink.finish();
  const auto frames = replay(dir / "cats");
  ASSERT_EQ(frames.size(), 1u);
  std::vector<std::uint32_t> expected(12, 0);
  expected[1] = 1;
  expected[6] = 5;
  expected[11] = 6;  // point 5 is NaN: 0
  EXPECT_EQ(frames[0].second->values, expected);

  // Without the map the labels must cover the cloud.
  StageHarness direct("labels_pcd", "{path: direct}", dir);
  direct.set_input<plexus::Cloud>("cloud", cloud);
  direct.set_input("labels", categories);
  try {
    direct.run();
    ADD_FAILURE() << "4 labels for 12 points were accepted";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("labels_pcd: the labels hold 4 values but the cloud "
                                         "has 12 points; when they label a subset"),
              std::string::npos) << e.what();
  }
  roi.target[11] = 9;  // beyond the 4 ROI points
  StageHarness broken("labels_pcd", "{path: broken}", dir);
  broken.set_input<plexus::Cloud>("cloud", cloud);
  broken.set_input("labels", categories);
  broken.set_input("index_map", roi);
  EXPECT_THROW(broken.run(), plexus::Error);
}

TEST(SegmentsPcd, LiftsLabelsThroughVoxelOf) {
  const ScratchDir scratch;
  const fs::path& dir = scratch.path();
  // Two 3 cm blobs of 2 mm points 10 cm apart, and one NaN point.
  auto cloud = std::make_shared<plexus::Cloud>();
  for (int blob = 0; blob < 2; ++blob)
    for (int i = 0; i < 15; ++i)
      for (int j = 0; j < 15; ++j)
        cloud->points.push_back(pcl::PointXYZ(0.1f * blob + 0.002f * i + 0.0005f,
                                              0.002f * j + 0.0005f, 1.0005f));
  cloud->points.push_back(pcl::PointXYZ(kNaN, kNaN, kNaN));
  cloud->points.width = static_cast<std::uint32_t>(cloud->points.size());
  cloud->points.height = 1;
  cloud->points.is_dense = false;
  cloud->frame_id = "camera";

  StageHarness voxel("voxel_grid", "{leaf: 0.01}");
  voxel.set_input<plexus::Cloud>("cloud", cloud);
  voxel.run();
  const auto voxels = voxel.output<plexus::Cloud>("cloud");
  const auto voxel_of = voxel.output<plexus::IndexMap>("voxel_of");
  ASSERT_TRUE(voxels && voxel_of);
  ASSERT_EQ(voxels->size(), 18u) << "3 x 3 voxels per blob";

  // Cluster 1: the first blob's voxels but one; cluster 2: the second blob's. One voxel unlabelled.
  plexus::Clusters clusters;
  clusters.cloud = voxels;
  clusters.indices.resize(2);
  int skipped = -1;
  for (int v = 0; v < static_cast<int>(voxels->size()); ++v) {
    if (voxels->points[v].x > 0.05f) {
      clusters.indices[1].push_back(v);
    } else if (skipped < 0) {
      skipped = v;
    } else {
      clusters.indices[0].push_back(v);
    }
  }
  std::vector<std::uint32_t> expected(cloud->size(), 0);
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const int v = voxel_of->target[i];
    if (v < 0 || v == skipped) continue;
    expected[i] = voxels->points[v].x > 0.05f ? 2 : 1;
  }
  EXPECT_EQ(std::count(expected.begin(), expected.end(), 0u), 1 + 25) << "NaN + skipped voxel";

  StageHarness sink("segments_pcd", "{path: lifted}", dir);
  sink.set_input<plexus::Cloud>("cloud", cloud);
  sink.set_input("clusters", clusters);
  sink.set_input<plexus::IndexMap>("voxel_of", voxel_of);
  sink.run();

  const auto frames = replay(dir / "lifted");
  ASSERT_EQ(frames.size(), 1u);
  ASSERT_TRUE(frames[0].second);
  EXPECT_EQ(frames[0].second->values, expected);
  ASSERT_EQ(frames[0].first->size(), cloud->size());
  for (std::size_t i = 0; i + 1 < cloud->size(); ++i)
    EXPECT_EQ(frames[0].first->points[i].x, cloud->points[i].x) << "original points, in order";

  pcl::PointCloud<pcl::PointXYZL> read;
  ASSERT_EQ(pcl::io::loadPCDFile((dir / "lifted" / "frame_000000.pcd").string(), read), 0);
  ASSERT_EQ(read.size(), cloud->size());
  for (std::size_t i = 0; i < read.size(); ++i) EXPECT_EQ(read[i].label, expected[i]) << i;
}

TEST(SegmentsPcd, NameOrderIsFrameOrder) {
  const ScratchDir scratch;
  const fs::path& dir = scratch.path();
  {
    StageHarness sink("segments_pcd", "{path: " + (dir / "a" / "b").string() + "}");
    for (int frame = 0; frame < 12; ++frame) {
      // Frame k: k + 1 points, all in one cluster.
      auto cloud = std::make_shared<plexus::Cloud>();
      for (int i = 0; i <= frame; ++i) cloud->points.push_back(pcl::PointXYZ(i, frame, 1.f));
      cloud->points.width = static_cast<std::uint32_t>(frame + 1);
      cloud->points.height = 1;
      plexus::Clusters clusters;
      clusters.cloud = cloud;
      clusters.indices.emplace_back();
      for (int i = 0; i <= frame; ++i) clusters.indices[0].push_back(i);
      sink.set_input<plexus::Cloud>("cloud", cloud);
      sink.set_input("clusters", clusters);
      sink.run();
    }
    EXPECT_EQ(sink.results().counters().at("files"), 12);
  }
  const std::vector<std::string> names = file_names(dir / "a" / "b");
  ASSERT_EQ(names.size(), 12u) << "the nested folder was created";
  EXPECT_EQ(names.front(), "frame_000000.pcd");
  EXPECT_EQ(names.back(), "frame_000011.pcd");
  const auto frames = replay(dir / "a" / "b");
  ASSERT_EQ(frames.size(), 12u);
  for (std::size_t k = 0; k < 12; ++k) {
    ASSERT_EQ(frames[k].first->size(), k + 1) << "frame " << k;
    EXPECT_EQ(frames[k].first->points[0].y, static_cast<float>(k));
    EXPECT_EQ(frames[k].second->values, std::vector<std::uint32_t>(k + 1, 1u));
  }
  EXPECT_EQ(plexus::frame_file_name(123456, "pcd"), "frame_123456.pcd");
}

std::string sink_error(const std::shared_ptr<const plexus::Cloud>& cloud,
                       const plexus::Clusters& clusters,
                       const std::shared_ptr<const plexus::IndexMap>& voxel_of = nullptr) {
  const ScratchDir scratch;
  const fs::path& dir = scratch.path();
  std::string message;
  try {
    StageHarness sink("segments_pcd", "{}", dir);
    sink.set_input<plexus::Cloud>("cloud", cloud);
    sink.set_input("clusters", clusters);
    if (voxel_of) sink.set_input<plexus::IndexMap>("voxel_of", voxel_of);
    sink.run();
  } catch (const plexus::Error& e) {
    message = e.what();
  }
  EXPECT_TRUE(!message.empty() || fs::exists(dir / "segments" / "frame_000000.pcd"));
  return message;
}

TEST(SegmentsPcd, ClustersOfAnotherCloudNeedVoxelOf) {
  const auto cloud = organized_cloud();
  auto other = std::make_shared<plexus::Cloud>();
  other->points.resize(5);
  plexus::Clusters clusters;
  clusters.cloud = other;
  clusters.indices = {{0, 1, 2}};
  const std::string message = sink_error(cloud, clusters);
  EXPECT_NE(message.find("connect voxel_of"), std::string::npos) << message;
  EXPECT_NE(message.find("5 points"), std::string::npos) << message;

  // A cloud of the same size (a copy) is taken as the same points.
  auto copy = std::make_shared<plexus::Cloud>(*cloud);
  clusters.cloud = copy;
  EXPECT_EQ(sink_error(cloud, clusters), "");

  clusters.cloud = cloud;
  clusters.indices = {{0, 12}};
  EXPECT_NE(sink_error(cloud, clusters).find("index 12"), std::string::npos);

  // voxel_of must map the cloud's points into the clusters' cloud.
  auto map = std::make_shared<plexus::IndexMap>();
  map->target.assign(7, 0);
  map->target_size = 5;
  clusters.cloud = other;
  clusters.indices = {{0}};
  EXPECT_NE(sink_error(cloud, clusters, map).find("voxel_of maps 7 points"), std::string::npos);
  map->target.assign(12, 0);
  map->target_size = 4;
  EXPECT_NE(sink_error(cloud, clusters, map).find("maps into one of 4"), std::string::npos);
}

TEST(SegmentsPcd, NanPointsAreLabelledZero) {
  const auto cloud = organized_cloud();
  std::vector<std::uint32_t> labels;
  plexus::Clusters clusters;
  clusters.cloud = cloud;
  clusters.indices = {{4, 5, 6}};
  plexus::sinks::segment_labels(*cloud, clusters, nullptr, labels);
  EXPECT_EQ(labels[4], 1u);
  EXPECT_EQ(labels[5], 0u);
  EXPECT_EQ(labels[6], 1u);

  // Through voxel_of: a NaN point has target -1 and keeps 0; a (corrupt) map sending it to a
  // labelled voxel still gives 0.
  plexus::IndexMap map;
  map.target.assign(12, 0);
  map.target[5] = -1;
  map.target_size = 1;
  plexus::Clusters one_voxel;
  one_voxel.indices = {{0}};
  plexus::sinks::segment_labels(*cloud, one_voxel, &map, labels);
  EXPECT_EQ(std::count(labels.begin(), labels.end(), 1u), 11);
  EXPECT_EQ(labels[5], 0u);
  map.target[5] = 0;
  plexus::sinks::segment_labels(*cloud, one_voxel, &map, labels);
  EXPECT_EQ(labels[5], 0u);
}

TEST(SegmentsPcd, WriterRefusesMismatchedLabels) {
  plexus::BinaryPcdWriter writer;
  const ScratchDir scratch;
  const fs::path& dir = scratch.path();
  const std::vector<std::uint32_t> two = {1, 2}, twelve(12, 0);
  EXPECT_THROW(writer.write(dir / "x.pcd", organized_cloud()->points, &two, "test"),
               plexus::Error);
  EXPECT_FALSE(fs::exists(dir / "x.pcd"));
  EXPECT_THROW(writer.write(dir / "missing" / "x.pcd", organized_cloud()->points, &twelve, "test"),
               plexus::Error);
}

}  // namespace
}  // namespace plexus::sinks
