// dwa_scenes.hpp — costmaps with placed obstacles for dwa's tests and bench: lethal cells
// inflated as costmap_2d does (253 within the inscribed radius, then decaying to 1 at the
// inflation radius).
//
//   plexus::OccupancyGrid g = plexus::planners::free_grid(100, 100, 0.05, -1.0, -2.5);
//   plexus::planners::add_disc(g, {0.7, 0.0}, 0.15);   // a pillar, lethal cells
//   plexus::planners::inflate(g, 0.15, 0.55);           // then the costs around them
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "plexus/types/occupancy_grid.hpp"

namespace plexus::planners {

inline OccupancyGrid free_grid(int w, int h, double res, double ox, double oy) {
  OccupancyGrid g = OccupancyGrid::unknown(w, h, res, ox, oy);
  std::fill(g.cells.begin(), g.cells.end(), 0);
  g.cost.assign(g.cells.size(), cost::kFree);
  return g;
}

// Every cell whose centre lies in the axis-aligned box becomes lethal.
inline void add_box(OccupancyGrid& g, Eigen::Vector2d lo, Eigen::Vector2d hi) {
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const Eigen::Vector2d c = g.centre(x, y);
      if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) {
        g.cells[g.index(x, y)] = 100;
        g.cost[g.index(x, y)] = cost::kLethal;
      }
    }
}

inline void add_disc(OccupancyGrid& g, Eigen::Vector2d centre, double radius) {
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      if ((g.centre(x, y) - centre).norm() <= radius) {
        g.cells[g.index(x, y)] = 100;
        g.cost[g.index(x, y)] = cost::kLethal;
      }
}

// costmap_2d's inflation: 253 within `inscribed` of a lethal cell, then
// 252 exp(-3 (d - inscribed)) down to the inflation radius, 0 beyond.
inline void inflate(OccupancyGrid& g, double inscribed, double inflation) {
  std::vector<Eigen::Vector2d> lethal;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      if (g.cost[g.index(x, y)] == cost::kLethal) lethal.push_back(g.centre(x, y));
  const int reach = static_cast<int>(std::ceil(inflation / g.resolution));
  std::vector<double> nearest(g.cost.size(), inflation + 1.0);
  for (const Eigen::Vector2d& l : lethal) {
    const auto c = g.cell_at(l.x(), l.y());
    for (int y = std::max(0, c->y - reach); y <= std::min(g.height - 1, c->y + reach); ++y)
      for (int x = std::max(0, c->x - reach); x <= std::min(g.width - 1, c->x + reach); ++x)
        nearest[g.index(x, y)] = std::min(nearest[g.index(x, y)], (g.centre(x, y) - l).norm());
  }
  for (std::size_t i = 0; i < g.cost.size(); ++i) {
    if (g.cost[i] == cost::kLethal || nearest[i] > inflation) continue;
    g.cost[i] = nearest[i] <= inscribed
                    ? cost::kInscribed
                    : static_cast<std::uint8_t>(std::max(
                          1.0, std::floor(252.0 * std::exp(-3.0 * (nearest[i] - inscribed)))));
  }
}

}  // namespace plexus::planners
