// pose_file.cpp — parsing TUM-ordered trajectory files, with a line number on every error.
#include "pose_file.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <string>
#include <string_view>

#include "plexus/error.hpp"

namespace pcd_sequence {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

bool parse_number(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}

}  // namespace

std::vector<StampedPose> read_pose_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) throw plexus::Error(file.string() + ": no such file");
    throw plexus::Error(file.string() + ": cannot open");
  }
  std::vector<StampedPose> poses;
  std::size_t columns = 0;  // 7 or 8, fixed by the first pose line
  int first_line = 0;
  std::string text;
  int line_number = 0;
  while (std::getline(in, text)) {
    ++line_number;
    const auto tokens = split(text);
    if (tokens.empty() || tokens[0].front() == '#') continue;
    const std::string where = file.string() + ":" + std::to_string(line_number) + ": ";
    if (tokens.size() != 7 && tokens.size() != 8)
      throw plexus::Error(where + "malformed pose line: " + std::to_string(tokens.size()) +
                          " columns, expected 'stamp tx ty tz qx qy qz qw' or 'tx ty tz qx qy qz qw'");
    if (columns == 0) {
      columns = tokens.size();
      first_line = line_number;
    } else if (tokens.size() != columns) {
      throw plexus::Error(where + "malformed pose line: " + std::to_string(tokens.size()) +
                          " columns, but line " + std::to_string(first_line) + " has " +
                          std::to_string(columns));
    }
    double v[8];
    for (std::size_t i = 0; i < tokens.size(); ++i) {
      if (!parse_number(tokens[i], v[i]))
        throw plexus::Error(where + "malformed pose line: column " + std::to_string(i + 1) + " '" +
                            std::string(tokens[i]) + "' is not a number");
      if (!std::isfinite(v[i]))
        throw plexus::Error(where + "pose line holds a NaN or infinite value in column " +
                            std::to_string(i + 1));
    }
    const double* p = columns == 8 ? v + 1 : v;
    // TUM order: qx qy qz qw; Eigen's constructor takes (w, x, y, z).
    Eigen::Quaterniond q(p[6], p[3], p[4], p[5]);
    const double norm = q.norm();
    if (std::abs(norm - 1.0) > kQuaternionNormTolerance)
      throw plexus::Error(where + "quaternion (qx qy qz qw) = (" + std::string(tokens[columns - 4]) +
                          " " + std::string(tokens[columns - 3]) + " " +
                          std::string(tokens[columns - 2]) + " " + std::string(tokens[columns - 1]) +
                          ") has norm " + std::to_string(norm) + ", not 1 within " +
                          std::to_string(kQuaternionNormTolerance));
    q.normalize();
    StampedPose pose;
    if (columns == 8) pose.stamp = v[0];
    pose.world_from_camera = Eigen::Translation3d(p[0], p[1], p[2]) * q;
    pose.line = line_number;
    poses.push_back(pose);
  }
  if (in.bad()) throw plexus::Error(file.string() + ": read failed");
  return poses;
}

}  // namespace pcd_sequence
