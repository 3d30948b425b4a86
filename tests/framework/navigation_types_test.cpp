// Tests of the navigation port types' helpers: the occupancy grid's cell <-> world mapping, and
// that each header stands alone with its port type name.
#include "plexus/types/imu.hpp"
#include "plexus/types/navigation.hpp"
#include "plexus/types/occupancy_grid.hpp"
#include "plexus/types/odometry.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace plexus {
namespace {

TEST(OccupancyGrid, MapsWorldPointsToCellsAndBack) {
  const OccupancyGrid g = OccupancyGrid::unknown(40, 20, 0.05, -1.0, 2.0);
  ASSERT_EQ(g.cells.size(), 800u);
  EXPECT_EQ(g.cells[0], -1);
  EXPECT_EQ(g.index(3, 2), 2u * 40u + 3u);
  const auto c = g.cell_at(-1.0 + 0.05 * 3 + 0.01, 2.0 + 0.05 * 2 + 0.049);
  ASSERT_TRUE(c);
  EXPECT_EQ(*c, (GridCell{3, 2}));
  EXPECT_NEAR(g.centre(3, 2).x(), -1.0 + 0.175, 1e-12);
  EXPECT_NEAR(g.centre(3, 2).y(), 2.0 + 0.125, 1e-12);
  // The corner belongs to cell (0, 0); the far edges are outside, as is a NaN.
  EXPECT_EQ(*g.cell_at(-1.0, 2.0), (GridCell{0, 0}));
  EXPECT_FALSE(g.cell_at(-1.0 + 40 * 0.05, 2.5));
  EXPECT_FALSE(g.cell_at(-1.0001, 2.5));
  EXPECT_FALSE(g.cell_at(std::numeric_limits<double>::quiet_NaN(), 2.5));
  EXPECT_TRUE(g.contains(39, 19));
  EXPECT_FALSE(g.contains(40, 0));
  EXPECT_FALSE(g.contains(0, -1));
}

TEST(NavigationTypes, HaveTheirPortNames) {
  EXPECT_EQ(std::string(PortTypeName<ImuSamples>::value), "ImuSamples");
  EXPECT_EQ(std::string(PortTypeName<Odometry>::value), "Odometry");
  EXPECT_EQ(std::string(PortTypeName<OccupancyGrid>::value), "OccupancyGrid");
  EXPECT_EQ(std::string(PortTypeName<Path>::value), "Path");
  EXPECT_EQ(std::string(PortTypeName<Goal>::value), "Goal");
  EXPECT_EQ(std::string(PortTypeName<Twist>::value), "Twist");
}

}  // namespace
}  // namespace plexus
