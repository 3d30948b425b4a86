// plugins/planners/astar_grid/grid_files.cpp — readers of Moving AI .map/.scen files and of
// ROS map_server maps (grid_files.hpp).
//
//   MovingAiMap m = read_movingai_map(dir / "arena.map");
#include "grid_files.hpp"


#include <cmath>
#include <fstream>
#include <sstream>

#include "plexus/error.hpp"

namespace plexus::planners {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& file, int line, const std::string& why) {
  throw plexus::Error(file.string() + ":" + std::to_string(line) + ": " + why);
}

std::ifstream open(const fs::path& file, std::ios::openmode mode = std::ios::in) {
  std::ifstream in(file, mode);
  if (!in) throw plexus::Error(file.string() + ": cannot be opened");
  return in;
}

// A line without its trailing '\r' (CRLF files).
bool next_line(std::istream& in, std::string& line, int& number) {
  if (!std::getline(in, line)) return false;
  ++number;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

int header_value(std::istream& in, const fs::path& file, int& number, const std::string& key) {
  std::string line;
  if (!next_line(in, line, number)) fail(file, number + 1, "missing '" + key + " N'");
  std::istringstream s(line);
  std::string k;
  long v = 0;
  std::string rest;
  if (!(s >> k >> v) || k != key || (s >> rest) || v <= 0 || v > 100000)
    fail(file, number, "expected '" + key + " N' with N a positive size, got '" + line + "'");
  return static_cast<int>(v);
}

}  // namespace

TraversalGrid MovingAiMap::traversal() const {
  TraversalGrid t;
  t.width = width;
  t.height = height;
  t.cost.resize(passable.size());
  for (std::size_t i = 0; i < passable.size(); ++i)
    t.cost[i] = passable[i] ? cost::kFree : TraversalGrid::kBlocked;
  return t;
}

OccupancyGrid MovingAiMap::occupancy(double resolution) const {
  OccupancyGrid g = OccupancyGrid::unknown(width, height, resolution, 0.0, 0.0);
  for (std::size_t i = 0; i < passable.size(); ++i) g.cells[i] = passable[i] ? 0 : 100;
  return g;
}

MovingAiMap read_movingai_map(const fs::path& file) {
  std::ifstream in = open(file);
  int number = 0;
  std::string line;
  if (!next_line(in, line, number) || line != "type octile")
    fail(file, 1, "expected 'type octile', got '" + line + "'");
  MovingAiMap m;
  m.file = file.string();
  m.height = header_value(in, file, number, "height");
  m.width = header_value(in, file, number, "width");
  if (!next_line(in, line, number) || line != "map") fail(file, number, "expected 'map'");
  m.passable.reserve(static_cast<std::size_t>(m.width) * m.height);
  for (int y = 0; y < m.height; ++y) {
    if (!next_line(in, line, number))
      fail(file, number + 1, "missing row " + std::to_string(y) + " of " +
                                 std::to_string(m.height));
    if (static_cast<int>(line.size()) != m.width)
      fail(file, number, "row of " + std::to_string(line.size()) + " cells, the width is " +
                             std::to_string(m.width));
    for (int x = 0; x < m.width; ++x) {
      switch (line[x]) {
        case '.': case 'G': case 'S': m.passable.push_back(1); break;
        case '@': case 'O': case 'T': case 'W': m.passable.push_back(0); break;
        default:
          fail(file, number, "column " + std::to_string(x + 1) + ": unknown terrain '" +
                                 std::string(1, line[x]) + "'");
      }
    }
  }
  while (next_line(in, line, number))
    if (!line.empty()) fail(file, number, "text after the map's " + std::to_string(m.height) +
                                              " rows");
  return m;
}

std::vector<MovingAiQuery> read_movingai_scen(const fs::path& file) {
  std::ifstream in = open(file);
  int number = 0;
  std::string line;
  if (!next_line(in, line, number) || (line != "version 1" && line != "version 1.0"))
    fail(file, 1, "expected 'version 1', got '" + line + "'");
  std::vector<MovingAiQuery> queries;
  while (next_line(in, line, number)) {
    if (line.empty()) continue;
    std::istringstream s(line);
    MovingAiQuery q;
    std::string rest;
    if (!(s >> q.bucket >> q.map >> q.map_width >> q.map_height >> q.start_x >> q.start_y >>
          q.goal_x >> q.goal_y >> q.optimal) || (s >> rest))
      fail(file, number, "expected 'bucket map width height start_x start_y goal_x goal_y "
                         "optimal_length', got '" + line + "'");
    const auto inside = [&](int x, int y) {
      return x >= 0 && y >= 0 && x < q.map_width && y < q.map_height;
    };
    if (!inside(q.start_x, q.start_y) || !inside(q.goal_x, q.goal_y) || !(q.optimal >= 0.0))
      fail(file, number, "start or goal outside the " + std::to_string(q.map_width) + " x " +
                             std::to_string(q.map_height) + " map, or a negative length");
    q.line = number;
    queries.push_back(q);
  }
  return queries;
}

}  // namespace plexus::planners
