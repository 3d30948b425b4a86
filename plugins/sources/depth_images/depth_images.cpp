// depth_images.cpp — the depth_images source stage, its file readers and the plugin's manifest.
#include "depth_images.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <sstream>
#include <system_error>

#include <opencv2/imgcodecs.hpp>

#include <plexus/error.hpp>
#include <plexus/file_glob.hpp>
#include <plexus/plugin_export.hpp>
#include <plexus/text_file.hpp>
#include <plexus/types/cloud.hpp>  // kWorldFrame
#include <plexus/types/pose.hpp>

namespace plexus::sources {

namespace fs = std::filesystem;

namespace {
constexpr const char* kCameraFrame = "camera";
// Stamps when neither a pose file nor the TUM lists give time: a 30 Hz camera.
constexpr double kDefaultFrameRateHz = 30.0;
constexpr double kQuaternionNormTolerance = 1e-3;
// The TUM RGB-D benchmark's default intrinsics and depth scale (its "ROS default" camera).
constexpr plexus::PinholeIntrinsics kTumIntrinsics{525.0, 525.0, 319.5, 239.5};
constexpr double kTumDepthScale = 5000.0;
constexpr double kFilesDepthScale = 1000.0;
// Bounds past which a list or pose file is broken: 1000 km from the origin; 256 MiB (a TUM
// list of a long sequence is a few MB).
constexpr double kMaxTranslation = 1e6;
constexpr std::size_t kMaxListFileBytes = std::size_t{256} << 20;

// The lines of a text file a pipeline names, read with plexus::read_input_file: a FIFO or a
// device (/dev/zero) is an error, not a hang.
std::istringstream text_lines(const fs::path& file) {
  return std::istringstream(plexus::read_input_file(file, kMaxListFileBytes));
}

// Splits a line into whitespace-separated tokens; empty for blank and '#' lines.
std::vector<std::string> tokens_of(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string t; in >> t;) out.push_back(t);
  if (!out.empty() && out.front()[0] == '#') out.clear();
  return out;
}

double number_at(const std::string& token, const fs::path& file, std::size_t line_no) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(token, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != token.size() || !std::isfinite(v))
    throw plexus::Error(file.string() + ":" + std::to_string(line_no) + ": '" + token +
                        "' is not a finite number");
  return v;
}

Eigen::Isometry3d pose_from(const std::vector<double>& v, std::size_t first, const fs::path& file,
                            std::size_t line_no) {
  Eigen::Quaterniond q(v[first + 6], v[first + 3], v[first + 4], v[first + 5]);  // w x y z
  if (std::abs(q.norm() - 1.0) > kQuaternionNormTolerance)
    throw plexus::Error(file.string() + ":" + std::to_string(line_no) + ": quaternion norm " +
                        std::to_string(q.norm()) + " is not 1 (columns qx qy qz qw)");
  q.normalize();
  // A finite translation no camera has (3e38 turned the clouds into NaN voxels downstream).
  for (std::size_t i = first; i < first + 3; ++i) {
    if (std::abs(v[i]) <= kMaxTranslation) continue;
    std::ostringstream value;
    value << v[i];
    throw plexus::Error(file.string() + ":" + std::to_string(line_no) + ": translation " +
                        value.str() +
                        " (columns tx ty tz) is beyond 1000000 m from the origin: a broken pose");
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = Eigen::Vector3d(v[first], v[first + 1], v[first + 2]);
  return pose;
}

struct StampedFile {
  double stamp;
  fs::path file;
};

// A TUM `stamp file` list (rgb.txt, depth.txt); file names are relative to the folder.
std::vector<StampedFile> read_file_list(const fs::path& list) {
  std::istringstream in = text_lines(list);
  std::vector<StampedFile> out;
  std::size_t line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const auto t = tokens_of(line);
    if (t.empty()) continue;
    if (t.size() != 2)
      throw plexus::Error(list.string() + ":" + std::to_string(line_no) +
                          ": expected 'stamp file', got " + std::to_string(t.size()) + " columns");
    const fs::path file = list.parent_path() / t[1];
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      throw plexus::Error(list.string() + ":" + std::to_string(line_no) + ": " + file.string() +
                          " does not exist");
    out.push_back({number_at(t[0], list, line_no), file});
  }
  return out;
}

