// plexus/ros_map.hpp: map_server's map.yaml + PGM, read and written.
#include "plexus/ros_map.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "plexus/atomic_file.hpp"
#include "plexus/error.hpp"

namespace plexus {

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

}  // namespace

OccupancyGrid read_ros_map(const fs::path& yaml_file) {
  YAML::Node y;
  try {
    y = YAML::LoadFile(yaml_file.string());
  } catch (const YAML::Exception& e) {
    fail(yaml_file, e.mark.line + 1, e.msg);
  }
  const auto need = [&](const char* key) {
    if (!y[key]) fail(yaml_file, 1, std::string("missing '") + key + "'");
    return y[key];
  };
  const auto at = [&](const char* key) { return y[key].Mark().line + 1; };
  std::string image;
  double resolution = 0, occupied = 0, free = 0;
  bool negate = false;
  std::vector<double> origin;
  std::string mode = "trinary";
  try {
    image = need("image").as<std::string>();
    resolution = need("resolution").as<double>();
    origin = need("origin").as<std::vector<double>>();
    negate = need("negate").as<int>() != 0;
    occupied = need("occupied_thresh").as<double>();
    free = need("free_thresh").as<double>();
    if (y["mode"]) mode = y["mode"].as<std::string>();
  } catch (const YAML::Exception& e) {
    fail(yaml_file, e.mark.line + 1, e.msg);
  }
  if (!(resolution > 0)) fail(yaml_file, at("resolution"), "resolution must be positive");
  if (origin.size() != 3) fail(yaml_file, at("origin"), "origin must be [x, y, yaw]");
  if (origin[2] != 0.0)
    fail(yaml_file, at("origin"), "a rotated map (yaw " + std::to_string(origin[2]) +
                                      ") is not supported: OccupancyGrid is axis-aligned");
  if (mode != "trinary" && mode != "scale" && mode != "raw")
    fail(yaml_file, at("mode"), "mode '" + mode + "' is not trinary, scale or raw");
  fs::path pgm = image;
  if (pgm.is_relative()) pgm = yaml_file.parent_path() / pgm;
  if (!fs::exists(pgm)) fail(yaml_file, at("image"), "image " + pgm.string() + " is missing");

  std::ifstream in = open(pgm, std::ios::binary);
  std::string magic;
  in >> magic;
  if (magic != "P5") throw plexus::Error(pgm.string() + ": not a binary PGM (P5)");
  int header[3] = {0, 0, 0};
  for (int& v : header) {
    in >> std::ws;
    while (in.peek() == '#') {
      std::string comment;
      std::getline(in, comment);
      in >> std::ws;
    }
    in >> v;
  }
  const int width = header[0], height = header[1], maxval = header[2];
  if (!in || width <= 0 || height <= 0 || maxval != 255)
    throw plexus::Error(pgm.string() + ": bad PGM header (only 8-bit images are read)");
  in.get();
  std::vector<unsigned char> pixels(static_cast<std::size_t>(width) * height);
  in.read(reinterpret_cast<char*>(pixels.data()), static_cast<std::streamsize>(pixels.size()));
  if (in.gcount() != static_cast<std::streamsize>(pixels.size()))
    throw plexus::Error(pgm.string() + ": the image is shorter than " + std::to_string(width) +
                        " x " + std::to_string(height));

  OccupancyGrid g = OccupancyGrid::unknown(width, height, resolution, origin[0], origin[1]);
  for (int row = 0; row < height; ++row) {
    for (int x = 0; x < width; ++x) {
      const int v = pixels[static_cast<std::size_t>(row) * width + x];
      std::int8_t& cell = g.cells[g.index(x, height - 1 - row)];
      if (mode == "raw") {
        cell = v > 100 ? std::int8_t{-1} : static_cast<std::int8_t>(v);
        continue;
      }
      const double p = negate ? v / 255.0 : (255.0 - v) / 255.0;  // occupancy probability
      if (p > occupied)
        cell = 100;
      else if (p < free)
        cell = 0;
      else if (mode == "scale")
        cell = static_cast<std::int8_t>(std::lround(99.0 * (p - free) / (occupied - free)));
      else
        cell = -1;
    }
  }
  return g;
}

void write_ros_map(const OccupancyGrid& grid, const fs::path& yaml_file, int occupied_percent,
                   int free_percent) {
  if (grid.width <= 0 || grid.height <= 0 ||
      grid.cells.size() != static_cast<std::size_t>(grid.width) * grid.height)
    throw plexus::Error("write_ros_map: the grid's cells do not match its size");
  fs::path pgm = yaml_file;
  pgm.replace_extension(".pgm");
  std::string image = "P5\n# plexus occupancy grid\n" + std::to_string(grid.width) + " " +
                      std::to_string(grid.height) + "\n255\n";
  const std::size_t header = image.size();
  image.resize(header + grid.cells.size());
  for (int row = 0; row < grid.height; ++row)
    for (int x = 0; x < grid.width; ++x) {
      const int v = grid.cells[grid.index(x, grid.height - 1 - row)];
      unsigned char pixel = 205;
      if (v >= occupied_percent) pixel = 0;
      else if (v >= 0 && v <= free_percent) pixel = 254;
      image[header + static_cast<std::size_t>(row) * grid.width + x] = static_cast<char>(pixel);
    }
  std::ostringstream y;
  y.precision(17);
  y << "image: " << pgm.filename().string() << "\nmode: trinary\nresolution: " << grid.resolution
    << "\norigin: [" << grid.origin_x << ", " << grid.origin_y << ", 0]\nnegate: 0\n"
    << "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const std::string yaml = y.str();
  write_file_atomically(pgm, image.data(), image.size(), "write_ros_map");
  write_file_atomically(yaml_file, yaml.data(), yaml.size(), "write_ros_map");
}

}  // namespace plexus
