// obstacle_jsonl.hpp — obstacles as JSON Lines: one line per frame, each written whole or not
// at all, so a reader (or a crash) never sees half a frame.
//
//   plexus::sinks::JsonlFile file("out/lola/obstacles.jsonl");   // creates folders, truncates
//   file.append(plexus::sinks::obstacles_json_line(ctx.frame(), obstacles));
//   file.close();                                                 // fsync, then close
//
// A line looks like (one line in the file; numbers in shortest round-trip form):
//   {"frame": 3, "stamp": 0.1, "obstacles": [{"id": 7, "state": "real", "centroid": [1,0.2,0.1],
//    "parts": [{"shape": "point", "center": [1,0.2,0.1], "radius": 0.05},
//              {"shape": "line", "p1": [1,0,0], "p2": [1,0,0.3], "radius": 0.02}]}]}
// Parts list the point-SSVs first, then the line-SSVs (seed 000, IV: SSV approximation).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "plexus/types/obstacles.hpp"

namespace plexus::sinks {

// One JSON line built piece by piece (collision_jsonl builds its lines with it too). Numbers
// go in shortest round-trip form (floats as floats: 0.3f is 0.3); a NaN or infinite number
// throws plexus::Error naming the sink, the frame and `what` — JSON has no such number.
class JsonLineBuilder {
 public:
  JsonLineBuilder(std::string sink, std::int64_t frame)
      : sink_(std::move(sink)), frame_(frame) {}

  void raw(std::string_view text) { line_ += text; }
  void integer(std::int64_t v);
  void number(double v, const std::string& what);
  void number(float v, const std::string& what);
  void vector(const Eigen::Vector3d& v, const std::string& what);  // [x,y,z]
  void vector(const Eigen::Vector3f& v, const std::string& what);
  std::string take() { return std::move(line_); }

 private:
  void refuse(double v, const std::string& what) const;

  std::string sink_;
  std::int64_t frame_;
  std::string line_;
};

// The JSON line (ending in '\n') for one frame. Throws plexus::Error naming the frame, the
// obstacle and the field when a value is NaN or infinite: JSON has no representation for them.
std::string obstacles_json_line(std::int64_t frame, const Obstacles& obstacles);

// An output file that receives whole lines: each append() is one write(2) on a descriptor
// opened with O_APPEND, retried on EINTR and partial writes; when a write fails, the file is
// cut back to its last whole line before the plexus::Error is thrown.
class JsonlFile {
 public:
  // Creates the parent folders and opens `path` truncated; throws plexus::Error on failure.
  explicit JsonlFile(std::filesystem::path path);
  ~JsonlFile();  // closes without fsync when close() was not called
  JsonlFile(const JsonlFile&) = delete;
  JsonlFile& operator=(const JsonlFile&) = delete;

  void append(const std::string& line);
  // fsync(2), then close(2); throws plexus::Error when either fails. Idempotent.
  void close();

  const std::filesystem::path& path() const { return path_; }
  std::uint64_t bytes_written() const { return size_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

}  // namespace plexus::sinks
