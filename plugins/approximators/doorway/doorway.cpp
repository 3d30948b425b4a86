// plugins/approximators/doorway/doorway.cpp — the floor slice, the horizontal RANSAC plane and
// the cross-entropy rectangle search of seed 002 §III (doorway.hpp).
//
//   FloorRectangle r = find_doorway(cloud, DoorwayOptions{}, Eigen::Vector2d::Zero());
#include "doorway.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_map>

namespace plexus::approximators {
namespace {

struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0.0;
  double distance(const Eigen::Vector3d& p) const { return n.dot(p) + d; }
};

// RANSAC over the slice for a plane whose normal is within max_tilt of vertical.
bool fit_horizontal_plane(const std::vector<Eigen::Vector3d>& pts, const DoorwayOptions& o,
                          std::mt19937& rng, Plane& best) {
  if (pts.size() < 3) return false;
  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  const double cos_tilt = std::cos(o.max_tilt);
  std::size_t best_count = 0;
  for (int it = 0; it < o.ransac_iterations; ++it) {
    const Eigen::Vector3d& a = pts[pick(rng)];
    const Eigen::Vector3d& b = pts[pick(rng)];
    const Eigen::Vector3d& c = pts[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double norm = n.norm();
    if (norm < 1e-9) continue;
    n /= norm;
    if (n.z() < 0) n = -n;
    if (n.z() < cos_tilt) continue;
    const Plane pl{n, -n.dot(a)};
    std::size_t count = 0;
    for (const auto& p : pts)
      if (std::abs(pl.distance(p)) <= o.plane_distance) ++count;
    if (count > best_count) {
      best_count = count;
      best = pl;
    }
  }
  if (best_count < 3) return false;
  // Refit by least squares on the inliers (z = ax + by + c), keeping the tilt bound.
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (const auto& p : pts)
    if (std::abs(best.distance(p)) <= o.plane_distance) {
      const Eigen::Vector3d r(p.x(), p.y(), 1.0);
      ata += r * r.transpose();
      atb += r * p.z();
    }
  const Eigen::Vector3d abc = ata.ldlt().solve(atb);
  Eigen::Vector3d n(-abc.x(), -abc.y(), 1.0);
  const double norm = n.norm();
  if (std::isfinite(norm) && n.z() / norm >= cos_tilt) best = Plane{n / norm, -abc.z() / norm};
  return true;
}

struct Cells {
  std::vector<Eigen::Vector2d> in, out;  // centres of cells holding inliers / outliers
  double fill = 1.0;  // the share of the floor's cells that hold an inlier: its seen density
};

// The floor's fill: inlier cells over the cells of their morphological closing (radius
// `closing` cells), i.e. the floor region with the gaps between the scan lines filled. A floor
// seen at a grazing angle from afar leaves every other 2 cm cell empty (its rows of pixels are
// 3-4 cm apart on it): P(R) of the true rectangle is then about 0.4, not 1, and a fixed
// threshold or bonus on P(R) means something else at every distance.
double inlier_fill(const std::vector<std::array<std::int64_t, 2>>& in_cells, int closing) {
  if (in_cells.empty()) return 1.0;
  std::int64_t x0 = in_cells[0][0], x1 = x0, y0 = in_cells[0][1], y1 = y0;
  for (const auto& c : in_cells) {
    x0 = std::min(x0, c[0]); x1 = std::max(x1, c[0]);
    y0 = std::min(y0, c[1]); y1 = std::max(y1, c[1]);
  }
  const std::int64_t m = 2 * closing;  // the dilation's reach and the erosion's beyond it
  const std::int64_t w = x1 - x0 + 1 + 2 * m, h = y1 - y0 + 1 + 2 * m;
  if (w * h > 50'000'000) return 1.0;  // a floor kilometres wide: no density correction
  std::vector<unsigned char> grid(std::size_t(w * h), 0), dilated(grid.size(), 0);
  const auto at = [&](std::int64_t x, std::int64_t y) { return std::size_t(y * w + x); };
  for (const auto& c : in_cells) grid[at(c[0] - x0 + m, c[1] - y0 + m)] = 1;
  for (std::int64_t y = closing; y < h - closing; ++y)
    for (std::int64_t x = closing; x < w - closing; ++x) {
      if (!grid[at(x, y)]) continue;
      for (std::int64_t dy = -closing; dy <= closing; ++dy)
        for (std::int64_t dx = -closing; dx <= closing; ++dx) dilated[at(x + dx, y + dy)] = 1;
    }
  std::size_t closed = 0;
  for (std::int64_t y = closing; y < h - closing; ++y)
    for (std::int64_t x = closing; x < w - closing; ++x) {
      bool all = dilated[at(x, y)] != 0;
      for (std::int64_t dy = -closing; all && dy <= closing; ++dy)
        for (std::int64_t dx = -closing; all && dx <= closing; ++dx)
          all = dilated[at(x + dx, y + dy)] != 0;
      closed += std::size_t(all);
    }
  return closed == 0 ? 1.0 : std::min(1.0, double(in_cells.size()) / double(closed));
}

Cells occupancy(const std::vector<Eigen::Vector3d>& pts, const std::vector<char>& inlier,
                double cell, int closing) {
  std::unordered_map<std::uint64_t, unsigned char> flags;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::int64_t ix = std::int64_t(std::floor(pts[i].x() / cell));
    const std::int64_t iy = std::int64_t(std::floor(pts[i].y() / cell));
    flags[(std::uint64_t(std::uint32_t(ix)) << 32) | std::uint32_t(iy)] |= inlier[i] ? 1 : 2;
  }
  Cells c;
  std::vector<std::array<std::int64_t, 2>> in_cells;
  for (const auto& [key, f] : flags) {
    const std::int64_t ix = std::int32_t(std::uint32_t(key >> 32));
    const std::int64_t iy = std::int32_t(std::uint32_t(key & 0xffffffffu));
    const double x = (double(ix) + 0.5) * cell, y = (double(iy) + 0.5) * cell;
    if (f & 1) {
      c.in.emplace_back(x, y);
      in_cells.push_back({ix, iy});
    }
    if (f & 2) c.out.emplace_back(x, y);
  }
  // Hash order is not portable: sort so that sums, and so the search, are deterministic.
  const auto less = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  };
  std::sort(c.in.begin(), c.in.end(), less);
  std::sort(c.out.begin(), c.out.end(), less);
  c.fill = inlier_fill(in_cells, closing);
  return c;
}

