// vehicle_detector.cpp — seed 002, §III's vehicle detection as 2-D template matching: a max-z
// heightmap of the obstacle points, a coarse template (footprint, box tops, a free ring) and a
// coarse-to-fine search over (x, y, yaw) that compares every maximum with its 180° flip.
#include "vehicle_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "plexus/error.hpp"
#include "plexus/types/navigation.hpp"

namespace plexus::segmenters {
namespace {

constexpr double kPi = 3.141592653589793;
// m: a box this close to the footprint's side is flush with it (its face is the body's side).
constexpr double kFlush = 0.01;


struct Candidate {
  double score = -std::numeric_limits<double>::infinity();
  double x = 0.0, y = 0.0, yaw = 0.0;
};

bool yaw_allowed(double yaw, const VehicleDetectorOptions& o) {
  if (o.yaw_max - o.yaw_min >= 2.0 * kPi - 1e-9) return true;
  double d = std::fmod(yaw - o.yaw_min, 2.0 * kPi);
  if (d < 0) d += 2.0 * kPi;
  return d <= o.yaw_max - o.yaw_min + 1e-9;
}

bool centre_allowed(double x, double y, const VehicleDetectorOptions& o) {
  return x >= o.region[0] && y >= o.region[1] && x <= o.region[2] && y <= o.region[3];
}

// The best pose of an exhaustive grid around `seed`: x, y within ±half_xy in steps of step_xy,
// yaw within ±half_yaw in steps of step_yaw, poses outside the search bounds skipped. The score
// is piecewise constant below a cell (a sample reads the cell it falls in), so the pose
// returned is the mean of the grid poses tying for the best: the middle of the plateau, not
// its first corner in the scan order (which biased every level toward -x, -y).
Candidate refine(const VehicleTemplate& t, const ScoreCells& map, const Candidate& seed,
                 double half_xy, double step_xy, double half_yaw, double step_yaw,
                 const VehicleDetectorOptions& o) {
  struct Scored {
    double score;
    int i, j, k;
  };
  std::vector<Scored> all;
  double best = -std::numeric_limits<double>::infinity();
  const int nxy = int(std::lround(half_xy / step_xy)), nyaw = int(std::lround(half_yaw / step_yaw));
  for (int k = -nyaw; k <= nyaw; ++k) {
    const double yaw = plexus::wrap_angle(seed.yaw + k * step_yaw);
    if (!yaw_allowed(yaw, o)) continue;
    const VehicleTemplate::Turned turned = t.turn(yaw, map.cell);
    for (int j = -nxy; j <= nxy; ++j)
      for (int i = -nxy; i <= nxy; ++i) {
        const double x = seed.x + i * step_xy, y = seed.y + j * step_xy;
        if (!centre_allowed(x, y, o)) continue;
        const double s = t.score(map, turned, x, y);
        all.push_back({s, i, j, k});
        best = std::max(best, s);
      }
  }
  Candidate c;
  if (all.empty()) return c;
  double si = 0, sj = 0, sk = 0;
  int ties = 0;
  for (const Scored& a : all) {
    if (a.score < best - 1e-9) continue;
    si += a.i, sj += a.j, sk += a.k;
    ++ties;
  }
  c.score = best;
  c.x = seed.x + si / ties * step_xy;
  c.y = seed.y + sj / ties * step_xy;
  c.yaw = plexus::wrap_angle(seed.yaw + sk / ties * step_yaw);
  return c;
}

Candidate flipped(const Candidate& c) {
  return {c.score, c.x, c.y, plexus::wrap_angle(c.yaw + kPi)};
}

// A point of the near side's faces in the template's side frame: a along the vehicle axis from
// the centre, s outward along the side's normal, w its weight (inverse depth-noise variance).
struct FacePoint {
  double a, s, w;
};

// The line s = s0 + slope * a through the face points, robust: iteratively reweighted least
// squares with Huber's weights on the noise-normalised residuals (the scale from their median
// absolute deviation), from a start at the median offset. The band has already cut the far
// outliers (clutter, the ends' faces); Huber discounts what is left (the seat's side, inset
// 2 cm, top points that slipped through).
void fit_side_line(const std::vector<FacePoint>& face, double& s0, double& slope) {
  std::vector<double> offsets(face.size());
  for (std::size_t i = 0; i < face.size(); ++i) offsets[i] = face[i].s;
  std::nth_element(offsets.begin(), offsets.begin() + offsets.size() / 2, offsets.end());
  s0 = offsets[offsets.size() / 2];
  slope = 0.0;
  std::vector<double> normalised(face.size());
  for (int iteration = 0; iteration < 8; ++iteration) {
    for (std::size_t i = 0; i < face.size(); ++i)
      normalised[i] = std::abs(face[i].s - s0 - slope * face[i].a) * std::sqrt(face[i].w);
    std::vector<double> sorted = normalised;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double scale = std::max(1e-9, 1.4826 * sorted[sorted.size() / 2]);
    const double huber = 1.345 * scale;
    double sw = 0, sa = 0, ss = 0, saa = 0, sas = 0;
    for (std::size_t i = 0; i < face.size(); ++i) {
      const FacePoint& f = face[i];
      const double w = f.w * (normalised[i] <= huber ? 1.0 : huber / normalised[i]);
      sw += w, sa += w * f.a, ss += w * f.s, saa += w * f.a * f.a, sas += w * f.a * f.s;
    }
    const double det = sw * saa - sa * sa;
    if (!(det > 1e-12 * sw * sw)) return;
    slope = (sw * sas - sa * ss) / det;
    s0 = (ss - slope * sa) / sw;
  }
}

// seed 002, §III registers the view to the vehicle before the doorway search, and the doorway
// takes the vehicle's axis from here: the template, on 5 cm cells, leaves its yaw a degree or
// two off and its side a few cm toward the robot (noisy face points fill cells just outside
// the true edge). The long side facing the viewpoint is a vertical face over the whole body
// (the chassis up to the floor, the hood's, dashboard's and rear deck's sides): a line through
// its points gives the yaw and the side's offset; the template keeps the front/back decision
// and the position along the axis.
void refine_near_side(const pcl::PointCloud<pcl::PointXYZ>& points, const Heightmap& fine,
                      const Eigen::Vector2d& viewpoint, const VehicleDetectorOptions& o,
                      VehicleDetection& d) {
  const Eigen::Vector2d centre(d.x, d.y), axis(std::cos(d.yaw), std::sin(d.yaw));
  const Eigen::Vector2d lateral(-axis.y(), axis.x());
  const bool left = lateral.dot(viewpoint - centre) >= 0;  // the near side is +y_v
  const Eigen::Vector2d normal = left ? lateral : -lateral;
  const double half_width = 0.5 * o.width, reach = 0.5 * o.length - o.side_band;
  // Where the near side is one vertical face: along the boxes flush with it (a box of a
  // heightmap model is solid from the ground to its top), their ends cut by the band (the
  // faces across the side there — dashboard's back, rear deck's front — would smear the line
  // inward), up to their top less the clearance (the top surface's noisy points). Between
  // them (hubo_ingress's doorway) the seat's side is 2 cm inside the body's and was seen to
  // turn the line by 0.4°.
  struct Span {
    double a0, a1, top;
  };
  std::vector<Span> spans;
  for (const TemplateBox& b : o.boxes) {
    const bool flush = left ? b.y1 >= half_width - kFlush : b.y0 <= -half_width + kFlush;
    const double a0 = std::max(-reach, b.x0 + o.side_band), a1 = std::min(reach, b.x1 - o.side_band);
    if (flush && b.top <= o.max_height && a1 > a0)
      spans.push_back({a0, a1, b.top - o.side_top_clearance});
  }
  // Below the lowest top just inside the side (hubo_ingress's floor, 0.15-0.40 m, seed 002
  // §III) the chassis is one face over the whole length: the only face in view at P_entry,
  // where the cameras see the doorway's 0.6 m and not the hood's or the rear deck's sides.
  // The lowest top: the 5th percentile of the cells' tops 0.5-1.5 band inside the side.
  std::vector<float> inside;
  for (int r = 0; r < fine.rows; ++r)
    for (int c = 0; c < fine.cols; ++c) {
      if (!fine.occupied(c, r)) continue;
      const Eigen::Vector2d q =
          Eigen::Vector2d(fine.x0 + (c + 0.5) * fine.cell, fine.y0 + (r + 0.5) * fine.cell) -
          centre;
      const double depth = half_width - normal.dot(q);
      if (std::abs(axis.dot(q)) <= reach && depth >= 0.5 * o.side_band &&
          depth <= 1.5 * o.side_band)
        inside.push_back(fine.at(c, r));
    }
  double chassis_top = -1.0;
  if (!inside.empty()) {
    std::nth_element(inside.begin(), inside.begin() + inside.size() / 20, inside.end());
    chassis_top = inside[inside.size() / 20] - o.side_top_clearance;
  }
  const float low = float(o.side_min_height);
  double s0 = half_width, slope = 0.0;
  std::vector<FacePoint> face;
  // Twice: the points near the matched side, then near the first line (a yaw error of 5°
  // moves the side's ends by 10 cm, the whole band).
  for (int round = 0; round < 2; ++round) {
    face.clear();
    double a_min = reach, a_max = -reach;
    for (const auto& p : points.points) {
      if (!(p.z >= low) || !std::isfinite(p.x) || !std::isfinite(p.y)) continue;
      const Eigen::Vector2d q = Eigen::Vector2d(p.x, p.y) - centre;
      const double a = axis.dot(q), s = normal.dot(q);
      if (std::abs(s - s0 - slope * a) > o.side_band) continue;
      bool on_face = p.z <= chassis_top;
      for (const Span& f : spans) on_face = on_face || (a >= f.a0 && a <= f.a1 && p.z <= f.top);
      if (!on_face) continue;
      // Depth noise grows with the square of the range: weight 1 / range^4 (from 0.5 m).
      const double range = std::max(0.5, (Eigen::Vector2d(p.x, p.y) - viewpoint).norm());
      face.push_back({a, s, 1.0 / (range * range * range * range)});
      a_min = std::min(a_min, a), a_max = std::max(a_max, a);
    }
    d.side_points = face.size();
    if (int(face.size()) < o.side_min_points) {
      d.side_why = std::to_string(face.size()) + " face points on the near side, fewer than "
                   "side_min_points " + std::to_string(o.side_min_points);
      return;
    }
    if (a_max - a_min < o.side_min_span) {
      d.side_why = "the near side's face points span " + std::to_string(a_max - a_min) +
                   " m along the axis, less than side_min_span";
      return;
    }
    fit_side_line(face, s0, slope);
  }
  const double turn = std::atan(slope);
  if (!(std::abs(turn) <= o.side_max_turn) || !(std::abs(s0 - half_width) <= o.side_band)) {
    d.side_why = "the near side's line is off the template by " + std::to_string(turn * 180 / kPi) +
                 " deg, " + std::to_string(s0 - half_width) + " m";
    return;
  }
  // The side's line through (a, s0 + slope a); the new axis along it (the template's sense,
  // so front and back stay the template's), the centre half a width inside it at a = 0.
  const Eigen::Vector2d new_axis = (axis + slope * normal).normalized();
  const Eigen::Vector2d new_normal =
      normal.dot(Eigen::Vector2d(-new_axis.y(), new_axis.x())) >= 0
          ? Eigen::Vector2d(-new_axis.y(), new_axis.x())
          : Eigen::Vector2d(new_axis.y(), -new_axis.x());
  const Eigen::Vector2d new_centre = centre + s0 * normal - half_width * new_normal;
  d.x = new_centre.x(), d.y = new_centre.y();
  d.yaw = std::atan2(new_axis.y(), new_axis.x());
  d.side_refined = true;
}

}  // namespace

std::vector<TemplateBox> default_template_boxes() {
  return {
      {0.7, 1.2, -0.6, 0.6, 0.75},     // hood
      {0.5, 0.7, -0.6, 0.6, 0.95},     // dashboard
      {-0.85, -0.75, -0.58, 0.58, 1.1},  // seat back
      {-1.0, 0.8, -0.65, 0.65, 1.9},   // roof
      {-1.2, -0.85, -0.6, 0.6, 0.75},  // rear deck
  };
}

void validate(const VehicleDetectorOptions& o) {
  if (!(o.length > 0.1 && o.width > 0.1))
    throw plexus::ParamError("footprint", "length and width must exceed 0.1 m");
  for (const TemplateBox& b : o.boxes)
    if (!(b.x1 > b.x0 && b.y1 > b.y0 && b.top > 0))
      throw plexus::ParamError("boxes", "each box needs x0 < x1, y0 < y1 and a top above 0");
  if (!(o.cell > 0.0 && o.cell <= 0.5))
    throw plexus::ParamError("cell", "must be in (0, 0.5] m");
  if (!(o.cell * 4 < std::min(o.length, o.width)))
    throw plexus::ParamError("cell", "the coarsest level (4 cells) must be smaller than the "
                                     "footprint's width");
  if (!(o.max_height > 0)) throw plexus::ParamError("max_height", "must be positive");
  if (!(o.height_tolerance > 0)) throw plexus::ParamError("height_tolerance", "must be positive");
  if (!(o.free_weight >= 0)) throw plexus::ParamError("free_weight", "must not be negative");
  if (!(o.ground_threshold >= 0))
    throw plexus::ParamError("ground_threshold", "must not be negative");
  if (!(o.ring >= 0)) throw plexus::ParamError("ring", "must not be negative");
  if (!(o.margin >= 0)) throw plexus::ParamError("margin", "must not be negative");
  if (!(o.region[0] < o.region[2] && o.region[1] < o.region[3]))
    throw plexus::ParamError("region", "needs xmin < xmax and ymin < ymax");
  if (!(o.yaw_min < o.yaw_max && o.yaw_max - o.yaw_min <= 2 * kPi + 1e-9))
    throw plexus::ParamError("yaw_range", "needs min < max, at most 360 degrees apart");
  if (!(o.coarse_yaw_step > 0 && o.coarse_yaw_step <= kPi / 4))
    throw plexus::ParamError("coarse_yaw_step", "must be in (0, 45] degrees");
  if (o.coarse_peaks < 1) throw plexus::ParamError("coarse_peaks", "must be at least 1");
  if (!(o.side_band > 0 && o.side_band < 0.5 * o.width))
    throw plexus::ParamError("side_band", "must be in (0, half the footprint's width) m");
  if (!(o.side_min_height >= 0)) throw plexus::ParamError("side_min_height", "must not be negative");
  if (!(o.side_top_clearance >= 0))
    throw plexus::ParamError("side_top_clearance", "must not be negative");
  if (o.side_min_points < 3) throw plexus::ParamError("side_min_points", "must be at least 3");
  if (!(o.side_min_span > 0 && o.side_min_span < o.length))
    throw plexus::ParamError("side_min_span", "must be in (0, the footprint's length) m");
  if (!(o.side_max_turn > 0 && o.side_max_turn <= kPi / 4))
    throw plexus::ParamError("side_max_turn", "must be in (0, 45] degrees");
  bool any_box = false;
  for (const TemplateBox& b : o.boxes) any_box = any_box || b.top <= o.max_height;
  if (!any_box)
    throw plexus::ParamError("boxes", "no box has its top at or below max_height: the "
                                      "template could not tell front from back");
}

Eigen::Isometry3d planar_pose(double x, double y, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, 0.0);
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

std::size_t Heightmap::occupied_cells() const {
  return std::size_t(
      std::count_if(height.begin(), height.end(), [](float h) { return h > kFree; }));
}

Heightmap build_heightmap(const pcl::PointCloud<pcl::PointXYZ>& points, double cell,
                          double max_height, const Eigen::Vector4d& region,
                          const pcl::PointCloud<pcl::PointXYZ>* ground, double ground_threshold,
                          double reach) {
  Heightmap map;
  map.cell = cell;
  float x_lo = std::numeric_limits<float>::max(), y_lo = x_lo;
  float x_hi = -x_lo, y_hi = -x_lo;
  const float rx0 = float(region[0]), ry0 = float(region[1]);
  const float rx1 = float(region[2]), ry1 = float(region[3]);
  const float top = float(max_height);
  const auto keep = [&](const pcl::PointXYZ& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && p.z <= top &&
           p.x >= rx0 && p.x <= rx1 && p.y >= ry0 && p.y <= ry1;
  };
  for (const auto& p : points.points) {
    if (!keep(p)) continue;
    x_lo = std::min(x_lo, p.x), x_hi = std::max(x_hi, p.x);
    y_lo = std::min(y_lo, p.y), y_hi = std::max(y_hi, p.y);
  }
  if (x_lo > x_hi) return map;
  // Grown by `reach` (within the region): free ground beyond the outermost obstacles bounds a
  // footprint pushed toward the robot, and a template centred near the obstacles reads inside
  // the map (no bounds check per sample).
  x_lo = std::max(rx0, x_lo - float(reach)), y_lo = std::max(ry0, y_lo - float(reach));
  x_hi = std::min(rx1, x_hi + float(reach)), y_hi = std::min(ry1, y_hi + float(reach));
  // The origin on a multiple of 4 cells so that the pooled levels' cells nest.
  const double step = 4 * cell;
  map.x0 = std::floor(x_lo / step) * step;
  map.y0 = std::floor(y_lo / step) * step;
  map.cols = 4 * (int(std::floor((x_hi - map.x0) / step)) + 1);
  map.rows = 4 * (int(std::floor((y_hi - map.y0) / step)) + 1);
  map.height.assign(std::size_t(map.cols) * map.rows, Heightmap::kUnobserved);
  const double inv = 1.0 / cell;
  for (const auto& p : points.points) {
    if (!keep(p)) continue;
    const int c = std::min(map.cols - 1, int((p.x - map.x0) * inv));
    const int r = std::min(map.rows - 1, int((p.y - map.y0) * inv));
    float& h = map.height[std::size_t(r) * map.cols + c];
    h = std::max(h, p.z);
  }
  if (ground == nullptr) return map;
  const float level = float(ground_threshold);
  for (const auto& p : ground->points) {
    if (!(std::abs(p.z) <= level) || !std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    const double u = (p.x - map.x0) * inv, v = (p.y - map.y0) * inv;
    if (u < 0 || v < 0 || u >= map.cols || v >= map.rows) continue;
    float& h = map.height[std::size_t(v) * map.cols + std::size_t(u)];
    h = std::max(h, Heightmap::kFree);
  }
  return map;
}

Heightmap pool(const Heightmap& fine) {
  Heightmap m;
  m.x0 = fine.x0, m.y0 = fine.y0, m.cell = 2 * fine.cell;
  m.cols = (fine.cols + 1) / 2, m.rows = (fine.rows + 1) / 2;
  m.height.assign(std::size_t(m.cols) * m.rows, Heightmap::kUnobserved);
  for (int r = 0; r < fine.rows; ++r)
    for (int c = 0; c < fine.cols; ++c) {
      float& h = m.height[std::size_t(r / 2) * m.cols + c / 2];
      h = std::max(h, fine.at(c, r));
    }
  return m;
}

VehicleTemplate::VehicleTemplate(const VehicleDetectorOptions& o, double cell, bool symmetric)
    : tolerance_(float(o.height_tolerance)) {
  // Samples on a grid of `cell` centred on the vehicle; a sample stands for its cell, so its
  // expected top is the highest box top within the cell (as the max-pooled map reads it) and
  // it is footprint when any of the cell is.
  const double hl = 0.5 * o.length, hw = 0.5 * o.width;
  const int nx = int(std::ceil((hl + o.ring) / cell - 0.5));
  const int ny = int(std::ceil((hw + o.ring) / cell - 0.5));
  const int sub = std::max(1, int(std::lround(cell / 0.0125)));
  // The highest box top within the cell centred at (cx, cy), -1 for none; `in` tells whether
  // any of the cell is footprint.
  const auto top_at = [&](double cx, double cy, bool& in) {
    float top = -1.0f;
    in = false;
    for (int b = 0; b < sub; ++b)
      for (int a = 0; a < sub; ++a) {
        const double x = cx + ((a + 0.5) / sub - 0.5) * cell;
        const double y = cy + ((b + 0.5) / sub - 0.5) * cell;
        if (std::abs(x) > hl || std::abs(y) > hw) continue;
        in = true;
        for (const TemplateBox& box : o.boxes)
          if (box.top <= o.max_height && x >= box.x0 && x <= box.x1 && y >= box.y0 &&
              y <= box.y1)
            top = std::max(top, float(box.top));
      }
    return top;
  };
  struct Sample {
    float x, y, top, top2;
    int kind;  // 0 box, 1 interior, 2 ring
  };
  std::vector<Sample> samples;
  for (int j = -ny; j <= ny; ++j)
    for (int i = -nx; i <= nx; ++i) {
      const double cx = i * cell, cy = j * cell;
      bool in_footprint = false, mirrored_in = false;
      const float top = top_at(cx, cy, in_footprint);
      const float top2 = symmetric ? top_at(-cx, -cy, mirrored_in) : top;
      if (in_footprint)
        samples.push_back({float(cx), float(cy), top, top2, top > 0 || top2 > 0 ? 0 : 1});
      else if (std::abs(cx) <= hl + o.ring && std::abs(cy) <= hw + o.ring)
        samples.push_back({float(cx), float(cy), 0.0f, 0.0f, 2});
    }
  std::stable_sort(samples.begin(), samples.end(),
                   [](const Sample& a, const Sample& b) { return a.kind < b.kind; });
  for (const Sample& p : samples) {
    x_.push_back(p.x), y_.push_back(p.y), top_.push_back(p.top), top2_.push_back(p.top2);
    boxes_ += p.kind == 0;
    ring_ += p.kind != 2;
  }
  normalizer_ = 1.0 / double(std::max<std::size_t>(1, ring_));
  reach_ = std::hypot(hl + o.ring, hw + o.ring) + cell;
}

VehicleTemplate::Turned VehicleTemplate::turn(double yaw, double map_cell) const {
  const float c = float(std::cos(yaw) / map_cell), s = float(std::sin(yaw) / map_cell);
  Turned t;
  t.du.resize(x_.size());
  t.dv.resize(x_.size());
  for (std::size_t i = 0; i < x_.size(); ++i) {
    t.du[i] = c * x_[i] - s * y_[i];
    t.dv[i] = s * x_[i] + c * y_[i];
  }
  return t;
}

ScoreCells score_cells(const Heightmap& map, const VehicleDetectorOptions& o) {
  ScoreCells s;
  s.x0 = map.x0, s.y0 = map.y0, s.cell = map.cell, s.cols = map.cols, s.rows = map.rows;
  s.ring_weight = float(o.ring_weight);
  s.cells.resize(map.height.size());
  for (std::size_t i = 0; i < map.height.size(); ++i) {
    const float h = map.height[i];
    ScoreCells::Cell& c = s.cells[i];
    if (h > Heightmap::kFree)
      c = {h, float(o.interior_weight)};
    else if (h > Heightmap::kUnobserved)
      c = {ScoreCells::kFar, -float(o.free_weight)};
    else
      c = {ScoreCells::kFar, 0.0f};
  }
  return s;
}

double VehicleTemplate::score(const ScoreCells& map, const Turned& t, double x, double y) const {
  ++scored_;
  const float ox = float((x - map.x0) / map.cell), oy = float((y - map.y0) / map.cell);
  const float inv_tol = 1.0f / tolerance_;
  const ScoreCells::Cell* cells = map.cells.data();
  const std::size_t stride = std::size_t(map.cols);
  // Every sample lies within reach_ of the centre: when the centre is that far inside the map
  // (the detector pads its maps so that it is), no read needs a bounds check.
  const float reach = float(reach_ / map.cell) + 1.0f;
  const bool inside = ox >= reach && oy >= reach && ox + reach < float(map.cols) &&
                      oy + reach < float(map.rows);
  const float cols = float(map.cols), rows = float(map.rows);
  static const ScoreCells::Cell kOff = {ScoreCells::kFar, 0.0f};
  const auto read = [&](std::size_t i) -> const ScoreCells::Cell& {
    const float u = ox + t.du[i], v = oy + t.dv[i];
    if (!inside && !(u >= 0.0f && v >= 0.0f && u < cols && v < rows)) return kOff;
    return cells[std::size_t(v) * stride + std::size_t(u)];
  };
  float sum = 0.0f;
  // A box sample: +1 .. -1 by the height agreement when occupied, else what an interior
  // sample gets on a free or unobserved cell (-free_weight or 0); symmetric: the better of
  // the top and the mirrored one (where the mirror has no box, the interior's value).
  const auto value = [&](const ScoreCells::Cell& c, float top) {
    if (top < 0.0f) return c.interior;
    const float occupied = c.height < ScoreCells::kFar ? 1.0f : 0.0f;
    const float agree = std::max(0.0f, 1.0f - std::abs(c.height - top) * inv_tol);
    return occupied * (2.0f * agree - 1.0f) + (1.0f - occupied) * c.interior;
  };
  for (std::size_t i = 0; i < boxes_; ++i) {
    const ScoreCells::Cell& c = read(i);
    sum += std::max(value(c, top_[i]), value(c, top2_[i]));
  }
  for (std::size_t i = boxes_; i < ring_; ++i) sum += read(i).interior;
  float ring = 0.0f;
  for (std::size_t i = ring_; i < x_.size(); ++i)
    ring += read(i).height < ScoreCells::kFar ? 1.0f : 0.0f;
  sum -= map.ring_weight * ring;
  return double(sum) * normalizer_;
}

VehicleDetection detect_vehicle(const pcl::PointCloud<pcl::PointXYZ>& points,
                                const VehicleDetectorOptions& o,
                                const pcl::PointCloud<pcl::PointXYZ>* ground,
                                const Eigen::Vector2d* viewpoint) {
  VehicleDetection d;
  if (points.empty()) {
    d.why = "empty cloud";
    return d;
  }
  const double reach = std::hypot(0.5 * o.length + o.ring, 0.5 * o.width + o.ring);
  const Eigen::Vector4d bounds = o.region + Eigen::Vector4d(-reach, -reach, reach, reach);
  const Heightmap fine =
      build_heightmap(points, o.cell, o.max_height, bounds, ground, o.ground_threshold,
                      reach + 0.5 * o.width + 8 * o.cell);
  d.occupied_cells = fine.occupied_cells();
  if (d.occupied_cells == 0) {
    d.why = "no finite point at or below max_height within the search region";
    return d;
  }
  const Heightmap mid_map = pool(fine), coarse_map = pool(mid_map);
  const ScoreCells fine_cells = score_cells(fine, o), mid = score_cells(mid_map, o),
                   coarse = score_cells(coarse_map, o);
  // The coarse template is made front/back symmetric when the whole turn is searched: its
  // yaws then span half a turn, and every peak is refined with its flip on the 2 x level.
  const bool full_turn = o.yaw_max - o.yaw_min >= 2.0 * kPi - 1e-9;
  const VehicleTemplate t0(o, fine.cell), t1(o, mid.cell), t2(o, coarse.cell, full_turn);

  // Coarse: every centre within the half width of an occupied coarse cell — the near side is
  // seen, so the centre is never farther from a vehicle point.
  const int grow = int(std::ceil(0.5 * o.width / coarse.cell));
  std::vector<unsigned char> near(coarse.cells.size(), 0);
  for (int r = 0; r < coarse.rows; ++r)
    for (int c = 0; c < coarse.cols; ++c) {
      if (!coarse_map.occupied(c, r)) continue;
      for (int j = std::max(0, r - grow); j <= std::min(coarse.rows - 1, r + grow); ++j)
        for (int i = std::max(0, c - grow); i <= std::min(coarse.cols - 1, c + grow); ++i)
          if ((i - c) * (i - c) + (j - r) * (j - r) <= grow * grow)
            near[std::size_t(j) * coarse.cols + i] = 1;
    }
  std::vector<Candidate> coarse_hits;
  const double span = full_turn ? kPi : o.yaw_max - o.yaw_min;
  const int yaws = std::max(1, int(std::ceil(span / o.coarse_yaw_step - 1e-9)));
  for (int k = 0; k < yaws; ++k) {
    const double yaw = plexus::wrap_angle(o.yaw_min + k * o.coarse_yaw_step);
    const VehicleTemplate::Turned turned = t2.turn(yaw, coarse.cell);
    for (int r = 0; r < coarse.rows; ++r)
      for (int c = 0; c < coarse.cols; ++c) {
        if (!near[std::size_t(r) * coarse.cols + c]) continue;
        const double x = coarse.x0 + (c + 0.5) * coarse.cell;
        const double y = coarse.y0 + (r + 0.5) * coarse.cell;
        if (!centre_allowed(x, y, o)) continue;
        const double s = t2.score(coarse, turned, x, y);
        if (s > 0) coarse_hits.push_back({s, x, y, yaw});
      }
  }
  if (coarse_hits.empty()) {
    d.why = "no vehicle: no pose of the template scores above 0 on the coarse heightmap";
    return d;
  }
  std::sort(coarse_hits.begin(), coarse_hits.end(),
            [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  // Distinct maxima: apart by half the footprint's width or, modulo the flip, 20°.
  std::vector<Candidate> peaks;
  for (const Candidate& h : coarse_hits) {
    bool distinct = true;
    for (const Candidate& p : peaks) {
      const double turn = std::abs(std::remainder(h.yaw - p.yaw, kPi));
      if (std::hypot(h.x - p.x, h.y - p.y) < 0.5 * o.width && turn < 0.35) distinct = false;
    }
    if (distinct) peaks.push_back(h);
    if (int(peaks.size()) >= o.coarse_peaks) break;
  }

  // Middle level: each peak and its flip, ±1 coarse cell and ±1 coarse yaw step.
  Candidate best_mid;
  for (const Candidate& p : peaks)
    for (const Candidate& seed : {p, flipped(p)}) {
      if (!yaw_allowed(seed.yaw, o)) continue;
      const Candidate c = refine(t1, mid, seed, coarse.cell, mid.cell, o.coarse_yaw_step,
                                 0.5 * o.coarse_yaw_step, o);
      if (c.score > best_mid.score) best_mid = c;
    }
  // Finest level: the best within ±2 fine cells and ±(a quarter coarse step + 1°) at 1°; its
  // flip within ±1 cell and ±2°, which wins if it scores higher (front and back decided on
  // the finest profile); then the winner within ±0.75 cell and ±0.25° in quarters.
  const double deg = kPi / 180.0;
  Candidate best = refine(t0, fine_cells, best_mid, mid.cell, fine.cell,
                          0.25 * o.coarse_yaw_step + deg, deg, o);
  Candidate flip = refine(t0, fine_cells, flipped(best), fine.cell, fine.cell, 2 * deg, deg, o);
  if (flip.score > best.score) {
    std::swap(best, flip);
    best = refine(t0, fine_cells, best, mid.cell, fine.cell, 0.25 * o.coarse_yaw_step + deg,
                  deg, o);
  }
  best = refine(t0, fine_cells, best, 0.75 * fine.cell, 0.25 * fine.cell, 0.25 * deg,
                0.25 * deg, o);
  d.poses_scored = t0.scored() + t1.scored() + t2.scored();
  d.samples_read = t0.scored() * t0.samples() + t1.scored() * t1.samples() +
                   t2.scored() * t2.samples();
  d.score = best.score;
  d.flip_score = std::isfinite(flip.score) ? flip.score : 0.0;
  d.x = d.template_x = best.x, d.y = d.template_y = best.y, d.yaw = d.template_yaw = best.yaw;
  d.found = best.score >= o.min_score;
  if (!d.found)
    d.why = "no vehicle: the best pose scores " + std::to_string(best.score) +
            ", below min_score " + std::to_string(o.min_score);
  else if (o.refine_side)
    refine_near_side(points, fine, viewpoint ? *viewpoint : Eigen::Vector2d::Zero(), o, d);
  else
    d.side_why = "refine_side is off";
  d.world_from_vehicle = planar_pose(d.x, d.y, d.yaw);
  return d;
}

std::vector<bool> vehicle_mask(const pcl::PointCloud<pcl::PointXYZ>& points,
                               const Eigen::Isometry3d& world_from_vehicle,
                               const VehicleDetectorOptions& o) {
  const Eigen::Isometry3d vehicle_from_world = world_from_vehicle.inverse();
  const Eigen::Matrix2d r = vehicle_from_world.linear().topLeftCorner<2, 2>();
  const Eigen::Vector2d t = vehicle_from_world.translation().head<2>();
  const double hl = 0.5 * o.length + o.margin, hw = 0.5 * o.width + o.margin;
  std::vector<bool> in(points.size(), false);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points.points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const Eigen::Vector2d q = r * Eigen::Vector2d(p.x, p.y) + t;
    in[i] = std::abs(q.x()) <= hl && std::abs(q.y()) <= hw;
  }
  return in;
}

void VehicleHold::add(const VehicleDetection& d) {
  if (!d.found) return;
  std::vector<Eigen::Vector3d>& into = d.side_refined ? refined_ : found_;
  into.emplace_back(d.x, d.y, d.yaw);
  if (static_cast<int>(into.size()) > window_) into.erase(into.begin());
}

Eigen::Vector3d VehicleHold::pose() const {
  const std::vector<Eigen::Vector3d>& from = refined_.empty() ? found_ : refined_;
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  std::vector<double> x, y, c, s;
  for (const Eigen::Vector3d& p : from) {
    x.push_back(p.x());
    y.push_back(p.y());
    c.push_back(std::cos(p.z()));
    s.push_back(std::sin(p.z()));
  }
  return {median(x), median(y), std::atan2(median(s), median(c))};
}

}  // namespace plexus::segmenters