// Index of the entry nearest to `stamp` among entries sorted by stamp, or -1 beyond max_dt.
template <class T, class StampOf>
long nearest(const std::vector<T>& sorted, double stamp, double max_dt, StampOf stamp_of) {
  auto it = std::lower_bound(sorted.begin(), sorted.end(), stamp,
                             [&](const T& e, double s) { return stamp_of(e) < s; });
  long best = -1;
  double best_dt = max_dt;
  for (auto c : {it, it == sorted.begin() ? it : it - 1}) {
    if (c == sorted.end()) continue;
    const double dt = std::abs(stamp_of(*c) - stamp);
    if (dt <= best_dt) {
      best_dt = dt;
      best = static_cast<long>(c - sorted.begin());
    }
  }
  return best;
}
}  // namespace

namespace {

// 8192 x 8192: no depth or colour camera comes near it, and decoding a 16-bit image that size
// already takes 128 MiB. A header claiming more is refused before OpenCV allocates for it.
constexpr std::uint64_t kMaxImagePixels = std::uint64_t{1} << 26;
constexpr std::size_t kMaxImageFileBytes = std::size_t{256} << 20;

std::uint32_t big_endian_32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

// The width and height a PNG (IHDR) or binary/ASCII PGM or PPM header claims; nullopt for other
// formats (OpenCV's own checks, and its exception, cover those).
std::optional<std::pair<std::uint64_t, std::uint64_t>> claimed_size(const std::string& bytes) {
  const auto* u = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() >= 24 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 &&
      bytes.compare(12, 4, "IHDR") == 0)
    return std::make_pair(std::uint64_t{big_endian_32(u + 16)}, std::uint64_t{big_endian_32(u + 20)});
  if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6') {
    std::istringstream header(bytes.substr(2, 64));
    std::uint64_t width = 0, height = 0;
    if (header >> width >> height) return std::make_pair(width, height);
  }
  return std::nullopt;
}

// Reads an image file whole (a regular file of at most kMaxImageFileBytes: a FIFO or /dev/zero
// is an error, not a hang) and decodes it from memory. Whatever OpenCV refuses comes back
// naming the file (its assertion text alone named none).
cv::Mat decode_image_file(const fs::path& file, int flags, const std::string& what) {
  std::string bytes;
  try {
    bytes = plexus::read_input_file(file, kMaxImageFileBytes);
  } catch (const plexus::Error& e) {
    throw plexus::Error(what + ": " + e.what());
  }
  if (bytes.empty()) throw plexus::Error(what + " " + file.string() + " is empty");
  if (const auto size = claimed_size(bytes);
      size && size->second != 0 && size->first > kMaxImagePixels / size->second)
    throw plexus::Error(what + " " + file.string() + ": its header claims " +
                        std::to_string(size->first) + " x " + std::to_string(size->second) +
                        " pixels, more than the " + std::to_string(kMaxImagePixels) +
                        " a camera image may have");
  try {
    return cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, bytes.data()), flags);
  } catch (const cv::Exception& e) {
    throw plexus::Error(what + " " + file.string() + ": OpenCV cannot decode it (" + e.err + ")");
  }
}

}  // namespace

cv::Mat read_depth_file(const fs::path& file) {
  cv::Mat depth = decode_image_file(file, cv::IMREAD_UNCHANGED, "depth image");
  if (depth.empty())
    throw plexus::Error("cannot read depth image " + file.string() +
                        " (not a PNG, PGM or TIFF OpenCV can decode)");
  if (depth.channels() != 1)
    throw plexus::Error("depth image " + file.string() + " has " +
                        std::to_string(depth.channels()) +
                        " channels; a depth image has one (16-bit units, or 32-bit float metres)");
  if (depth.depth() != CV_16U && depth.depth() != CV_32F)
    throw plexus::Error("depth image " + file.string() + " is " +
                        (depth.depth() == CV_8U || depth.depth() == CV_8S
                             ? std::string("8-bit")
                             : "of OpenCV depth " + std::to_string(depth.depth())) +
                        "; depth images must be 16-bit (units of 1/depth_scale m) or 32-bit float "
                        "(metres) — an 8-bit file is a visualisation, not a depth map");
  return depth;
}

