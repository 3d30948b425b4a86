// tests/pipelines/g1_mapping_test.cpp — pipelines/g1_mapping.yaml and g1_mapping_slambook.yaml
// end to end on the real RGB-D frames in ../shared/data: the real CLI maps each dataset, and the
// saved map (map_server's trinary map.yaml + map.pgm) is read back and checked against what a
// right up axis and right poses give — no camera position in an obstacle, walls and furniture at room
// distances, a free area of room size, and few occupied cells among the seen ones (a floor
// taken for an obstacle, with a wrong up, would be a large black area). The same checks with
// the world's z as up or the up reversed (wrong for slambook) fail, and the test checks that
// too. Mid-probability cells (map_server's 205) read back as unknown, so with slambook's 5
// frames few cells reach free (4 misses) and the occupied fraction of the decided cells is high.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "plexus/ros_map.hpp"
#include "plexus/testing/gtest.hpp"
#include "process.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kPipelines = fs::path(PLEXUS_TEST_SOURCE_DIR) / "pipelines";

struct MapFigures {
  int occupied = 0, free = 0, seen = 0;
  int camera_cells = 0, camera_cells_occupied = 0;
  double median_obstacle_distance = 0;  // m, occupied cells from the first camera position
  double seen_extent = 0;               // m, the larger side of the seen cells' bounding box
  double occupied_fraction() const { return seen ? static_cast<double>(occupied) / seen : 1; }
  double free_area() const { return free * 0.05 * 0.05; }
};

// The camera positions of the run's camera.txt (TUM lines).
std::vector<Eigen::Vector3d> camera_positions(const fs::path& file) {
  std::ifstream in(file);
  std::vector<Eigen::Vector3d> out;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    double stamp, x, y, z;
    if (s >> stamp >> x >> y >> z) out.emplace_back(x, y, z);
  }
  return out;
}

// Runs a mapping pipeline for `frames` frames (extra --set arguments appended) and measures its
// saved map. The grid plane's axes are occupancy_grid's: world x without its `up` part, then
// up × that.
MapFigures map_and_measure(const std::string& pipeline, int frames, const Eigen::Vector3d& up,
                           const std::vector<std::string>& extra = {}) {
  plexus::testing::ScratchDir out;
  std::vector<std::string> argv = {PLEXUS_EXE, "run", (kPipelines / pipeline).string(), "--out",
                                   out.path().string(), "--quiet", "--frames",
                                   std::to_string(frames)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto r = plexus::test::run_process(argv);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  MapFigures f;
  if (r.exit_code != 0) return f;
  const plexus::OccupancyGrid g = plexus::read_ros_map(out / "map.yaml");
  const Eigen::Vector3d u = up.normalized();
  const Eigen::Vector3d ax = (Eigen::Vector3d::UnitX() - u.x() * u).normalized();
  const Eigen::Vector3d ay = u.cross(ax);
  auto cell = [&](const Eigen::Vector3d& p) {
    return std::pair<int, int>{static_cast<int>(std::floor((p.dot(ax) - g.origin_x) / g.resolution)),
                               static_cast<int>(std::floor((p.dot(ay) - g.origin_y) / g.resolution))};
  };
  const std::vector<Eigen::Vector3d> cams = camera_positions(out / "camera.txt");
  EXPECT_EQ(cams.size(), static_cast<std::size_t>(frames));
  if (cams.empty()) return f;
  for (const Eigen::Vector3d& c : cams) {
    const auto [x, y] = cell(c);
    ++f.camera_cells;
    if (!g.contains(x, y) || g.cells[g.index(x, y)] >= 65) ++f.camera_cells_occupied;
  }
  const auto [cx, cy] = cell(cams.front());
  std::vector<double> distances;
  int min_x = g.width, max_x = -1, min_y = g.height, max_y = -1;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const int v = g.cells[g.index(x, y)];
      if (v < 0) continue;
      ++f.seen;
      min_x = std::min(min_x, x), max_x = std::max(max_x, x);
      min_y = std::min(min_y, y), max_y = std::max(max_y, y);
      if (v == 0) ++f.free;
      if (v >= 65) {
        ++f.occupied;
        distances.push_back(g.resolution * std::hypot(x - cx, y - cy));
      }
    }
  }
  if (!distances.empty()) {
    std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
    f.median_obstacle_distance = distances[distances.size() / 2];
  }
  if (f.seen) f.seen_extent = g.resolution * (std::max(max_x - min_x, max_y - min_y) + 1);
  std::cout << pipeline << ": " << g.width << " x " << g.height << " cells, seen " << f.seen
            << ", occupied " << f.occupied << " (" << f.occupied_fraction() << "), free "
            << f.free << " (" << f.free_area() << " m2), camera cells occupied "
            << f.camera_cells_occupied << "/" << f.camera_cells << ", median obstacle distance "
            << f.median_obstacle_distance << " m, seen extent " << f.seen_extent << " m\n";
  return f;
}

// What a room mapped with the right up and the right poses looks like.
void expect_a_room(const MapFigures& f, double max_occupied_fraction) {
  EXPECT_EQ(f.camera_cells_occupied, 0) << "the camera stood in no obstacle";
  EXPECT_GT(f.occupied, 200) << "walls and furniture are seen";
  EXPECT_GT(f.median_obstacle_distance, 1.0);
  EXPECT_LT(f.median_obstacle_distance, 4.0) << "within the depth range (4 m)";
  EXPECT_GT(f.free_area(), 1.0);
  EXPECT_LT(f.free_area(), 40.0) << "an office, not a hall";
  EXPECT_LT(f.seen_extent, 8.5);
  EXPECT_LT(f.occupied_fraction(), max_occupied_fraction) << "the floor is not an obstacle";
}

TEST(G1Mapping, TumFr1RpyMapsTheOfficeAroundTheTurningCamera) {
  PLEXUS_REQUIRE_SHARED_DATA(data, "tum_fr1_rpy");
  const MapFigures f = map_and_measure("g1_mapping.yaml", 40, {0.059501, -0.028401, 0.997824});
  expect_a_room(f, 0.6);
}

TEST(G1Mapping, SlambookMapsTheRoomAlongTheCameraPath) {
  PLEXUS_REQUIRE_SHARED_DATA(data, "slambook_rgbd");
  const MapFigures f =
      map_and_measure("g1_mapping_slambook.yaml", 5, {-0.093199, -0.949787, -0.298696});
  expect_a_room(f, 0.75);
}

TEST(G1Mapping, SlambookWithAWrongUpIsNoRoom) {
  PLEXUS_REQUIRE_SHARED_DATA(data, "slambook_rgbd");
  const MapFigures z = map_and_measure("g1_mapping_slambook.yaml", 5, {0, 0, 1},
                                       {"--set", "map.up=[0, 0, 1]", "--set", "map.floor_height=0"});
  EXPECT_LT(z.free_area(), 1.0) << "no floor is seen: nothing is free";
  const MapFigures down = map_and_measure(
      "g1_mapping_slambook.yaml", 5, {0.093199, 0.949787, 0.298696},
      {"--set", "map.up=[0.093199, 0.949787, 0.298696]", "--set", "map.floor_height=1.39"});
  EXPECT_LT(down.occupied, 200) << "the room is under the floor: no obstacle";
}

}  // namespace