struct Rect {
  double cx, cy, yaw, length, width;
  bool contains(const Eigen::Vector2d& p) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double dx = p.x() - cx, dy = p.y() - cy;
    return std::abs(c * dx + s * dy) <= 0.5 * length && std::abs(-s * dx + c * dy) <= 0.5 * width;
  }
};

// A·(P(R) − min_fill·fill) with P(R) = (N_in − N_out)/A, N and A in cells: the seed's P(R)
// alone is flat over every rectangle inside a uniformly seen floor and highest on the smallest
// one that avoids an impingement (the pedals); weighted by the area it grows R while R's cells
// are floor more often than min_fill of the floor's seen density, and stops where the floor
// does (seat, dashboard: empty or outlier cells). Returned divided by the area, as P(R) is.
double score(const Rect& r, const Cells& cells, const DoorwayOptions& o, double& p_of_r) {
  const double area = r.length * r.width / (o.cell * o.cell);
  if (area <= 0) return -1e300;
  int n_in = 0, n_out = 0;
  for (const auto& p : cells.in) n_in += r.contains(p);
  for (const auto& p : cells.out) n_out += r.contains(p);
  p_of_r = (n_in - n_out) / area;
  return (n_in - n_out - o.min_fill * cells.fill * area) * (o.cell * o.cell);
}

