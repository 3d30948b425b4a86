// vehicle_detector.hpp — seed 002, §III: "With the ground plane and a coarse shape model, the
// first part of the search phase—aka vehicle detection in the scene point cloud—can be framed
// as a 2-D template matching problem". The obstacle points (rectified: z up, ground at z = 0,
// ground removed) become a max-z heightmap; a coarse vehicle template (a footprint and boxes
// with their top heights, vehicle frame) is matched against it over (x, y, yaw), coarse to
// fine on a three-level pyramid.
//
//   plexus::segmenters::VehicleDetectorOptions options;           // hubo_ingress's vehicle
//   plexus::segmenters::VehicleDetection d = detect_vehicle(obstacles, options);
//   if (d.found) {
//     // d.world_from_vehicle: origin at the body's centre on the ground, x forward (hood),
//     // y toward the driver's side, in the cloud's frame
//     std::vector<bool> in = vehicle_mask(obstacles, d.world_from_vehicle, options);
//   }
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "plexus/port_type.hpp"
#include "plexus/types/cloud.hpp"

namespace plexus::segmenters {

// One box of the coarse height profile, vehicle frame: x in [x0, x1], y in [y0, y1], its top
// `top` m above the ground.
struct TemplateBox {
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0, top = 0.0;
};

// hubo_ingress's coarse parts (plugins/sources/hubo_ingress/README.md): hood, dashboard, seat
// back, roof, rear deck.
std::vector<TemplateBox> default_template_boxes();

struct VehicleDetectorOptions {
  double length = 2.4, width = 1.2;  // m, the footprint along x_v, y_v
  std::vector<TemplateBox> boxes = default_template_boxes();
  double cell = 0.05;             // m, the finest heightmap cell (the coarser are 2x, 4x)
  double max_height = 1.5;        // m, points above (a roof's underside) are left out
  double height_tolerance = 0.15;  // m, a box cell agrees fully at 0, not at all at this
  double interior_weight = 0.5;   // score of an occupied footprint cell no box covers
  double ring = 0.3;              // m, the free ring's width around the footprint
  double ring_weight = 1.0;       // penalty of an occupied ring cell
  double free_weight = 1.0;       // penalty of a footprint cell seen free (ground cloud only)
  double ground_threshold = 0.05;  // m, ground cloud points with |z| <= this are ground
  double min_score = 0.2;         // a detection scores at least this (per footprint cell)
  double margin = 0.1;            // m, vehicle_cloud = the footprint grown by this
  int coarse_peaks = 3;           // coarse maxima refined (each with its 180° flip)
  double coarse_yaw_step = 0.17453292519943295;  // rad (10°)
  Eigen::Vector4d region = Eigen::Vector4d(-100, -100, 100, 100);  // centre xmin ymin xmax ymax
  double yaw_min = -3.141592653589793, yaw_max = 3.141592653589793;  // rad, the yaw's bounds
  // The near-side refinement (README "Per frame" 5): a robust line through the points of the
  // footprint's long side facing the viewpoint, on its vertical faces.
  bool refine_side = true;
  double side_band = 0.1;           // m, the points within this of the matched near side
  double side_min_height = 0.08;    // m, face points above (the ground's noise below)
  double side_top_clearance = 0.04;  // m, face points this far below their flush box's top
  int side_min_points = 40;         // fewer face points: the template's pose is kept
  double side_min_span = 0.6;       // m, the face points' extent along the axis needed
  double side_max_turn = 0.17453292519943295;  // rad (10°), a larger correction is refused

  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};

// Throws plexus::ParamError naming the parameter when the options cannot work.
void validate(const VehicleDetectorOptions& options);

// A max-z map: cells of `cell` m from (x0, y0), row-major (y rows). A cell is kUnobserved where
// no point fell, kFree where only ground points fell (when a ground cloud was given), else the
// highest obstacle point's z; the order kUnobserved < kFree < any z makes max-pooling keep
// "occupied over free over unseen".
struct Heightmap {
  static constexpr float kUnobserved = -1e30f;
  static constexpr float kFree = -1e20f;
  double x0 = 0.0, y0 = 0.0, cell = 0.05;
  int cols = 0, rows = 0;
  std::vector<float> height;
  bool occupied(int col, int row) const {
    return col >= 0 && row >= 0 && col < cols && row < rows &&
           height[std::size_t(row) * cols + col] > kFree;
  }
  float at(int col, int row) const { return height[std::size_t(row) * cols + col]; }
  std::size_t occupied_cells() const;
};

// The heightmap of the finite obstacle points with z <= max_height within `region`, over their
// x, y extent grown by `reach` (clipped to the region); empty (cols = 0) when there are none.
// `ground` (optional): its points with |z| <= ground_threshold mark their cells free unless an
// obstacle point is there.
Heightmap build_heightmap(const pcl::PointCloud<pcl::PointXYZ>& points, double cell,
                          double max_height,
                          const Eigen::Vector4d& region = Eigen::Vector4d(-1e9, -1e9, 1e9, 1e9),
                          const pcl::PointCloud<pcl::PointXYZ>* ground = nullptr,
                          double ground_threshold = 0.05, double reach = 0.0);
// The 2 x 2 max-pool of a heightmap (cell doubled, same origin).
Heightmap pool(const Heightmap& fine);

// What one frame found.
struct VehicleDetection {
  bool found = false;
  std::string why;         // when not found: what was missing
  double score = 0.0;      // of the best pose, per footprint cell (fine level)
  double x = 0.0, y = 0.0, yaw = 0.0;  // the best pose (m, m, rad), also when not found
  Eigen::Isometry3d world_from_vehicle = Eigen::Isometry3d::Identity();
  double flip_score = 0.0;  // the same footprint turned 180°: how clearly front/back resolved
  std::size_t occupied_cells = 0;  // of the fine heightmap
  std::size_t poses_scored = 0, samples_read = 0;  // the search's cost, all levels
  std::size_t vehicle_points = 0, other_points = 0;  // after the split (the stage fills them)
  // The near-side refinement: whether it moved the pose (else why not), its face points, and
  // the template's pose before it.
  bool side_refined = false;
  std::string side_why;
  std::size_t side_points = 0;
  double template_x = 0.0, template_y = 0.0, template_yaw = 0.0;
  std::string frame_id;
  double stamp = 0.0;

  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};

// A heightmap prepared for scoring: per cell the values each kind of sample adds, so that
// the score's loop has no branch on what the cell holds.
struct ScoreCells {
  static constexpr float kFar = 1e6f;  // the height of a cell that is not occupied
  struct Cell {
    float height;    // the highest point's z, or kFar when not occupied
    float interior;  // what an interior sample adds: +interior_weight, -free_weight or 0
  };
  double x0 = 0.0, y0 = 0.0, cell = 0.05;
  int cols = 0, rows = 0;
  float ring_weight = 1.0f;
  std::vector<Cell> cells;
};
ScoreCells score_cells(const Heightmap& map, const VehicleDetectorOptions& options);

// The score of the template at (x, y, yaw) on the heightmap of `cell` m (a pyramid level of
// options.cell): per footprint sample, +1 .. -1 by the height agreement on box cells,
// +interior_weight on other occupied footprint cells, -free_weight on footprint cells seen
// free (ground only), -ring_weight on occupied ring cells, unobserved cells 0; divided by the
// footprint's sample count.
class VehicleTemplate {
 public:
  // symmetric: each box sample also accepts the top of its mirror (-x, -y), so that a pose and
  // its 180° turn score alike.
  VehicleTemplate(const VehicleDetectorOptions& options, double cell, bool symmetric = false);
  // The samples' offsets turned by a yaw, in cells of the map: computed once per yaw, used for
  // every centre.
  struct Turned {
    std::vector<float> du, dv;
  };
  Turned turn(double yaw, double map_cell) const;
  double score(const ScoreCells& map, const Turned& turned, double x, double y) const;
  double score(const ScoreCells& map, double x, double y, double yaw) const {
    return score(map, turn(yaw, map.cell), x, y);
  }
  std::size_t samples() const { return x_.size(); }
  std::size_t scored() const { return scored_; }  // poses scored so far (the search's cost)

