// pose_file.cpp — parsing TUM-ordered trajectory files and lepp3 params.txt, with a line number
// on every error.
#include "pose_file.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <string_view>

#include <Eigen/SVD>

#include "plexus/error.hpp"
#include "plexus/text_file.hpp"

namespace plexus::sources {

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

// Calls `line(text, number)` for each line of `text`. A line longer than kMaxPoseLineBytes is
// an error: no pose line is anywhere near it, so the file is not a pose file.
template <class Line>
void for_each_line(const std::string& text, const std::string& file, Line&& line) {
  int number = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    ++number;
    const char* eol = static_cast<const char*>(std::memchr(text.data() + pos, '\n', text.size() - pos));
    const std::size_t end = eol ? static_cast<std::size_t>(eol - text.data()) : text.size();
    if (end - pos > kMaxPoseLineBytes)
      throw plexus::Error(file + ":" + std::to_string(number) + ": a line of " +
                          std::to_string(end - pos) + " bytes, longer than the " +
                          std::to_string(kMaxPoseLineBytes) + " a pose line may have");
    line(std::string_view(text.data() + pos, end - pos), number);
    pos = end + 1;
  }
}

// A translation column beyond kMaxTranslation metres: finite, but no camera is there (a 3e38
// translation turns every point it moves into NaN voxels downstream).
void check_translation(const std::string& where, const char* what, const double* t,
                       const std::vector<std::string_view>& tokens, std::size_t first) {
  if (std::abs(t[0]) <= kMaxTranslation && std::abs(t[1]) <= kMaxTranslation &&
      std::abs(t[2]) <= kMaxTranslation)
    return;
  throw plexus::Error(where + what + " (" + std::string(tokens[first]) + " " +
                      std::string(tokens[first + 1]) + " " + std::string(tokens[first + 2]) +
                      ") is beyond " + std::to_string(static_cast<long>(kMaxTranslation)) +
                      " m from the origin: a broken pose");
}

}  // namespace

std::vector<StampedPose> read_pose_file(const std::filesystem::path& file) {
  return parse_pose_file(plexus::read_input_file(file, kMaxPoseFileBytes), file.string());
}

std::vector<StampedPose> parse_pose_file(const std::string& text, const std::string& file) {
  std::vector<StampedPose> poses;
  std::size_t columns = 0;  // 7 or 8, fixed by the first pose line
  int first_line = 0;
  for_each_line(text, file, [&](std::string_view line, int line_number) {
    const auto tokens = split(line);
    if (tokens.empty() || tokens[0].front() == '#') return;
    const std::string where = file + ":" + std::to_string(line_number) + ": ";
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
    check_translation(where, "translation (tx ty tz)", p, tokens, columns - 7);
    // TUM order: qx qy qz qw; Eigen's constructor takes (w, x, y, z).
    Eigen::Quaterniond q(p[6], p[3], p[4], p[5]);
    const double norm = q.norm();
    if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance))  // a norm of inf (1e200 entries) too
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
  });
  return poses;
}

std::vector<Lepp3Row> read_lepp3_params(const std::filesystem::path& file) {
  return parse_lepp3_params(plexus::read_input_file(file, kMaxPoseFileBytes), file.string());
}

std::vector<Lepp3Row> parse_lepp3_params(const std::string& text, const std::string& file) {
  // Columns: t (0-2), R row by row (3-11), stance-foot odometry (12-14), phi_z_odo (15),
  // stance (16), frame_num (17), stamp (18).
  constexpr std::size_t kRotation = 3, kStanceOdometry = 12, kPhiZOdometry = 15, kFrameNum = 17;
  std::vector<Lepp3Row> rows;
  std::map<std::int64_t, int> line_of_frame;
  for_each_line(text, file, [&](std::string_view line, int line_number) {
    const auto tokens = split(line);
    if (tokens.empty() || tokens[0].front() == '#') return;
    const std::string where = file + ":" + std::to_string(line_number) + ": ";
    if (tokens.size() != kLepp3Columns)
      throw plexus::Error(where + "malformed lepp3 row: " + std::to_string(tokens.size()) +
                          " columns, expected " + std::to_string(kLepp3Columns) +
                          " (t[3] R[9] t_stance_odo[3] phi_z_odo stance frame_num stamp)");
    double v[kLepp3Columns];
    for (std::size_t i = 0; i < tokens.size(); ++i) {
      if (!parse_number(tokens[i], v[i]))
        throw plexus::Error(where + "malformed lepp3 row: column " + std::to_string(i + 1) + " '" +
                            std::string(tokens[i]) + "' is not a number");
      if (!std::isfinite(v[i]))
        throw plexus::Error(where + "lepp3 row holds a NaN or infinite value in column " +
                            std::to_string(i + 1));
    }
    check_translation(where, "camera translation t", v, tokens, 0);
    check_translation(where, "stance-foot odometry t_stance_odo", v + kStanceOdometry, tokens,
                      kStanceOdometry);
    const double frame = v[kFrameNum];
    if (frame < 0 || frame != std::floor(frame) || frame > 1e15)
      throw plexus::Error(where + "frame_num (column " + std::to_string(kFrameNum + 1) + ") '" +
                          std::string(tokens[kFrameNum]) + "' is not a non-negative integer");
    Lepp3Row row;
    row.frame_num = static_cast<std::int64_t>(frame);
    const auto [earlier, inserted] = line_of_frame.emplace(row.frame_num, line_number);
    if (!inserted)
      throw plexus::Error(where + "frame_num " + std::to_string(row.frame_num) +
                          " repeats line " + std::to_string(earlier->second));

    // R maps world axes into camera axes: world_from_camera = Rᵀ, made a rotation again.
    Eigen::Matrix3d camera_from_world;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) camera_from_world(r, c) = v[kRotation + 3 * r + c];
    const Eigen::Matrix3d raw = camera_from_world.transpose();
    // Written so that a NaN (entries near 1e300 overflow the SVD) is refused too.
    if (!(raw.determinant() > 0))
      throw plexus::Error(where + "rotation R has determinant " + std::to_string(raw.determinant()) +
                          ": a reflection or degenerate, not a rotation");
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(raw, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d rotation = svd.matrixU() * svd.matrixV().transpose();
    const double deviation = (rotation - raw).cwiseAbs().maxCoeff();
    if (!(deviation <= kLepp3RotationTolerance))
      throw plexus::Error(where + "rotation R is " + std::to_string(deviation) +
                          " (largest entry) from the nearest rotation, more than " +
                          std::to_string(kLepp3RotationTolerance));
    // lepp3's OdoCoordinateTransformer: world = Rz(phi_z_odo)ᵀ (Rᵀ p + t + t_stance_odo).
    const Eigen::Matrix3d odometry_yaw =
        Eigen::AngleAxisd(-v[kPhiZOdometry], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d stance_odometry(v[kStanceOdometry], v[kStanceOdometry + 1],
                                          v[kStanceOdometry + 2]);
    row.pose.world_from_camera.linear() = odometry_yaw * rotation;
    row.pose.world_from_camera.translation() =
        odometry_yaw * (Eigen::Vector3d(v[0], v[1], v[2]) + stance_odometry);
    row.pose.line = line_number;
    rows.push_back(row);
  });
  return rows;
}

}  // namespace plexus::sources
