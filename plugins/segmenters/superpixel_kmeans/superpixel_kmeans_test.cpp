// superpixel_kmeans_test.cpp — Alg. 1 of seed 001: the fast loop against the textbook one over
// several frames, the continuous seeding, empty clusters, the small cases, and the stage.
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"
#include "superpixel_kmeans.hpp"

namespace plexus::segmenters {
namespace {

using plexus::testing::StageHarness;

// Blobs along a polyline that drifts by `shift` (a moving arm), with some NaN points.
pcl::PointCloud<pcl::PointXYZ> arm_cloud(std::mt19937& rng, std::size_t n, float shift) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 101 == 0) {
      cloud.push_back(pcl::PointXYZ(nan, nan, nan));
      continue;
    }
    const float t = u(rng);
    cloud.push_back(pcl::PointXYZ(t + shift + 0.05f * g(rng), 0.3f * std::sin(3 * t) + 0.05f * g(rng),
                                  1.5f + 0.2f * t + 0.05f * g(rng)));
  }
  return cloud;
}

bool same_means(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i].array() == b[i].array()).all()) return false;
  return true;
}

// Both vector paths: AVX2 (where the CPU has it) and the baseline one.
class SuperpixelKMeansPaths : public plexus::testing::SimdPaths {};
INSTANTIATE_TEST_SUITE_P(Lanes, SuperpixelKMeansPaths, plexus::testing::kSimdPaths);

TEST_P(SuperpixelKMeansPaths, FastEqualsTheTextbookLoopFrameAfterFrame) {
  for (int k : {1, 5, 13, 30, 60}) {  // the means padded to whole vectors, or not
    std::mt19937 rng(static_cast<unsigned>(11 + k));
    KMeansOptions options;
    options.k = k;
    options.max_iterations = 25;
    options.tolerance = 1e-4f;
    ContinuousKMeans fast(options);
    std::vector<Eigen::Vector3f> reference_means;
    std::vector<std::int32_t> fast_of, reference_of;
    std::size_t rescanned = 0, points = 0;
    for (int frame = 0; frame < 6; ++frame) {
      const auto cloud = arm_cloud(rng, 4000, 0.03f * frame);
      const auto a = fast.run(cloud, fast_of);
      const auto b = kmeans_reference(cloud, options, reference_means, reference_of);
      ASSERT_EQ(fast_of, reference_of) << "k " << k << ", frame " << frame;
      ASSERT_TRUE(same_means(fast.means(), reference_means)) << "k " << k << ", frame " << frame;
      EXPECT_EQ(a.iterations, b.iterations);
      EXPECT_EQ(a.converged, b.converged);
      EXPECT_EQ(a.seeded, frame == 0);
      EXPECT_EQ(b.seeded, frame == 0);
      rescanned += fast.rescanned();
      points += cloud.size() * static_cast<std::size_t>(a.iterations);
      for (const auto& m : fast.means()) ASSERT_TRUE(m.allFinite());
    }
    if (k == 30) {
      EXPECT_LT(rescanned, points / 4) << "the bounds must skip most points";
    }
  }
}

TEST(SuperpixelKMeans, ConvergesToAFixedPointOfLloyd) {
  std::mt19937 rng(3);
  const auto cloud = arm_cloud(rng, 3000, 0.0f);
  KMeansOptions options;
  options.k = 8;
  options.max_iterations = 200;
  options.tolerance = 0.0f;
  std::vector<Eigen::Vector3f> means;
  std::vector<std::int32_t> of;
  const auto outcome = kmeans_reference(cloud, options, means, of);
  ASSERT_TRUE(outcome.converged);
  // Each mean is the mean of its points (eq. 8's stationary condition), each point nearest its own.
  for (int i = 0; i < options.k; ++i) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    for (std::size_t j = 0; j < cloud.size(); ++j) {
      if (of[j] != i) continue;
      sum += cloud[j].getVector3fMap().cast<double>();
      ++count;
    }
    ASSERT_GT(count, 0);
    EXPECT_LT((sum / count - means[i].cast<double>()).norm(), 1e-6);
  }
  for (std::size_t j = 0; j < cloud.size(); ++j) {
    if (of[j] < 0) continue;
    const Eigen::Vector3f p = cloud[j].getVector3fMap();
    for (const auto& m : means) EXPECT_LE((p - means[of[j]]).norm(), (p - m).norm() + 1e-6f);
  }
}