cv::Mat read_color_file(const fs::path& file) {
  cv::Mat image = decode_image_file(file, cv::IMREAD_COLOR, "colour image");
  if (image.empty()) throw plexus::Error("cannot read colour image " + file.string());
  return image;
}

std::vector<DepthFramePose> read_poses(const fs::path& file) {
  std::istringstream in = text_lines(file);
  std::vector<DepthFramePose> poses;
  std::size_t line_no = 0, columns = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const auto t = tokens_of(line);
    if (t.empty()) continue;
    if ((t.size() != 7 && t.size() != 8) || (columns != 0 && t.size() != columns))
      throw plexus::Error(file.string() + ":" + std::to_string(line_no) + ": " +
                          std::to_string(t.size()) +
                          " columns; expected 'stamp tx ty tz qx qy qz qw' or 'tx ty tz qx qy qz "
                          "qw' on every line");
    columns = t.size();
    std::vector<double> v;
    for (const auto& token : t) v.push_back(number_at(token, file, line_no));
    DepthFramePose p;
    const std::size_t first = columns == 8 ? 1 : 0;
    if (columns == 8) p.stamp = v[0];
    p.world_from_camera = pose_from(v, first, file, line_no);
    poses.push_back(p);
  }
  if (poses.empty()) throw plexus::Error("pose file " + file.string() + " holds no pose");
  return poses;
}

TumAssociation associate_tum(const fs::path& folder, double max_dt) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw plexus::Error("TUM dataset folder " + folder.string() + " does not exist");
  const std::vector<StampedFile> depth = read_file_list(folder / "depth.txt");
  std::vector<StampedFile> rgb;
  const bool has_rgb = fs::exists(folder / "rgb.txt", ec);
  if (has_rgb) rgb = read_file_list(folder / "rgb.txt");
  std::vector<DepthFramePose> truth;
  const bool has_truth = fs::exists(folder / "groundtruth.txt", ec);
  if (has_truth) {
    truth = read_poses(folder / "groundtruth.txt");
    if (!truth.front().stamp)
      throw plexus::Error((folder / "groundtruth.txt").string() +
                          " has no stamps; TUM lines are 'stamp tx ty tz qx qy qz qw'");
  }
  if (depth.empty()) throw plexus::Error((folder / "depth.txt").string() + " lists no image");
  auto by_stamp = [](const StampedFile& a, const StampedFile& b) { return a.stamp < b.stamp; };
  std::stable_sort(rgb.begin(), rgb.end(), by_stamp);
  std::stable_sort(
      truth.begin(), truth.end(),
      [](const DepthFramePose& a, const DepthFramePose& b) { return *a.stamp < *b.stamp; });

  TumAssociation out;
  for (const StampedFile& d : depth) {
    TumFrame frame;
    frame.stamp = d.stamp;
    frame.depth = d.file;
    if (has_rgb) {
      const long i = nearest(rgb, d.stamp, max_dt, [](const StampedFile& e) { return e.stamp; });
      if (i < 0) {
        ++out.skipped;
        continue;
      }
      frame.color = rgb[static_cast<std::size_t>(i)].file;
    }
    if (has_truth) {
      const long i =
          nearest(truth, d.stamp, max_dt, [](const DepthFramePose& e) { return *e.stamp; });
      if (i < 0) {
        ++out.skipped;
        continue;
      }
      frame.pose = truth[static_cast<std::size_t>(i)].world_from_camera;
    }
    out.frames.push_back(frame);
  }
  if (out.frames.empty())
    throw plexus::Error(
        "no depth frame of " + (folder / "depth.txt").string() +
        " has an rgb and groundtruth entry within max_dt = " + std::to_string(max_dt) + " s");
  return out;
}

namespace {

// Which parameters belong to which layout: contradictions here need no file to be seen.
void check_layout(const plexus::Params& params) {
  if (params.string("layout") == "tum") {
    for (const char* name : {"depth", "color", "poses"})
      if (params.has(name))
        throw plexus::ParamError(
            name, std::string("layout: tum reads the dataset folder `path`; `") + name +
                      "` belongs to layout: files");
    if (!params.has("path"))
      throw plexus::ParamError("path", "layout: tum needs `path`, the dataset folder");
    return;
  }
  if (params.has("path"))
    throw plexus::ParamError(
        "path", "`path` is the dataset folder of layout: tum; layout: files takes `depth`");
  if (!params.has("depth"))
    throw plexus::ParamError("depth", "layout: files needs `depth`, a glob of depth images");
  for (const char* name : {"fx", "fy", "cx", "cy"})
    if (!params.has(name))
      throw plexus::ParamError(
          name, std::string("layout: files needs the intrinsics fx, fy, cx, cy; `") + name +
                    "` is missing");
}

}  // namespace

