// heightmap_render.hpp — seed 002's pictures of the doorway search and the approach (Figs. 5
// and 7): the rectified cloud's heightmap seen from above with the floor rectangle, the doorway
// edge, P_entry, the path, its subgoals and the robot; beside it, when a costmap is given, the
// costmap (obstacles white, inflation grey) under the same overlays.
//
//   plexus::sinks::HeightmapScene scene(cloud);      // rectified: z up, the ground at 0
//   scene.floor = &rectangle;  scene.entry = &goal;  scene.path = &path;  // any may stay null
//   const plexus::sinks::HeightmapRegion region =
//       plexus::sinks::heightmap_region(scene, options);   // options.region, else the cloud's
//   cv::Mat picture = plexus::sinks::render_heightmap(scene, region, options);
//
// Cell (x, y) of the region is the scale x scale block at column x * scale, row
// (height - 1 - y) * scale: world x to the right, y up. The costmap panel, when drawn, starts at
// column width * scale; the colour bar follows the panels.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "doorway.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/occupancy_grid.hpp"

namespace plexus::sinks {

// The colours (BGR) the picture uses, for tests and the README.
namespace heightmap_colour {
inline const cv::Vec3b kNoData{255, 255, 255};
inline const cv::Vec3b kFloorInlier{0, 200, 0};     // Fig. 5's green
inline const cv::Vec3b kImpingement{0, 0, 230};     // Fig. 5's red
inline const cv::Vec3b kRectangle{230, 60, 0};      // Fig. 5's blue outline
inline const cv::Vec3b kDoorwayEdge{230, 0, 230};   // magenta, over the outline
inline const cv::Vec3b kEntry{200, 200, 0};         // teal disc and heading arrow
inline const cv::Vec3b kPath{0, 220, 0};            // Fig. 7b's green
inline const cv::Vec3b kSubgoal{0, 230, 255};       // Fig. 7b's yellow discs
inline const cv::Vec3b kRobot{0, 140, 255};         // orange ring and heading arrow
inline const cv::Vec3b kCostFree{0, 0, 0};          // Fig. 7b: free black,
inline const cv::Vec3b kCostInflated{140, 140, 140};  // inflated obstacles grey,
inline const cv::Vec3b kCostObstacle{255, 255, 255};  // obstacles white,
inline const cv::Vec3b kCostUnknown{70, 50, 50};      // unknown dark slate
}  // namespace heightmap_colour

struct HeightmapScene {
  explicit HeightmapScene(const Cloud& c) : cloud(c) {}

  const Cloud& cloud;
  const approximators::FloorRectangle* floor = nullptr;  // drawn when found
  const Cloud* impingements = nullptr;  // red cells (the doorway stage's impingement points)
  const Goal* entry = nullptr;
  const Path* path = nullptr;
  const Path* subgoals = nullptr;
  std::optional<PlanarPose> robot;
  const OccupancyGrid* grid = nullptr;  // a second panel
  std::int64_t frame = 0;
  double stamp = 0.0;
};

struct HeightmapOptions {
  double cell = 0.02;                        // m per heightmap cell side
  std::optional<std::array<double, 4>> region;  // x_min, y_min, x_max, y_max; else automatic
  double margin = 0.2;                       // m around the automatic region
  int max_cells = 2000;                      // per side: a larger region is an error
  double z_min = 0.0, z_max = 1.5;           // m: the colour scale's ends (clamped beyond)
  int scale = 2;                             // pixels per cell side
  double floor_inlier_distance = 0.02;       // m from the floor plane: a green cell
  double robot_radius = 0.2;                 // m
  double marker_radius = 0.06;               // m: P_entry's and the subgoals' discs
};

// The cells drawn: x0, y0 the corner of cell (0, 0).
struct HeightmapRegion {
  double x0 = 0.0, y0 = 0.0, cell = 0.02;
  int width = 0, height = 0;
};

// options.region, else the bounding box of the cloud's finite points and of the overlays' poses
// with `margin`. Throws plexus::Error when the region is empty (no finite point and no pose)
// or over max_cells on a side.
HeightmapRegion heightmap_region(const HeightmapScene& scene, const HeightmapOptions& options);

// The colour scale: OpenCV's BONE (black, through blue-grey, to near white) over entries
// 0..kScaleTop, z_min the darkest, z_max the lightest, clamped: a grey ramp, so that the
// saturated overlays (Fig. 5's green, red and blue) stand out and no height is white (no data).
inline constexpr int kScaleTop = 215;
cv::Vec3b height_colour(double z, double z_min, double z_max);

cv::Mat render_heightmap(const HeightmapScene& scene, const HeightmapRegion& region,
                         const HeightmapOptions& options);

// Writes `picture` to `file` as PNG under a temporary name, renamed into place (complete or
// absent); errors are plexus::Error naming heightmap_png and the file.
void write_heightmap_png(const std::filesystem::path& file, const cv::Mat& picture);

}  // namespace plexus::sinks
