// occupancy_mapper.cpp — the log-odds grid, its rays and costmap_2d's inflation
// (occupancy_mapper.hpp).
#include "occupancy_mapper.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "plexus/error.hpp"

namespace plexus::approximators {
namespace {

std::size_t cells_of(const MapperOptions& o) {
  return static_cast<std::size_t>(o.width) * static_cast<std::size_t>(o.height);
}

}  // namespace

void check_mapper_options(const MapperOptions& o) {
  auto fail = [](const std::string& what) { throw plexus::Error(what); };
  if (!(o.resolution > 0.0)) fail("resolution must be > 0");
  if (o.width < 1 || o.height < 1) fail("the grid needs at least one cell");
  if (cells_of(o) > (std::size_t{1} << 28)) fail("the grid would exceed 2^28 cells");
  if (!(std::abs(o.up.norm() - 1.0) < 1e-6)) fail("up must be a unit vector");
  if (!(o.max_height > o.floor_band)) fail("max_height must be above floor_band");
  if (!(o.l_hit > 0.0) || !(o.l_miss < 0.0)) fail("l_hit must be > 0 and l_miss < 0");
  if (!(o.l_min < 0.0 && o.l_max > 0.0)) fail("l_min must be < 0 < l_max");
  if (!(o.inflation_radius >= o.inscribed_radius))
    fail("inflation_radius must be at least inscribed_radius");
}

OccupancyMapper::OccupancyMapper(MapperOptions options) : options_(std::move(options)) {
  check_mapper_options(options_);
  // The plane's axes: world x (else y) with its `up` part taken out, and up × that.
  Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  if (std::abs(x.dot(options_.up)) > 0.9) x = Eigen::Vector3d::UnitY();
  axis_x_ = (x - x.dot(options_.up) * options_.up).normalized();
  axis_y_ = options_.up.cross(axis_x_);
  const std::size_t n = cells_of(options_);
  log_odds_.assign(n, 0.0f);
  seen_.assign(n, 0);
  frame_mark_.assign(n, 0);
  cell_kind_.assign(n, 0);
}

void OccupancyMapper::integrate(const std::vector<Eigen::Vector3f>& points,
                                const Eigen::Vector3d& camera) {
  const MapperOptions& o = options_;
  ++frame_;
  const double inv = 1.0 / o.resolution;
  auto cell_of = [&](const Eigen::Vector3d& p, int& cx, int& cy) {
    const double gx = std::floor((p.dot(axis_x_) - o.origin_x) * inv);
    const double gy = std::floor((p.dot(axis_y_) - o.origin_y) * inv);
    if (!(gx >= 0.0 && gy >= 0.0 && gx < o.width && gy < o.height)) return false;
    cx = static_cast<int>(gx);
    cy = static_cast<int>(gy);
    return true;
  };
  // Bin this frame's points: hit cells (in the band) and floor cells.
  ends_.clear();
  frame_hits_ = frame_floor_ = 0;
  const double range2 = o.max_range * o.max_range;
  for (const auto& pf : points) {
    if (!pf.allFinite()) continue;
    const Eigen::Vector3d p = pf.cast<double>();
    if ((p - camera).squaredNorm() > range2) continue;
    const double h = p.dot(o.up) - o.floor_height;
    std::uint8_t kind;
    if (std::abs(h) <= o.floor_band) kind = 1;
    else if (h > o.floor_band && h <= o.max_height) kind = 2;
    else continue;
    int cx, cy;
    if (!cell_of(p, cx, cy)) continue;
    const std::size_t c = static_cast<std::size_t>(cy) * o.width + cx;
    if (cell_kind_[c] == 0) ends_.push_back(static_cast<std::uint32_t>(c));
    cell_kind_[c] = std::max(cell_kind_[c], kind);
  }
  auto update = [&](std::size_t c, bool hit) {
    if (frame_mark_[c] == frame_) return;
    frame_mark_[c] = frame_;
    seen_[c] = 1;
    log_odds_[c] = static_cast<float>(std::clamp(
        static_cast<double>(log_odds_[c]) + (hit ? o.l_hit : o.l_miss), o.l_min, o.l_max));
  };
  // The end cells first, so that a hit is not overwritten by a ray passing through it.
  for (std::uint32_t c : ends_) {
    const bool hit = cell_kind_[c] == 2;
    update(c, hit);
    (hit ? frame_hits_ : frame_floor_)++;
  }
  // One ray per end cell, from the camera's cell, cell by cell (Bresenham), the end excluded.
  frame_rays_ = 0;
  const double cam_gx = std::floor((camera.dot(axis_x_) - o.origin_x) * inv);
  const double cam_gy = std::floor((camera.dot(axis_y_) - o.origin_y) * inv);
  if (std::abs(cam_gx) < 1e9 && std::abs(cam_gy) < 1e9) {
    const int x0 = static_cast<int>(cam_gx), y0 = static_cast<int>(cam_gy);
    for (std::uint32_t c : ends_) {
      const int x1 = static_cast<int>(c % o.width), y1 = static_cast<int>(c / o.width);
      int x = x0, y = y0;
      const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
      const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
      int err = dx + dy;
      while (!(x == x1 && y == y1)) {
        if (x >= 0 && y >= 0 && x < o.width && y < o.height) {
          update(static_cast<std::size_t>(y) * o.width + x, false);
          ++frame_rays_;
        }
        const int e2 = 2 * err;
        if (e2 >= dy) {
          err += dy;
          x += sx;
        }
        if (e2 <= dx) {
          err += dx;
          y += sy;
        }
      }
    }
  }
  for (std::uint32_t c : ends_) cell_kind_[c] = 0;
}

plexus::OccupancyGrid OccupancyMapper::grid() const {
  const MapperOptions& o = options_;
  plexus::OccupancyGrid g = plexus::OccupancyGrid::unknown(o.width, o.height, o.resolution,
                                                           o.origin_x, o.origin_y);
  for (std::size_t c = 0; c < g.cells.size(); ++c) {
    if (!seen_[c]) continue;
    const double p = 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(log_odds_[c])));
    g.cells[c] = static_cast<std::int8_t>(std::lround(100.0 * p));
  }
  inflate(g, o.occupied_probability, o.inscribed_radius, o.inflation_radius,
          o.cost_scaling_factor);
  return g;
}