TEST(SuperpixelKMeans, MeansAreInheritedAndSeedingIsDeterministic) {
  std::mt19937 rng(5);
  const auto first = arm_cloud(rng, 2000, 0.0f);
  KMeansOptions options;
  options.k = 6;
  options.max_iterations = 1000;
  options.tolerance = 1e-5f;
  EXPECT_TRUE(same_means(kmeans_plus_plus(first, 6, 42), kmeans_plus_plus(first, 6, 42)));
  EXPECT_FALSE(same_means(kmeans_plus_plus(first, 6, 42), kmeans_plus_plus(first, 6, 43)));
  const auto seeded = kmeans_plus_plus(first, 6, options.seed);
  std::set<std::tuple<float, float, float>> distinct;
  for (const auto& m : seeded) distinct.insert({m.x(), m.y(), m.z()});
  EXPECT_EQ(distinct.size(), 6u) << "k-means++ picks distinct points";

  ContinuousKMeans kmeans(options);
  std::vector<std::int32_t> of;
  ASSERT_TRUE(kmeans.run(first, of).converged);
  // The same cloud again: the inherited means are already converged (Remark 4).
  const auto again = kmeans.run(first, of);
  EXPECT_FALSE(again.seeded);
  EXPECT_LE(again.iterations, 2);
  EXPECT_TRUE(again.converged);
}

TEST(SuperpixelKMeans, AnEmptyClusterIsReseededAtTheFarthestPoint) {
  // Two means inherited; all points near mean 0, mean 1 far away: mean 1 gets no point and is
  // re-seeded at the point farthest from mean 0.
  KMeansOptions options;
  options.k = 2;
  options.max_iterations = 1;
  std::vector<Eigen::Vector3f> means = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(100, 0, 0)};
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.push_back(pcl::PointXYZ(0.1f, 0, 0));
  cloud.push_back(pcl::PointXYZ(-0.5f, 0, 0));
  cloud.push_back(pcl::PointXYZ(0, 0.2f, 0));
  std::vector<std::int32_t> of;
  const auto outcome = kmeans_reference(cloud, options, means, of);
  EXPECT_EQ(outcome.reseeded, 1);
  EXPECT_FALSE(outcome.converged);
  EXPECT_EQ(means[1], Eigen::Vector3f(-0.5f, 0, 0));
  EXPECT_TRUE(means[0].allFinite());
  EXPECT_EQ(clusters_of(of, 2).size(), 1u) << "the last assignment had one cluster only";
}

TEST(SuperpixelKMeans, FewPointsAreEachTheirOwnClusterAndNoneIsNoCluster) {
  KMeansOptions options;
  options.k = 5;
  ContinuousKMeans kmeans(options);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.push_back(pcl::PointXYZ(0, 0, 1));
  cloud.push_back(pcl::PointXYZ(nan, 0, 1));
  cloud.push_back(pcl::PointXYZ(1, 0, 1));
  std::vector<std::int32_t> of;
  kmeans.run(cloud, of);
  EXPECT_EQ(of, (std::vector<std::int32_t>{0, -1, 1}));
  EXPECT_EQ(clusters_of(of, 5), (std::vector<std::vector<int>>{{0}, {2}}));
  EXPECT_TRUE(kmeans.means().empty()) << "no means are seeded from fewer than k points";
  kmeans.run(pcl::PointCloud<pcl::PointXYZ>(), of);
  EXPECT_TRUE(of.empty());
  EXPECT_TRUE(clusters_of(of, 5).empty());
}

TEST(SuperpixelKMeansStage, OutputsKClustersAndRecordsIterations) {
  StageHarness stage("superpixel_kmeans", "{k: 4, seed: 3}");
  std::mt19937 rng(9);
  plexus::Cloud cloud;
  cloud.frame_id = "camera";
  cloud.stamp = 1.5;
  cloud.points = arm_cloud(rng, 1000, 0.0f);
  stage.set_input("cloud", cloud);
  stage.run();
  const auto clusters = stage.output<plexus::Clusters>("clusters");
  ASSERT_TRUE(clusters);
  EXPECT_EQ(clusters->indices.size(), 4u);
  EXPECT_EQ(clusters->frame_id, "camera");
  EXPECT_EQ(clusters->stamp, 1.5);
  std::size_t total = 0;
  for (const auto& c : clusters->indices) total += c.size();
  EXPECT_EQ(total, 1000u - 10u) << "every finite point in one cluster";
  const auto& series = stage.results().series();
  EXPECT_GE(series.at("iterations").values().at(0), 1.0);
  EXPECT_EQ(series.at("converged").values().size(), 1u);
  EXPECT_EQ(series.at("clusters").values(), std::vector<double>{4.0});

  plexus::Cloud empty;
  empty.frame_id = "camera";
  stage.set_input("cloud", empty);
  stage.run();
  EXPECT_TRUE(stage.output<plexus::Clusters>("clusters")->indices.empty());
}

TEST(SuperpixelKMeansStage, RefusesBadParameters) {
  EXPECT_THROW(StageHarness("superpixel_kmeans", "{k: 0}"), plexus::Error);
  EXPECT_THROW(StageHarness("superpixel_kmeans", "{max_iterations: 0}"), plexus::Error);
  EXPECT_THROW(StageHarness("superpixel_kmeans", "{tolerance: -0.1}"), plexus::Error);
}

}  // namespace
}  // namespace plexus::segmenters