 private:
  mutable std::size_t scored_ = 0;
  // Samples ordered boxes [0, boxes_), interior [boxes_, ring_), ring [ring_, end).
  std::vector<float> x_, y_, top_, top2_;  // top2_: the mirror's (= top_ unless symmetric)
  std::size_t boxes_ = 0, ring_ = 0;
  float tolerance_ = 0.15f;
  double normalizer_ = 1.0;
  double reach_ = 0.0;  // m, the farthest sample from the centre, plus a cell
};

// The search: coarse maxima on the 4 x cell level over the centres near occupied cells and
// every coarse_yaw_step (half a turn with a front/back-symmetric template when every yaw is
// allowed), refined with their 180° flips on the 2 x level, the best and its flip refined on
// the finest level; found when the best scores min_score. README.md has the steps.
// `ground` (optional): the rectified cloud's ground points (any others are ignored), the free
// space that pins a footprint whose far part is hidden. With options.refine_side the pose is
// then refined on the long side facing `viewpoint` (the sensor's x, y in the cloud's frame;
// the frame's origin when null).
VehicleDetection detect_vehicle(const pcl::PointCloud<pcl::PointXYZ>& points,
                                const VehicleDetectorOptions& options,
                                const pcl::PointCloud<pcl::PointXYZ>* ground = nullptr,
                                const Eigen::Vector2d* viewpoint = nullptr);

// Which points lie in the footprint grown by options.margin (any height).
std::vector<bool> vehicle_mask(const pcl::PointCloud<pcl::PointXYZ>& points,
                               const Eigen::Isometry3d& world_from_vehicle,
                               const VehicleDetectorOptions& options);

// The planar pose (x, y, yaw) as an isometry: rotation about z, on the ground.
Eigen::Isometry3d planar_pose(double x, double y, double yaw);

// A vehicle that does not move while the robot walks to it (seed 002 §IV: the approach walks
// to a P_entry fixed in the odometric frame), seen in a fixed frame: its pose is the median
// of the last `window` detections whose near side was refined (those are within a fraction
// of a degree; the template alone can be degrees off, seen from close by with only the
// doorway in view), or of every found detection while none was refined. One frame's wrong
// match (the vehicle half out of view) then moves nothing.
class VehicleHold {
 public:
  explicit VehicleHold(int window) : window_(window) {}
  void add(const VehicleDetection& d);
  bool has_pose() const { return !refined_.empty() || !found_.empty(); }
  // x, y (m), yaw (rad) of the held vehicle; only when has_pose().
  Eigen::Vector3d pose() const;
  int refined() const { return static_cast<int>(refined_.size()); }

 private:
  int window_;
  std::vector<Eigen::Vector3d> refined_, found_;
};

}  // namespace plexus::segmenters

PLEXUS_PORT_TYPE(plexus::segmenters::VehicleDetection, "VehicleDetection")
