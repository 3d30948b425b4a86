// grid_render.hpp — drawing a navigation scene on its occupancy grid (the grid_png sink).
//
//   plexus::sinks::GridScene scene(*grid);
//   scene.path = path.get();                       // any of these may stay null / empty
//   scene.robot = plexus::PlanarPose{x, y, yaw};
//   scene.robot_trail = trail;
//   cv::Mat picture = plexus::sinks::render_grid(scene, {/*scale=*/4, /*robot_radius=*/0.25});
//
// The picture is width * scale by height * scale pixels, cell (x, y) the scale x scale block
// at column x * scale, row (height - 1 - y) * scale: world x to the right, y up.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "plexus/types/navigation.hpp"
#include "plexus/types/occupancy_grid.hpp"

namespace plexus::sinks {

// The colours (BGR) the picture uses, for tests and the README.
namespace grid_colour {
inline const cv::Vec3b kUnknown{128, 128, 128};
inline const cv::Vec3b kFree{255, 255, 255};
inline const cv::Vec3b kUncertain{200, 200, 200};  // occupancy between free and occupied
inline const cv::Vec3b kOccupied{0, 0, 0};
inline const cv::Vec3b kInscribed{90, 90, 255};     // cost 253
inline const cv::Vec3b kLethal{0, 0, 190};          // cost 254 on a cell not occupied
inline const cv::Vec3b kDecay{150, 110, 255};        // cost 252, blended less as cost falls
inline const cv::Vec3b kPath{255, 0, 0};
inline const cv::Vec3b kTrajectory{0, 170, 0};
inline const cv::Vec3b kRobot{0, 140, 255};
inline const cv::Vec3b kRobotTrail{0, 200, 255};
inline const cv::Vec3b kTruth{255, 0, 255};
inline const cv::Vec3b kGoal{160, 160, 0};
}  // namespace grid_colour

// Occupancy thresholds (%): at most kFreeMax is free, at least kOccupiedMin occupied (Nav2
// map_server's free_thresh 0.25 and occupied_thresh 0.65).
inline constexpr int kFreeMax = 25;
inline constexpr int kOccupiedMin = 65;

struct GridScene {
  explicit GridScene(const OccupancyGrid& g) : grid(g) {}

  const OccupancyGrid& grid;
  const Path* path = nullptr;        // the planned path, blue
  const Path* trajectory = nullptr;  // the chosen local trajectory, green
  std::optional<PlanarPose> robot;   // an orange disc with a heading tick
  std::vector<PlanarPose> robot_trail;
  std::optional<PlanarPose> truth;   // a magenta ring with a heading tick
  std::vector<PlanarPose> truth_trail;
  const Goal* goal = nullptr;        // a cross and its tolerance circle
  std::int64_t frame = 0;
  double stamp = 0.0;
};

struct GridRenderOptions {
  int scale = 4;               // pixels per cell side
  double robot_radius = 0.25;  // m
};

// Throws plexus::Error when the grid's cells (or cost) do not hold width * height values.
cv::Mat render_grid(const GridScene& scene, const GridRenderOptions& options);

// The scale bar's length: 1, 2 or 5 times a power of ten metres, the longest at most
// `max_metres`.
double scale_bar_metres(double max_metres);

// Writes `picture` to `file` as PNG under a temporary name, renamed into place.
void write_grid_png(const std::filesystem::path& file, const cv::Mat& picture);

}  // namespace plexus::sinks