void OccupancyMapper::seed_from(const plexus::OccupancyGrid& map) {
  const MapperOptions& o = options_;
  if (std::abs(map.resolution - o.resolution) > 1e-9)
    throw plexus::Error("the map's resolution " + std::to_string(map.resolution) +
                        " m differs from the grid's " + std::to_string(o.resolution) + " m");
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      const auto c = map.cell_at(o.origin_x + (x + 0.5) * o.resolution,
                                 o.origin_y + (y + 0.5) * o.resolution);
      if (!c) continue;
      const int v = map.cells[map.index(c->x, c->y)];
      if (v < 0) continue;
      const double p = std::clamp(v / 100.0, 1e-6, 1.0 - 1e-6);
      const std::size_t i = static_cast<std::size_t>(y) * o.width + x;
      log_odds_[i] = static_cast<float>(std::clamp(std::log(p / (1.0 - p)), o.l_min, o.l_max));
      seen_[i] = 1;
    }
}

std::uint8_t inflation_cost(double d, double inscribed_radius, double inflation_radius,
                            double cost_scaling_factor) {
  if (d <= 0.0) return plexus::cost::kLethal;
  if (d <= inscribed_radius) return plexus::cost::kInscribed;
  if (d > inflation_radius) return plexus::cost::kFree;
  return static_cast<std::uint8_t>(
      (plexus::cost::kInscribed - 1) *
      std::exp(-cost_scaling_factor * (d - inscribed_radius)));
}

void inflate(plexus::OccupancyGrid& grid, double occupied_probability, double inscribed_radius,
             double inflation_radius, double cost_scaling_factor) {
  const int w = grid.width, h = grid.height;
  grid.cost.assign(grid.cells.size(), plexus::cost::kFree);
  for (std::size_t c = 0; c < grid.cells.size(); ++c)
    if (grid.cells[c] < 0) grid.cost[c] = plexus::cost::kUnknown;
  const int occupied = static_cast<int>(std::lround(100.0 * occupied_probability));
  // The kernel: the cost of every cell offset within the inflation radius, once.
  const int reach = static_cast<int>(std::floor(inflation_radius / grid.resolution + 1e-9));
  struct Offset {
    int dx, dy;
    std::uint8_t cost;
  };
  std::vector<Offset> kernel;
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx) {
      const double d = std::hypot(dx, dy) * grid.resolution;
      const std::uint8_t cost =
          inflation_cost(d, inscribed_radius, inflation_radius, cost_scaling_factor);
      if (cost > 0 && d <= inflation_radius + 1e-9) kernel.push_back({dx, dy, cost});
    }
  std::vector<std::uint8_t> inflated(grid.cells.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (grid.cells[grid.index(x, y)] < occupied) continue;
      for (const Offset& k : kernel) {
        const int nx = x + k.dx, ny = y + k.dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        std::uint8_t& v = inflated[grid.index(nx, ny)];
        v = std::max(v, k.cost);
      }
    }
  // As costmap_2d's InflationLayer (inflate_unknown false): a known cell takes the inflated
  // cost; an unknown one only when it is inscribed or lethal, else it stays unknown.
  for (std::size_t c = 0; c < grid.cost.size(); ++c) {
    if (grid.cost[c] != plexus::cost::kUnknown)
      grid.cost[c] = inflated[c];
    else if (inflated[c] >= plexus::cost::kInscribed)
      grid.cost[c] = inflated[c];
  }
}

}  // namespace plexus::approximators
