// occupancy_grid_test.cpp — the costmap law at known distances, rays that free what they cross
// and hits that persist, the height band, and the stage through StageHarness.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "occupancy_mapper.hpp"
#include "plexus/error.hpp"
#include "plexus/ros_map.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/testing/stage_harness.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/pose.hpp"

namespace plexus::approximators {
namespace {

// costmap_2d's law, written out: 252 exp(-10 (d - 0.25)), truncated.
TEST(Inflation, CostsAtKnownDistancesFollowCostmap2d) {
  EXPECT_EQ(inflation_cost(0.0, 0.25, 0.5, 10.0), 254);
  EXPECT_EQ(inflation_cost(0.05, 0.25, 0.5, 10.0), 253);
  EXPECT_EQ(inflation_cost(0.25, 0.25, 0.5, 10.0), 253);
  EXPECT_EQ(inflation_cost(0.30, 0.25, 0.5, 10.0), 152);  // 252 e^-0.5 = 152.8
  EXPECT_EQ(inflation_cost(0.35, 0.25, 0.5, 10.0), 92);   // 252 e^-1 = 92.7
  EXPECT_EQ(inflation_cost(0.50, 0.25, 0.5, 10.0), 20);   // 252 e^-2.5 = 20.7
  EXPECT_EQ(inflation_cost(0.51, 0.25, 0.5, 10.0), 0);
}

TEST(Inflation, SpreadsFromEachObstacleCellAndKeepsUnknownCellsUnknown) {
  plexus::OccupancyGrid g = plexus::OccupancyGrid::unknown(30, 30, 0.05, 0.0, 0.0);
  for (auto& c : g.cells) c = 0;
  g.cells[g.index(15, 15)] = 100;
  g.cells[g.index(0, 29)] = -1;  // far from the obstacle: stays unknown
  g.cells[g.index(16, 15)] = -1;  // inscribed: takes the obstacle's inflation
  inflate(g, 0.65, 0.25, 0.5, 10.0);
  EXPECT_EQ(g.cost[g.index(15, 15)], 254);
  EXPECT_EQ(g.cost[g.index(16, 15)], 253);
  EXPECT_EQ(g.cost[g.index(20, 15)], 253);                      // d = 0.25
  EXPECT_EQ(g.cost[g.index(21, 15)], 152);                      // d = 0.30
  EXPECT_EQ(g.cost[g.index(18, 19)], inflation_cost(0.25, 0.25, 0.5, 10.0));  // 3-4-5: 0.25
  EXPECT_EQ(g.cost[g.index(25, 15)], 20);                       // d = 0.50
  EXPECT_EQ(g.cost[g.index(26, 15)], 0);
  EXPECT_EQ(g.cost[g.index(0, 29)], 255);
  EXPECT_EQ(g.cost[g.index(0, 0)], 0);
}

MapperOptions small_room() {
  MapperOptions o;
  o.origin_x = -1.0;
  o.origin_y = -1.0;
  o.width = 100;  // 5 x 5 m
  o.height = 100;
  return o;
}

// A wall at x = 2 (points from 0.1 to 1.2 m high) and the floor in front of it.
std::vector<Eigen::Vector3f> wall_and_floor(float wall_x) {
  std::vector<Eigen::Vector3f> pts;
  for (float y = -0.5f; y <= 0.5f; y += 0.01f) {
    for (float z = 0.1f; z <= 1.2f; z += 0.1f) pts.emplace_back(wall_x, y, z);
    for (float x = 0.5f; x < wall_x - 0.1f; x += 0.1f) pts.emplace_back(x, y, 0.01f);
  }
  pts.emplace_back(1.0f, 0.0f, 2.5f);  // above the band: the ceiling, left out
  const float nan = std::numeric_limits<float>::quiet_NaN();
  pts.emplace_back(nan, nan, nan);
  return pts;
}

TEST(OccupancyMapper, HitsPersistAndRaysFreeWhatTheyCross) {
  OccupancyMapper mapper(small_room());
  const Eigen::Vector3d camera(0.0, 0.0, 1.2);
  for (int frame = 0; frame < 3; ++frame) mapper.integrate(wall_and_floor(2.0f), camera);
  auto g = mapper.grid();
  const auto wall = *g.cell_at(2.0, 0.0);
  const auto before = *g.cell_at(1.0, 0.0);
  const auto behind = *g.cell_at(3.0, 0.0);
  const auto ceiling = *g.cell_at(1.0, 0.0);
  EXPECT_GE(g.cells[g.index(wall.x, wall.y)], 90);  // three hits: l = 2.55, p 0.93
  EXPECT_LE(g.cells[g.index(before.x, before.y)], 25);  // floor and rays: free
  EXPECT_EQ(g.cells[g.index(behind.x, behind.y)], -1);  // never seen
  EXPECT_NE(g.cells[g.index(ceiling.x, ceiling.y)], 100);
  EXPECT_EQ(g.cost[g.index(wall.x, wall.y)], 254);
  EXPECT_EQ(g.cost[g.index(wall.x - 2, wall.y)], 253);  // 0.10 m off: inscribed
  EXPECT_EQ(g.cost[g.index(before.x, before.y)], 0);    // 1 m off
  EXPECT_GT(mapper.frame_hit_cells(), 0u);
  EXPECT_GT(mapper.frame_floor_cells(), 0u);

  // The wall moves back to x = 3: rays through the old wall free it within a few frames.
  for (int frame = 0; frame < 12; ++frame) mapper.integrate(wall_and_floor(3.0f), camera);
  g = mapper.grid();
  EXPECT_LT(g.cells[g.index(wall.x, wall.y)], 50) << "the old wall was not cleared";
  EXPECT_GE(g.cells[g.index(behind.x, behind.y)], 90);
}

TEST(OccupancyMapper, HeightsAreAlongUp) {
  // A y-down world (slambook's camera): up is -y, the grid plane is x-z.
  MapperOptions o = small_room();
  o.up = Eigen::Vector3d(0, -1, 0);
  OccupancyMapper mapper(o);
  std::vector<Eigen::Vector3f> wall;
  for (float h = 0.1f; h <= 1.2f; h += 0.1f) wall.emplace_back(2.0f, -h, 0.0f);
  mapper.integrate(wall, Eigen::Vector3d(0, -1.2, 0));
  const auto g = mapper.grid();
  std::size_t hit = 0;
  for (auto c : g.cells) hit += c > 50;
  EXPECT_EQ(hit, 1u) << "the vertical wall is one cell in the plane perpendicular to up";
}

TEST(OccupancyGridStage, MapsAWorldCloudAndRefusesACameraFrameOne) {
  plexus::testing::StageHarness stage("occupancy_grid",
                                      "{origin_x: -1, origin_y: -1, width: 100, height: 100}");
  plexus::Cloud cloud;
  cloud.frame_id = "world";
  for (const auto& p : wall_and_floor(2.0f)) cloud.points.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  plexus::Pose pose;
  pose.world_from_sensor.translation() = Eigen::Vector3d(0, 0, 1.2);
  stage.set_input("cloud", cloud).set_input("pose", pose);
  stage.run();
  const auto g = stage.output<plexus::OccupancyGrid>("grid");
  EXPECT_EQ(g->width, 100);
  EXPECT_EQ(g->cost.size(), 10000u);
  const auto wall = *g->cell_at(2.0, 0.0);
  EXPECT_EQ(g->cost[g->index(wall.x, wall.y)], 254);  // one hit: l 0.85, p 0.70
  cloud.frame_id = "camera";
  stage.set_input("cloud", cloud);
  EXPECT_THROW(stage.run(), plexus::Error);
  EXPECT_THROW(plexus::testing::StageHarness("occupancy_grid",
                                             "{inscribed_radius: 0.6, inflation_radius: 0.5}"),
               plexus::Error);
}

TEST(OccupancyGridStage, SavesTheMapAndStartsFromASavedOne) {
  plexus::testing::ScratchDir dir;
  const std::string grid = "origin_x: -1, origin_y: -1, width: 100, height: 100";
  plexus::Cloud cloud;
  cloud.frame_id = "world";
  for (const auto& p : wall_and_floor(2.0f)) cloud.points.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  plexus::Pose pose;
  pose.world_from_sensor.translation() = Eigen::Vector3d(0, 0, 1.2);
  plexus::OccupancyGrid first;
  {
    plexus::testing::StageHarness stage(
        "occupancy_grid", "{" + grid + ", map_out: " + (dir / "room.yaml").string() + "}");
    for (int i = 0; i < 3; ++i) {
      stage.set_input("cloud", cloud).set_input("pose", pose);
      stage.run();
    }
    first = *stage.output<plexus::OccupancyGrid>("grid");
    stage.finish();
  }
  ASSERT_TRUE(std::filesystem::exists(dir / "room.pgm"));
  const plexus::OccupancyGrid saved = plexus::read_ros_map(dir / "room.yaml");
  ASSERT_EQ(saved.width, 100);
  EXPECT_DOUBLE_EQ(saved.origin_x, -1.0);
  for (std::size_t c = 0; c < first.cells.size(); ++c) {
    const int v = first.cells[c];
    const int expected = v >= 65 ? 100 : (v >= 0 && v <= 19 ? 0 : -1);
    ASSERT_EQ(saved.cells[c], expected) << "cell " << c << " was " << v;
  }
  // A new run from the saved map knows the wall before seeing anything.
  plexus::testing::StageHarness again(
      "occupancy_grid", "{" + grid + ", map: " + (dir / "room.yaml").string() +
                            ", map_out: " + (dir / "again.yaml").string() + "}");
  plexus::Cloud empty;
  empty.frame_id = "world";
  again.set_input("cloud", empty).set_input("pose", pose);
  again.run();
  const auto g = again.output<plexus::OccupancyGrid>("grid");
  const auto wall = *g->cell_at(2.0, 0.0);
  EXPECT_EQ(g->cost[g->index(wall.x, wall.y)], 254);
}

}  // namespace
}  // namespace plexus::approximators