plexus::StageContract DepthImages::contract() {
  using plexus::ParamSpec;
  return plexus::ContractBuilder("depth_images", plexus::StageKind::source)
      .doc(
          "Replays depth images (16-bit PNG, PGM or TIFF), with optional colour images and "
          "world-from-camera poses, from file globs (layout: files) or a TUM RGB-D dataset "
          "folder (layout: tum, depth frames associated with the nearest rgb and groundtruth "
          "entries).")
      .output<plexus::DepthImage>(
          "depth", "the depth image, its intrinsics and depth_scale; frame \"camera\"")
          .has(plexus::property::frame, kCameraFrame)
      .output<plexus::ColorImage>("color",
                                  "BGR image of the same frame; only with `color` or a TUM rgb.txt")
          .has(plexus::property::frame, kCameraFrame)
          .only_when_set("color").only_when("layout", "tum")
      .output<plexus::Pose>("pose", "world from camera; only with `poses` or a TUM groundtruth.txt")
          .has(plexus::property::frame, plexus::kWorldFrame)
          .has(plexus::property::sensor_frame, kCameraFrame)
          .only_when_set("poses").only_when("layout", "tum")
      .param(ParamSpec::choice("layout", "files", {"files", "tum"})
                 .doc("files: globs `depth` (and `color`), optional `poses`; tum: the dataset "
                      "folder `path`"))
      .param(ParamSpec::input_path("depth").glob().doc("layout files: depth images, a glob on the file "
                                                "name part (e.g. depth/*.png), name order"))
      .param(ParamSpec::input_path("color").glob().doc(
          "layout files: colour images, a glob; as many as depth images, paired in name order"))
      .param(ParamSpec::input_path("poses").doc(
          "layout files: one pose per depth image, in order: 'stamp tx ty tz qx qy qz qw' (TUM) "
          "or the 7 columns without stamp; world from camera"))
      .param(ParamSpec::input_path("path").folder().doc(
          "layout tum: the folder holding depth.txt, rgb.txt and groundtruth.txt"))
      .param(ParamSpec::real("fx").unit("px").at_least(1e-6).doc(
          "focal length; required with layout files (tum default 525)"))
      .param(ParamSpec::real("fy").unit("px").at_least(1e-6).doc(
          "focal length; required with layout files (tum default 525)"))
      .param(ParamSpec::real("cx").unit("px").doc(
          "principal point; required with layout files (tum default 319.5)"))
      .param(ParamSpec::real("cy").unit("px").doc(
          "principal point; required with layout files (tum default 239.5)"))
      .param(ParamSpec::real("depth_scale")
                 .at_least(1e-6)
                 .doc("depth units per metre of 16-bit images; default 1000 (files), 5000 (tum)"))
      .param(
          ParamSpec::real("max_dt", 0.02)
              .unit("s")
              .at_least(0.0)
              .doc(
                  "layout tum: largest stamp difference of an associated rgb or groundtruth entry"))
      .param(ParamSpec::boolean("loop", false).doc("start again after the last frame"))
      .check(plexus::check_by_throwing(&check_layout))
      .build();
}