Rect to_rect(const std::vector<double>& v, const DoorwayOptions& o) {
  if (o.axis_known) {
    const double c = std::cos(o.axis[2]), s = std::sin(o.axis[2]);
    return {o.axis[0] + v[0] * c, o.axis[1] + v[0] * s, o.axis[2], v[1], o.vehicle_width};
  }
  return {v[0], v[1], v[2], v[3], v[4]};
}

// Cross-entropy search: uniform samples in the bounds first, then Gaussians fitted to the
// elite of each iteration; the best rectangle ever sampled wins.
Rect search(const Cells& cells, const DoorwayOptions& o, std::mt19937& rng, double& best_p) {
  std::vector<double> lo, hi;
  if (o.axis_known) {
    lo = {o.along_range[0], o.length_range[0]};
    hi = {o.along_range[1], o.length_range[1]};
  } else {
    // The centre lies among the inlier cells: narrow the box to their extent.
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& p : cells.in) {
      x0 = std::min(x0, p.x()); y0 = std::min(y0, p.y());
      x1 = std::max(x1, p.x()); y1 = std::max(y1, p.y());
    }
    const double bx0 = std::max(o.center_box[0], x0), by0 = std::max(o.center_box[1], y0);
    const double bx1 = std::min(o.center_box[2], x1), by1 = std::min(o.center_box[3], y1);
    lo = {bx0, by0, o.yaw_range[0], o.length_range[0], o.width_range[0]};
    hi = {std::max(bx0, bx1), std::max(by0, by1), o.yaw_range[1], o.length_range[1],
          o.width_range[1]};
  }
  const std::size_t dim = lo.size();
  const int elite = std::max(2, int(std::lround(o.samples * o.elite_fraction)));
  std::vector<double> mean(dim), sigma(dim);
  std::vector<std::pair<double, std::vector<double>>> pop(std::size_t(o.samples));
  std::vector<double> best(dim);
  double best_score = -1e300;
  best_p = 0.0;
  for (int it = 0; it < o.iterations; ++it) {
    for (auto& [s, v] : pop) {
      v.resize(dim);
      for (std::size_t k = 0; k < dim; ++k) {
        if (it == 0) {
          v[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
        } else {
          v[k] = std::normal_distribution<double>(mean[k], sigma[k])(rng);
          v[k] = std::clamp(v[k], lo[k], hi[k]);
        }
      }
      double p_of_r = 0.0;
      s = score(to_rect(v, o), cells, o, p_of_r);
      if (s > best_score) {
        best_score = s;
        best_p = p_of_r;
        best = v;
      }
    }
    std::partial_sort(pop.begin(), pop.begin() + elite, pop.end(),
                      [](const auto& a, const auto& b) { return a.first > b.first; });
    for (std::size_t k = 0; k < dim; ++k) {
      double m = 0, q = 0;
      for (int e = 0; e < elite; ++e) m += pop[std::size_t(e)].second[k];
      m /= elite;
      for (int e = 0; e < elite; ++e) q += std::pow(pop[std::size_t(e)].second[k] - m, 2);
      mean[k] = m;
      sigma[k] = std::max(std::sqrt(q / elite), 1e-3 * (hi[k] - lo[k]) + 1e-4);
    }
  }
  return to_rect(best, o);
}

}  // namespace

std::array<Eigen::Vector2d, 4> rectangle_corners(double cx, double cy, double yaw,
                                                 double length, double width) {
  const Eigen::Vector2d c(cx, cy), u(std::cos(yaw), std::sin(yaw)), v(-u.y(), u.x());
  const double l = 0.5 * length, w = 0.5 * width;
  return {c + l * u - w * v, c + l * u + w * v, c - l * u + w * v, c - l * u - w * v};
}

