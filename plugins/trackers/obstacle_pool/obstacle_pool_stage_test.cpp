// obstacle_pool_stage_test.cpp — the obstacle_pool tracker as a pipeline loads it, through
// StageHarness: ports, frames and stamps, results, parameters from YAML, freezing through the
// pose, and the errors for camera-frame input.
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/obstacles.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::trackers {
namespace {

using plexus::Obstacle;
using plexus::ObstacleState;
using plexus::Obstacles;
using plexus::testing::StageHarness;
using Eigen::Vector3d;

Obstacle blob(const Vector3d& c) {
  Obstacle o;
  o.centroid = c;
  o.point_ssvs.push_back({c, 0.1});
  return o;
}

Obstacles detections(std::vector<Vector3d> centroids, double stamp) {
  Obstacles obs;
  obs.stamp = stamp;
  for (const Vector3d& c : centroids) obs.objects.push_back(blob(c));
  return obs;
}

plexus::Pose robot_at(double x, double y) {
  plexus::Pose p;
  p.world_from_sensor = Eigen::Translation3d(x, y, 1.78) *
                        Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()) *
                        Eigen::AngleAxisd(-M_PI / 2 - 0.6, Eigen::Vector3d::UnitX());
  p.sensor_frame_id = "camera";
  return p;
}

void tick(StageHarness& pool, const Obstacles& in, const plexus::Pose& pose = robot_at(0, 0)) {
  pool.set_input("obstacles", in);
  pool.set_input("pose", pose);
  pool.run();
}

std::string error_of(StageHarness& pool) {
  try {
    pool.run();
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "";
}

TEST(ObstaclePoolStage, OutputsAllAndRealInTheWorldFrameWithTheInputStamp) {
  StageHarness pool("obstacle_pool");
  for (int k = 0; k < 6; ++k) tick(pool, detections({{2, 0, 0.2}}, k / 30.0));
  tick(pool, detections({{2, 0, 0.2}, {3, 1, 0.2}}, 6 / 30.0));

  const auto all = pool.output<Obstacles>("all");
  const auto real = pool.output<Obstacles>("real");
  ASSERT_TRUE(all && real);
  EXPECT_EQ(all->frame_id, "world");
  EXPECT_EQ(real->frame_id, "world");
  EXPECT_EQ(all->stamp, 6 / 30.0);
  EXPECT_EQ(real->stamp, 6 / 30.0);
  ASSERT_EQ(all->objects.size(), 2u);
  EXPECT_EQ(all->objects[0].id, 1);
  EXPECT_EQ(all->objects[0].state, ObstacleState::real);
  EXPECT_EQ(all->objects[1].id, 2);
  EXPECT_EQ(all->objects[1].state, ObstacleState::phantom);
  ASSERT_EQ(real->objects.size(), 1u);
  EXPECT_EQ(real->objects[0].id, 1);

  const plexus::Results& r = pool.results();
  EXPECT_EQ(r.series().at("real").values(), (std::vector<double>{0, 0, 0, 0, 0, 1, 1}));
  EXPECT_EQ(r.series().at("phantom").values(), (std::vector<double>{1, 1, 1, 1, 1, 0, 1}));
  EXPECT_EQ(r.counters().at("became_real"), 1);
  EXPECT_EQ(r.counters().at("died"), 0);
  EXPECT_EQ(r.counters().at("dropped_phantoms"), 0);
  EXPECT_EQ(std::get<double>(r.summaries().at("max_id")), 2.0);
}

TEST(ObstaclePoolStage, CountsDeathsAndDroppedPhantoms) {
  StageHarness pool("obstacle_pool", "{noc_real: 0, noc_die: 2}");
  tick(pool, detections({{2, 0, 0}}, 0.0));  // real at once with noc_real 0
  EXPECT_EQ(pool.output<Obstacles>("real")->objects.size(), 1u);
  tick(pool, detections({}, 0.1));
  tick(pool, detections({}, 0.2));           // second miss: dies with noc_die 2
  EXPECT_TRUE(pool.output<Obstacles>("all")->objects.empty());
  EXPECT_EQ(pool.results().counters().at("died"), 1);
  EXPECT_EQ(pool.results().counters().at("became_real"), 1);

  StageHarness strict("obstacle_pool");
  tick(strict, detections({{2, 0, 0}}, 0.0));
  tick(strict, detections({}, 0.1));
  EXPECT_EQ(strict.results().counters().at("dropped_phantoms"), 1);
}

TEST(ObstaclePoolStage, ARealObjectNearThePosePositionIsFrozen) {
  StageHarness pool("obstacle_pool");
  for (int k = 0; k < 6; ++k) tick(pool, detections({{2, 0, 0}}, k / 30.0));
  // The camera 0.9 m behind the object on the ground (1.78 m up): frozen, so 20 misses and
  // 20 shifted detections change nothing.
  for (int k = 6; k < 46; ++k) {
    const auto in = k % 2 ? detections({{2.03, 0, 0}}, k / 30.0) : detections({}, k / 30.0);
    tick(pool, in, robot_at(1.1, 0.0));
  }
  const auto all = pool.output<Obstacles>("all");
  ASSERT_EQ(all->objects.size(), 1u);
  EXPECT_EQ(all->objects[0].centroid, Vector3d(2, 0, 0));
  EXPECT_EQ(pool.results().series().at("frozen").values().back(), 1.0);
  EXPECT_EQ(pool.results().counters().at("absorbed"), 20);
  EXPECT_EQ(std::get<double>(pool.results().summaries().at("max_id")), 1.0);
}

TEST(ObstaclePoolStage, RhoComesFromTheParameters) {
  StageHarness pool("obstacle_pool", "{rho: 0.25}");
  tick(pool, detections({{2, 0, 0}}, 0.0));
  tick(pool, detections({{2.04, 0, 0}}, 0.1));
  const Obstacle& o = pool.output<Obstacles>("all")->objects.at(0);
  EXPECT_NEAR(o.centroid.x(), 2.03, 1e-12);                     // 2.04 + 0.25 (2 - 2.04)
  EXPECT_NEAR(o.point_ssvs.at(0).center.x(), 2.03, 1e-12);
  EXPECT_NEAR(o.velocity.x(), 0.3, 1e-9);                       // 0.03 m in 0.1 s
}

TEST(ObstaclePoolStage, ACameraFrameInputIsRefused) {
  StageHarness pool("obstacle_pool");
  Obstacles in = detections({{2, 0, 0}}, 0.0);
  in.frame_id = "camera";
  pool.set_input("obstacles", in);
  pool.set_input("pose", robot_at(0, 0));
  const std::string what = error_of(pool);
  EXPECT_NE(what.find("frame 'camera'"), std::string::npos) << what;
  EXPECT_NE(what.find("'world'"), std::string::npos) << what;
}

TEST(ObstaclePoolStage, APoseNotIntoTheWorldOrInvalidIsRefused) {
  StageHarness pool("obstacle_pool");
  plexus::Pose pose = robot_at(0, 0);
  pose.frame_id = "odom";
  pool.set_input("obstacles", detections({}, 0.0));
  pool.set_input("pose", pose);
  EXPECT_NE(error_of(pool).find("'odom'"), std::string::npos);

  pose = robot_at(0, 0);
  pose.world_from_sensor.translation().x() = std::nan("");
  pool.set_input("pose", pose);
  EXPECT_NE(error_of(pool), "");
}

TEST(ObstaclePoolStage, NonIncreasingStampsAreRefused) {
  StageHarness pool("obstacle_pool");
  tick(pool, detections({{2, 0, 0}}, 1.0));
  pool.set_input("obstacles", detections({{2, 0, 0}}, 1.0));
  EXPECT_NE(error_of(pool).find("stamps must increase"), std::string::npos);
}

TEST(ObstaclePoolStage, InvalidParametersAreRefused) {
  for (const char* yaml : {"{eps_max: 0}", "{rho: 1.5}", "{noc_die: 0}", "{noc_real: -1}",
                           "{freeze_distance: -1}"}) {
    EXPECT_THROW(StageHarness("obstacle_pool", yaml), plexus::Error) << yaml;
  }
  try {
    StageHarness pool("obstacle_pool", "{eps_max: 0}");
    ADD_FAILURE() << "eps_max 0 accepted";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("eps_max must be > 0"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(StageHarness("obstacle_pool", "{noc_real: 0, noc_die: 1, rho: 1}"));
}

TEST(ObstaclePoolStage, OutputOrderIsByIdWhateverTheDetectionOrder) {
  StageHarness pool("obstacle_pool");
  tick(pool, detections({{4, 0, 0}, {2, 0, 0}, {3, 0, 0}}, 0.0));
  tick(pool, detections({{3, 0, 0}, {2, 0, 0}, {4, 0, 0}}, 0.1));
  const auto all = pool.output<Obstacles>("all");
  ASSERT_EQ(all->objects.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(all->objects[k].id, static_cast<int>(k) + 1);
  EXPECT_DOUBLE_EQ(all->objects[0].centroid.x(), 4.0);
  EXPECT_DOUBLE_EQ(all->objects[1].centroid.x(), 2.0);
}

}  // namespace
}  // namespace plexus::trackers