// The contract's check (check_layout) has run: each layout has what it needs.
void DepthImages::configure(const plexus::Params& params) {
  const bool tum = params.string("layout") == "tum";
  tum_ = tum;
  frames_.clear();
  skipped_ = 0;
  if (tum) {
    TumAssociation a;
    try {
      a = associate_tum(params.path("path"), params.real("max_dt"));
    } catch (const plexus::Error& e) {
      throw plexus::ParamError("path", e.what());
    }
    skipped_ = a.skipped;
    for (const TumFrame& f : a.frames) frames_.push_back({f.stamp, f.depth, f.color, f.pose});
  } else {
    const auto depth = plexus::list_files(params.path("depth"), "depth");
    std::vector<fs::path> color;
    if (params.has("color")) {
      color = plexus::list_files(params.path("color"), "color");
      if (color.size() != depth.size())
        throw plexus::ParamError("color", "matches " + std::to_string(color.size()) +
                                              " colour images but `depth` matches " +
                                              std::to_string(depth.size()) +
                                              " (one per depth image)");
    }
    std::vector<DepthFramePose> poses;
    if (params.has("poses")) {
      try {
        poses = read_poses(params.path("poses"));
      } catch (const plexus::Error& e) {
        throw plexus::ParamError("poses", e.what());
      }
      if (poses.size() < depth.size())
        throw plexus::ParamError(
            "poses", params.path("poses").string() + " has " + std::to_string(poses.size()) +
                         " poses but `depth` matches " + std::to_string(depth.size()) +
                         " images (one per image, in order)");
    }
    for (std::size_t i = 0; i < depth.size(); ++i) {
      Frame f;
      f.depth = depth[i];
      f.stamp = static_cast<double>(i) / kDefaultFrameRateHz;
      if (!color.empty()) f.color = color[i];
      if (!poses.empty()) {
        f.pose = poses[i].world_from_camera;
        if (poses[i].stamp) f.stamp = *poses[i].stamp;
      }
      frames_.push_back(f);
    }
  }
  if (tum) {
    intrinsics_ = kTumIntrinsics;
    depth_scale_ = kTumDepthScale;
  } else {
    depth_scale_ = kFilesDepthScale;
  }
  if (params.has("fx")) intrinsics_.fx = params.real("fx");
  if (params.has("fy")) intrinsics_.fy = params.real("fy");
  if (params.has("cx")) intrinsics_.cx = params.real("cx");
  if (params.has("cy")) intrinsics_.cy = params.real("cy");
  if (params.has("depth_scale")) depth_scale_ = params.real("depth_scale");
  const bool loop = params.boolean("loop");
  // Checked here so a wrong file type is reported before the run, not at its first frame.
  try {
    read_depth_file(frames_.front().depth);
  } catch (const plexus::Error& e) {
    throw plexus::ParamError(tum ? "path" : "depth", e.what());
  }
  playlist_.reset(frames_.size(), loop, frames_.front().stamp, frames_.back().stamp,
                  1.0 / kDefaultFrameRateHz);
}

void DepthImages::process(plexus::StageContext& ctx) {
  const std::optional<std::size_t> index = playlist_.next();
  if (!index) {
    ctx.end_of_stream();
    return;
  }
  const Frame& frame = frames_[*index];
  const double stamp = playlist_.on_this_lap(frame.stamp);
  ctx.set_stamp(stamp);

  plexus::DepthImage depth;
  depth.depth = read_depth_file(frame.depth);
  depth.depth_scale = depth_scale_;
  depth.intrinsics = intrinsics_;
  depth.frame_id = kCameraFrame;
  depth.stamp = stamp;
  if (frame.color) {
    plexus::ColorImage color;
    color.image = read_color_file(*frame.color);
    if (color.image.size() != depth.depth.size())
      throw plexus::Error(
          "colour image " + frame.color->string() + " is " + std::to_string(color.image.cols) +
          "x" + std::to_string(color.image.rows) + " but depth image " + frame.depth.string() +
          " is " + std::to_string(depth.depth.cols) + "x" + std::to_string(depth.depth.rows));
    color.intrinsics = intrinsics_;
    color.frame_id = kCameraFrame;
    color.stamp = stamp;
    ctx.output("color", std::move(color));
  }
  ctx.output("depth", std::move(depth));
  if (frame.pose) {
    plexus::Pose pose;
    pose.world_from_sensor = *frame.pose;
    pose.frame_id = plexus::kWorldFrame;
    pose.sensor_frame_id = kCameraFrame;
    pose.stamp = stamp;
    ctx.output("pose", std::move(pose));
  }
  ctx.results().count("frames");
}

void DepthImages::finish(plexus::Results& results) {
  results.set("frames_available", static_cast<double>(frames_.size()));
  if (tum_) results.set("frames_skipped_unmatched", static_cast<double>(skipped_));
}

namespace {

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("depth_images");
  m.stage<DepthImages>();
  return m;
}

}  // namespace
}  // namespace plexus::sources

PLEXUS_PLUGIN(plexus::sources::manifest)
