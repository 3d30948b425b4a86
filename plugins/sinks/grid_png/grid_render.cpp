// grid_render.cpp — the grid picture: cells and cost per pixel block, then the overlays drawn
// with OpenCV in sub-pixel coordinates (4 fractional bits), anti-aliased.
#include "grid_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "plexus/atomic_file.hpp"
#include "plexus/error.hpp"

namespace plexus::sinks {
namespace {

constexpr int kShift = 4;  // fractional bits of the drawing coordinates
constexpr double kOne = 1 << kShift;

cv::Scalar scalar(const cv::Vec3b& c) { return {double(c[0]), double(c[1]), double(c[2])}; }

cv::Vec3b blend(const cv::Vec3b& base, const cv::Vec3b& tint, double alpha) {
  cv::Vec3b out;
  for (int k = 0; k < 3; ++k)
    out[k] = static_cast<std::uint8_t>(std::lround((1.0 - alpha) * base[k] + alpha * tint[k]));
  return out;
}

cv::Vec3b cell_colour(std::int8_t occupancy, std::uint8_t cost, bool has_cost) {
  cv::Vec3b c = occupancy < 0               ? grid_colour::kUnknown
                : occupancy >= kOccupiedMin ? grid_colour::kOccupied
                : occupancy <= kFreeMax     ? grid_colour::kFree
                                            : grid_colour::kUncertain;
  if (!has_cost || occupancy >= kOccupiedMin || cost == cost::kFree || cost == cost::kUnknown)
    return c;
  if (cost == cost::kLethal) return grid_colour::kLethal;
  if (cost == cost::kInscribed) return grid_colour::kInscribed;
  return blend(c, grid_colour::kDecay, 0.15 + 0.6 * cost / 252.0);
}

// World metres to picture pixels (with kShift fractional bits).
struct Projection {
  const OccupancyGrid& grid;
  int scale;
  // OpenCV draws with pixel i's centre at coordinate i, so a cell's block of pixels
  // [x * scale, (x + 1) * scale) spans [x * scale - 0.5, (x + 1) * scale - 0.5).
  cv::Point2d pixel(double x, double y) const {
    return {(x - grid.origin_x) / grid.resolution * scale - 0.5,
            (grid.height - (y - grid.origin_y) / grid.resolution) * scale - 0.5};
  }
  cv::Point point(double x, double y) const {
    const cv::Point2d p = pixel(x, y);
    return {static_cast<int>(std::lround(p.x * kOne)), static_cast<int>(std::lround(p.y * kOne))};
  }
  int length(double metres) const {
    return static_cast<int>(std::lround(metres / grid.resolution * scale * kOne));
  }
};

void polyline(cv::Mat& img, const Projection& pr, const std::vector<PlanarPose>& poses,
              const cv::Vec3b& colour, int thickness) {
  if (poses.empty()) return;
  std::vector<cv::Point> pts;
  pts.reserve(poses.size());
  for (const PlanarPose& p : poses)
    if (std::isfinite(p.x) && std::isfinite(p.y)) pts.push_back(pr.point(p.x, p.y));
  if (pts.size() == 1) {
    cv::circle(img, pts[0], std::max(1, thickness / 2) << kShift, scalar(colour), cv::FILLED,
               cv::LINE_AA, kShift);
    return;
  }
  cv::polylines(img, pts, false, scalar(colour), thickness, cv::LINE_AA, kShift);
}

void heading_tick(cv::Mat& img, const Projection& pr, const PlanarPose& p, double from,
                  double to, const cv::Vec3b& colour, int thickness) {
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  cv::line(img, pr.point(p.x + from * c, p.y + from * s), pr.point(p.x + to * c, p.y + to * s),
           scalar(colour), thickness, cv::LINE_AA, kShift);
}

void scale_bar(cv::Mat& img, const OccupancyGrid& grid, int scale) {
  const double metres_per_pixel = grid.resolution / scale;
  const double metres = scale_bar_metres(0.25 * img.cols * metres_per_pixel);
  if (!(metres > 0)) return;
  const int length = static_cast<int>(std::lround(metres / metres_per_pixel));
  char label[32];
  std::snprintf(label, sizeof label, metres >= 1 ? "%.0f m" : "%.2g m", metres);
  const int x0 = 6, y0 = img.rows - 8;
  int baseline = 0;
  const cv::Size text = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &baseline);
  cv::rectangle(img, {x0 - 4, y0 - text.height - 10},
                {x0 + std::max(length, text.width) + 4, y0 + 5}, cv::Scalar(255, 255, 255),
                cv::FILLED);
  cv::rectangle(img, {x0, y0 - 1}, {x0 + length, y0 + 2}, cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(img, label, {x0, y0 - 5}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
}

}  // namespace

double scale_bar_metres(double max_metres) {
  if (!(max_metres > 0) || !std::isfinite(max_metres)) return 0.0;
  const double decade = std::pow(10.0, std::floor(std::log10(max_metres)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * decade <= max_metres * (1 + 1e-12)) return m * decade;
  return decade;
}

cv::Mat render_grid(const GridScene& scene, const GridRenderOptions& options) {
  const OccupancyGrid& g = scene.grid;
  const std::size_t n = static_cast<std::size_t>(std::max(g.width, 0)) *
                        static_cast<std::size_t>(std::max(g.height, 0));
  if (g.width <= 0 || g.height <= 0 || g.cells.size() != n)
    throw Error("grid_png: the grid is " + std::to_string(g.width) + " x " +
                std::to_string(g.height) + " but holds " + std::to_string(g.cells.size()) +
                " cells");
  if (!g.cost.empty() && g.cost.size() != n)
    throw Error("grid_png: the grid has " + std::to_string(n) + " cells but " +
                std::to_string(g.cost.size()) + " cost values");
  const int s = options.scale;
  const bool has_cost = !g.cost.empty();
  cv::Mat cells(g.height, g.width, CV_8UC3);
  for (int y = 0; y < g.height; ++y) {
    auto* row = cells.ptr<cv::Vec3b>(g.height - 1 - y);
    for (int x = 0; x < g.width; ++x) {
      const std::size_t i = g.index(x, y);
      row[x] = cell_colour(g.cells[i], has_cost ? g.cost[i] : 0, has_cost);
    }
  }
  cv::Mat img;
  cv::resize(cells, img, cv::Size(g.width * s, g.height * s), 0, 0, cv::INTER_NEAREST);

  const Projection pr{g, s};
  const double r = options.robot_radius;
  const int line = std::max(2, s / 2);
  if (scene.goal) {
    const PlanarPose& p = scene.goal->pose;
    const double arm = std::max(r, 2 * g.resolution);
    cv::line(img, pr.point(p.x - arm, p.y - arm), pr.point(p.x + arm, p.y + arm),
             scalar(grid_colour::kGoal), line, cv::LINE_AA, kShift);
    cv::line(img, pr.point(p.x - arm, p.y + arm), pr.point(p.x + arm, p.y - arm),
             scalar(grid_colour::kGoal), line, cv::LINE_AA, kShift);
    cv::circle(img, pr.point(p.x, p.y), std::max(pr.length(scene.goal->tolerance), 1),
               scalar(grid_colour::kGoal), std::max(1, line / 2), cv::LINE_AA, kShift);
  }
  if (scene.path) polyline(img, pr, scene.path->poses, grid_colour::kPath, line);
  if (scene.trajectory) polyline(img, pr, scene.trajectory->poses, grid_colour::kTrajectory, line);
  polyline(img, pr, scene.truth_trail, grid_colour::kTruth, line);
  polyline(img, pr, scene.robot_trail, grid_colour::kRobotTrail, line);
  if (scene.robot) {
    const PlanarPose& p = *scene.robot;
    cv::circle(img, pr.point(p.x, p.y), std::max(pr.length(r), 1), scalar(grid_colour::kRobot),
               cv::FILLED, cv::LINE_AA, kShift);
    heading_tick(img, pr, p, r, 2 * r, grid_colour::kRobot, line);
  }
  if (scene.truth) {
    const PlanarPose& p = *scene.truth;
    cv::circle(img, pr.point(p.x, p.y), std::max(pr.length(r), 1), scalar(grid_colour::kTruth),
               std::max(1, line / 2), cv::LINE_AA, kShift);
    heading_tick(img, pr, p, r, 2 * r, grid_colour::kTruth, std::max(1, line / 2));
  }
  scale_bar(img, g, s);
  char caption[64];
  std::snprintf(caption, sizeof caption, "frame %lld  t %.2f s",
                static_cast<long long>(scene.frame), scene.stamp);
  cv::putText(img, caption, {4, 12}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  return img;
}

void write_grid_png(const std::filesystem::path& file, const cv::Mat& picture) {
  plexus::write_atomically(file, "grid_png", [&](const std::filesystem::path& temporary) {
    bool written = false;
    try {
      written = cv::imwrite(temporary.string(), picture);  // PNG: the temporary ends in .png
    } catch (const cv::Exception& e) {
      throw plexus::Error("grid_png: cannot write " + temporary.string() + ": " + e.what());
    }
    if (!written) throw plexus::Error("grid_png: cannot write " + temporary.string());
  });
}

}  // namespace plexus::sinks