FloorRectangle find_doorway(const Cloud& cloud, const DoorwayOptions& o,
                            const Eigen::Vector2d& robot, Cloud* impinging) {
  FloorRectangle r;
  r.frame_id = cloud.frame_id;
  r.stamp = cloud.stamp;
  if (impinging) {
    impinging->points.clear();
    impinging->frame_id = cloud.frame_id;
    impinging->stamp = cloud.stamp;
  }
  // The slice bounds the floor's height (§III); its points scatter about it by the sensor's
  // noise, so a floor at 0.40 m keeps the half of its points above 0.40 m.
  const double z_min = o.slice_min - o.plane_distance, z_max = o.slice_max + o.plane_distance;
  std::vector<Eigen::Vector3d> slice;
  for (const auto& p : cloud.points)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && p.z >= z_min &&
        p.z <= z_max)
      slice.emplace_back(p.x, p.y, p.z);
  r.slice_points = slice.size();
  if (cloud.points.empty()) {
    r.why = "empty cloud";
    return r;
  }
  std::mt19937 rng(o.seed);
  Plane plane;
  if (slice.size() < o.min_inliers || !fit_horizontal_plane(slice, o, rng, plane)) {
    r.why = "no floor: " + std::to_string(slice.size()) + " points in the floor slice";
    return r;
  }
  std::vector<char> inlier(slice.size());
  for (std::size_t i = 0; i < slice.size(); ++i) {
    inlier[i] = std::abs(plane.distance(slice[i])) <= o.plane_distance;
    r.inliers += std::size_t(inlier[i]);
  }
  if (r.inliers < o.min_inliers) {
    r.why = "no floor: " + std::to_string(r.inliers) + " horizontal plane inliers";
    return r;
  }
  const Cells cells = occupancy(slice, inlier, o.cell, o.closing);
  r.fill = cells.fill;
  const Rect best = search(cells, o, rng, r.score);
  // A slice with no floor in view still has horizontal patches (the tops of the rear deck's
  // and seat's side faces' noise, a box): their best rectangle is mostly outliers and scores
  // low, where a seen floor scores 0.3-0.9.
  if (r.score < o.min_score) {
    r.why = "no floor: the best rectangle scores " + std::to_string(r.score) +
            ", below min_score " + std::to_string(o.min_score);
    return r;
  }
  r.found = true;
  r.cx = best.cx;
  r.cy = best.cy;
  r.yaw = best.yaw;
  r.length = best.length;
  r.width = best.width;
  r.plane = Eigen::Vector4d(plane.n.x(), plane.n.y(), plane.n.z(), plane.d);
  r.height = -(plane.n.x() * r.cx + plane.n.y() * r.cy + plane.d) / plane.n.z();
  r.corners = rectangle_corners(r.cx, r.cy, r.yaw, r.length, r.width);
  // The doorway: the side whose outward normal points most toward the robot.
  const Eigen::Vector2d centre(r.cx, r.cy);
  Eigen::Vector2d to_robot = robot - centre;
  if (to_robot.norm() < 1e-9) to_robot = Eigen::Vector2d(-1, 0);
  double best_facing = -1e300;
  Eigen::Vector2d normal;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = r.corners[std::size_t(i)], b = r.corners[std::size_t((i + 1) % 4)];
    const Eigen::Vector2d side = (b - a).normalized();
    const Eigen::Vector2d out(side.y(), -side.x());  // right of a counter-clockwise side
    const double facing = out.dot(to_robot.normalized());
    if (facing > best_facing) {
      best_facing = facing;
      r.edge = i;
      r.edge_a = a;
      r.edge_b = b;
      normal = out;
    }
  }
  const Eigen::Vector2d mid = 0.5 * (r.edge_a + r.edge_b) + o.standoff * normal;
  r.entry = PlanarPose{mid.x(), mid.y(), std::atan2(-normal.y(), -normal.x())};
  const Rect found{r.cx, r.cy, r.yaw, r.length, r.width};
  for (const auto& p : cloud.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const double h = plane.distance(Eigen::Vector3d(p.x, p.y, p.z));
    if (h < o.impingement_min || h > o.impingement_max) continue;
    if (!found.contains(Eigen::Vector2d(p.x, p.y))) continue;
    ++r.impingements;
    if (impinging) impinging->points.push_back(p);
  }
  return r;
}

}  // namespace plexus::approximators
