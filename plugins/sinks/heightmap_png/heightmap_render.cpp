// heightmap_render.cpp — the heightmap picture: the highest point per cell through the colour
// scale (no data white), the floor rectangle's inliers and the impingements per cell, then the
// overlays drawn with OpenCV in sub-pixel coordinates (4 fractional bits), anti-aliased.
#include "heightmap_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "plexus/atomic_file.hpp"
#include "plexus/error.hpp"

namespace plexus::sinks {
namespace {

constexpr int kShift = 4;  // fractional bits of the drawing coordinates
constexpr double kOne = 1 << kShift;
constexpr int kLegendWidth = 70;  // px: the colour bar and its labels

cv::Scalar scalar(const cv::Vec3b& c) { return {double(c[0]), double(c[1]), double(c[2])}; }

bool finite(const pcl::PointXYZ& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// World metres to the pixels of the panel starting at column `left` (kShift fractional bits).
struct Projection {
  const HeightmapRegion& region;
  int scale;
  int left;
  // Pixel i's centre is at coordinate i: a cell's block [x * scale, (x + 1) * scale) spans
  // [x * scale - 0.5, (x + 1) * scale - 0.5).
  cv::Point point(double x, double y) const {
    const double px = left + (x - region.x0) / region.cell * scale - 0.5;
    const double py = (region.height - (y - region.y0) / region.cell) * scale - 0.5;
    return {static_cast<int>(std::lround(px * kOne)), static_cast<int>(std::lround(py * kOne))};
  }
  int length(double metres) const {
    return std::max(1, static_cast<int>(std::lround(metres / region.cell * scale * kOne)));
  }
};

// The cell index of (x, y), or -1 outside.
long cell_of(const HeightmapRegion& r, double x, double y) {
  const double fx = std::floor((x - r.x0) / r.cell), fy = std::floor((y - r.y0) / r.cell);
  if (!(fx >= 0 && fy >= 0 && fx < r.width && fy < r.height)) return -1;
  return static_cast<long>(fy) * r.width + static_cast<long>(fx);
}

// The picture row-major index of cell index i (rows run down, y up).
cv::Point cell_pixel(const HeightmapRegion& r, long i) {
  return {static_cast<int>(i % r.width), r.height - 1 - static_cast<int>(i / r.width)};
}

void arrow(cv::Mat& img, const Projection& pr, const PlanarPose& p, double from, double to,
           const cv::Vec3b& colour, int thickness) {
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  cv::arrowedLine(img, pr.point(p.x + from * c, p.y + from * s),
                  pr.point(p.x + to * c, p.y + to * s), scalar(colour), thickness, cv::LINE_AA,
                  kShift, 0.3);
}

void draw_overlays(cv::Mat& img, const HeightmapScene& scene, const Projection& pr,
                   const HeightmapOptions& o, bool with_floor) {
  const int line = std::max(2, o.scale);
  if (with_floor && scene.floor && scene.floor->found) {
    const auto& f = *scene.floor;
    std::vector<cv::Point> corners;
    for (const Eigen::Vector2d& c : f.corners) corners.push_back(pr.point(c.x(), c.y()));
    cv::polylines(img, corners, true, scalar(heightmap_colour::kRectangle), line, cv::LINE_AA,
                  kShift);
    if (f.edge >= 0)
      cv::line(img, pr.point(f.edge_a.x(), f.edge_a.y()), pr.point(f.edge_b.x(), f.edge_b.y()),
               scalar(heightmap_colour::kDoorwayEdge), 2 * line, cv::LINE_AA, kShift);
  }
  if (scene.path && !scene.path->poses.empty()) {
    std::vector<cv::Point> pts;
    for (const PlanarPose& p : scene.path->poses)
      if (std::isfinite(p.x) && std::isfinite(p.y)) pts.push_back(pr.point(p.x, p.y));
    cv::polylines(img, pts, false, scalar(heightmap_colour::kPath), line, cv::LINE_AA, kShift);
  }
  if (scene.subgoals)
    for (const PlanarPose& p : scene.subgoals->poses) {
      cv::circle(img, pr.point(p.x, p.y), pr.length(o.marker_radius),
                 scalar(heightmap_colour::kSubgoal), cv::FILLED, cv::LINE_AA, kShift);
      cv::circle(img, pr.point(p.x, p.y), pr.length(o.marker_radius), cv::Scalar(0, 0, 0), 1,
                 cv::LINE_AA, kShift);
    }
  if (scene.entry) {
    const PlanarPose& p = scene.entry->pose;
    cv::circle(img, pr.point(p.x, p.y), pr.length(o.marker_radius),
               scalar(heightmap_colour::kEntry), cv::FILLED, cv::LINE_AA, kShift);
    arrow(img, pr, p, o.marker_radius, 4 * o.marker_radius, heightmap_colour::kEntry, line);
  }
  if (scene.robot) {
    const PlanarPose& p = *scene.robot;
    cv::circle(img, pr.point(p.x, p.y), pr.length(o.robot_radius),
               scalar(heightmap_colour::kRobot), line, cv::LINE_AA, kShift);
    arrow(img, pr, p, 0.0, 2 * o.robot_radius, heightmap_colour::kRobot, line);
  }
}

cv::Vec3b cost_colour(const OccupancyGrid& g, double x, double y) {
  const auto c = g.cell_at(x, y);
  if (!c) return heightmap_colour::kCostUnknown;
  const std::size_t i = g.index(c->x, c->y);
  const std::int8_t occupancy = g.cells[i];
  if (occupancy >= 65) return heightmap_colour::kCostObstacle;  // Nav2's occupied_thresh
  if (!g.cost.empty()) {
    const std::uint8_t v = g.cost[i];
    if (v == cost::kLethal) return heightmap_colour::kCostObstacle;
    if (v != cost::kFree && v != cost::kUnknown) return heightmap_colour::kCostInflated;
    if (v == cost::kUnknown) return heightmap_colour::kCostUnknown;
    return heightmap_colour::kCostFree;
  }
  return occupancy < 0 ? heightmap_colour::kCostUnknown : heightmap_colour::kCostFree;
}

void legend(cv::Mat& img, int left, const HeightmapOptions& o) {
  const int top = 24, bottom = img.rows - 24;
  if (bottom - top < 20) return;
  for (int row = top; row <= bottom; ++row) {
    const double z = o.z_max - (o.z_max - o.z_min) * (row - top) / double(bottom - top);
    cv::line(img, {left + 8, row}, {left + 24, row}, scalar(height_colour(z, o.z_min, o.z_max)));
  }
  cv::rectangle(img, {left + 8, top}, {left + 24, bottom}, cv::Scalar(0, 0, 0), 1);
  char text[32];
  std::snprintf(text, sizeof text, "%.2f m", o.z_max);
  cv::putText(img, text, {left + 28, top + 8}, cv::FONT_HERSHEY_SIMPLEX, 0.35,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::snprintf(text, sizeof text, "%.2f m", o.z_min);
  cv::putText(img, text, {left + 28, bottom}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0),
              1, cv::LINE_AA);
  cv::putText(img, "z", {left + 12, top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0),
              1, cv::LINE_AA);
}

}  // namespace

cv::Vec3b height_colour(double z, double z_min, double z_max) {
  static const cv::Mat lut = [] {
    cv::Mat ramp(1, 256, CV_8UC1), out;
    for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
    cv::applyColorMap(ramp, out, cv::COLORMAP_BONE);
    return out;
  }();
  const double t = z_max > z_min ? std::clamp((z - z_min) / (z_max - z_min), 0.0, 1.0) : 0.0;
  return lut.at<cv::Vec3b>(0, static_cast<int>(std::lround(t * kScaleTop)));
}

HeightmapRegion heightmap_region(const HeightmapScene& scene, const HeightmapOptions& o) {
  double x_min, y_min, x_max, y_max;
  if (o.region) {
    x_min = (*o.region)[0], y_min = (*o.region)[1], x_max = (*o.region)[2], y_max = (*o.region)[3];
  } else {
    const double inf = std::numeric_limits<double>::infinity();
    x_min = y_min = inf;
    x_max = y_max = -inf;
    auto add = [&](double x, double y) {
      if (!std::isfinite(x) || !std::isfinite(y)) return;
      x_min = std::min(x_min, x), x_max = std::max(x_max, x);
      y_min = std::min(y_min, y), y_max = std::max(y_max, y);
    };
    for (const auto& p : scene.cloud.points.points)
      if (finite(p)) add(p.x, p.y);
    if (scene.entry) add(scene.entry->pose.x, scene.entry->pose.y);
    if (scene.robot) add(scene.robot->x, scene.robot->y);
    for (const Path* path : {scene.path, scene.subgoals})
      if (path)
        for (const PlanarPose& p : path->poses) add(p.x, p.y);
    if (!(x_max >= x_min))
      throw Error("heightmap_png: nothing to draw: the cloud has no finite point and no "
                  "overlay has a pose; give `region`");
    x_min -= o.margin, y_min -= o.margin, x_max += o.margin, y_max += o.margin;
  }
  HeightmapRegion r;
  r.cell = o.cell;
  r.x0 = x_min;
  r.y0 = y_min;
  const double w = std::ceil((x_max - x_min) / o.cell - 1e-9);
  const double h = std::ceil((y_max - y_min) / o.cell - 1e-9);
  if (!(w <= o.max_cells && h <= o.max_cells))
    throw Error("heightmap_png: the region [" + std::to_string(x_min) + ", " +
                std::to_string(x_max) + "] x [" + std::to_string(y_min) + ", " +
                std::to_string(y_max) + "] m is over " + std::to_string(o.max_cells) +
                " cells of " + std::to_string(o.cell) + " m a side: give `region` or a larger `cell`");
  r.width = std::max(1, static_cast<int>(w));
  r.height = std::max(1, static_cast<int>(h));
  return r;
}

cv::Mat render_heightmap(const HeightmapScene& scene, const HeightmapRegion& r,
                         const HeightmapOptions& o) {
  const long n = static_cast<long>(r.width) * r.height;
  std::vector<float> top(static_cast<std::size_t>(n), -std::numeric_limits<float>::infinity());
  for (const auto& p : scene.cloud.points.points) {
    if (!finite(p)) continue;
    const long i = cell_of(r, p.x, p.y);
    if (i >= 0) top[i] = std::max(top[i], p.z);
  }
  cv::Mat cells(r.height, r.width, CV_8UC3);
  for (long i = 0; i < n; ++i)
    cells.at<cv::Vec3b>(cell_pixel(r, i)) = std::isfinite(top[i])
                                                ? height_colour(top[i], o.z_min, o.z_max)
                                                : heightmap_colour::kNoData;
  // Fig. 5's inliers: points inside the rectangle on its plane.
  if (scene.floor && scene.floor->found) {
    const auto& f = *scene.floor;
    const double c = std::cos(f.yaw), s = std::sin(f.yaw);
    const Eigen::Vector3d normal = f.plane.head<3>();
    for (const auto& p : scene.cloud.points.points) {
      if (!finite(p)) continue;
      const double dx = p.x - f.cx, dy = p.y - f.cy;
      const double along = c * dx + s * dy, across = -s * dx + c * dy;
      if (std::abs(along) > 0.5 * f.length || std::abs(across) > 0.5 * f.width) continue;
      if (std::abs(normal.dot(Eigen::Vector3d(p.x, p.y, p.z)) + f.plane[3]) >
          o.floor_inlier_distance)
        continue;
      const long i = cell_of(r, p.x, p.y);
      if (i >= 0) cells.at<cv::Vec3b>(cell_pixel(r, i)) = heightmap_colour::kFloorInlier;
    }
  }
  if (scene.impingements)
    for (const auto& p : scene.impingements->points.points) {
      if (!finite(p)) continue;
      const long i = cell_of(r, p.x, p.y);
      if (i >= 0) cells.at<cv::Vec3b>(cell_pixel(r, i)) = heightmap_colour::kImpingement;
    }
  const int s = o.scale;
  const int panel = r.width * s;
  const int panels = scene.grid ? 2 : 1;
  cv::Mat img(r.height * s, panels * panel + kLegendWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat left = img(cv::Rect(0, 0, panel, r.height * s));
  cv::resize(cells, left, left.size(), 0, 0, cv::INTER_NEAREST);
  draw_overlays(img, scene, Projection{r, s, 0}, o, true);
  if (scene.grid) {
    const OccupancyGrid& g = *scene.grid;
    const std::size_t cells_in_grid =
        static_cast<std::size_t>(std::max(g.width, 0)) * static_cast<std::size_t>(std::max(g.height, 0));
    if (g.cells.size() != cells_in_grid || (!g.cost.empty() && g.cost.size() != cells_in_grid))
      throw Error("heightmap_png: input 'grid' is " + std::to_string(g.width) + " x " +
                  std::to_string(g.height) + " but holds " + std::to_string(g.cells.size()) +
                  " cells and " + std::to_string(g.cost.size()) + " cost values");
    cv::Mat costs(r.height, r.width, CV_8UC3);
    for (long i = 0; i < n; ++i) {
      const double x = r.x0 + (i % r.width + 0.5) * r.cell, y = r.y0 + (i / r.width + 0.5) * r.cell;
      costs.at<cv::Vec3b>(cell_pixel(r, i)) = cost_colour(g, x, y);
    }
    cv::Mat right = img(cv::Rect(panel, 0, panel, r.height * s));
    cv::resize(costs, right, right.size(), 0, 0, cv::INTER_NEAREST);
    draw_overlays(img, scene, Projection{r, s, panel}, o, false);
    cv::line(img, {panel, 0}, {panel, img.rows - 1}, cv::Scalar(255, 255, 255), 1);
  }
  legend(img, panels * panel, o);
  char caption[96];
  std::snprintf(caption, sizeof caption, "frame %lld  t %.2f s  %s",
                static_cast<long long>(scene.frame), scene.stamp, scene.cloud.frame_id.c_str());
  cv::putText(img, caption, {4, 12}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  return img;
}

void write_heightmap_png(const std::filesystem::path& file, const cv::Mat& picture) {
  plexus::write_atomically(file, "heightmap_png", [&](const std::filesystem::path& temporary) {
    bool written = false;
    try {
      written = cv::imwrite(temporary.string(), picture);  // PNG: the temporary ends in .png
    } catch (const cv::Exception& e) {
      throw plexus::Error("heightmap_png: cannot write " + temporary.string() + ": " + e.what());
    }
    if (!written) throw plexus::Error("heightmap_png: cannot write " + temporary.string());
  });
}

}  // namespace plexus::sinks
