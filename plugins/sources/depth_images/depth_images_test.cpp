// depth_images_test.cpp — depth_images against real data (the PCL grabber sequence's TIFF and
// PCD twins; slambook's posed RGB-D frames), the TUM association on a synthetic folder, and
// the errors for bad input.
#include "depth_images.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <pcl/io/pcd_io.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <plexus/error.hpp>
#include <plexus/file_glob.hpp>
#include <plexus/testing/gtest.hpp>
#include <plexus/types/cloud.hpp>
#include <plexus/types/pose.hpp>

namespace plexus::sources {
namespace {

namespace fs = std::filesystem;
using plexus::testing::ScratchDir;
using plexus::testing::StageHarness;

void write_depth_png(const fs::path& file, std::uint16_t value) {
  ASSERT_TRUE(cv::imwrite(file.string(), cv::Mat(4, 6, CV_16UC1, cv::Scalar(value))));
}

// Runs depth_images with `params` to the end of its stream and returns every frame's cloud
// (through depth_to_cloud) and pose.
struct Frames {
  std::vector<std::shared_ptr<const plexus::Cloud>> clouds;
  std::vector<std::shared_ptr<const plexus::Pose>> poses;
  std::vector<std::shared_ptr<const plexus::ColorImage>> colors;
};
Frames run_to_clouds(const std::string& params) {
  StageHarness source("depth_images", params);
  StageHarness to_cloud("depth_to_cloud");
  Frames out;
  for (source.run(); !source.ended(); source.run()) {
    to_cloud.set_input("depth", source.output<plexus::DepthImage>("depth"));
    to_cloud.run();
    out.clouds.push_back(to_cloud.output<plexus::Cloud>("cloud"));
    if (source.has_output("pose")) out.poses.push_back(source.output<plexus::Pose>("pose"));
    if (source.has_output("color"))
      out.colors.push_back(source.output<plexus::ColorImage>("color"));
  }
  return out;
}

TEST(DepthImages, GrabberTiffFramesReproduceTheirPcdFiles) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "pcl_samples/grabber_sequence");
  const auto tiffs = plexus::list_files(dir / "tiff" / "*_depth.tiff", "depth");
  const auto pcds = plexus::list_files(dir / "pcd" / "*.pcd", "path");
  ASSERT_EQ(tiffs.size(), 3u);
  ASSERT_EQ(pcds.size(), tiffs.size());
  for (std::size_t i = 0; i < tiffs.size(); ++i) {  // the stage plays them in this order
    std::string stem = tiffs[i].filename().string();
    stem = stem.substr(0, stem.size() - std::string("_depth.tiff").size());
    ASSERT_EQ(stem + ".pcd", pcds[i].filename().string()) << "frame pairing by name";
  }
  const Frames frames = run_to_clouds("{depth: '" + (dir / "tiff" / "*_depth.tiff").string() +
                                      "', fx: 525, fy: 525, cx: 320, cy: 240, depth_scale: 1000}");
  ASSERT_EQ(frames.clouds.size(), pcds.size());
  for (std::size_t i = 0; i < pcds.size(); ++i) {
    pcl::PointCloud<pcl::PointXYZ> expected;
    ASSERT_EQ(pcl::io::loadPCDFile<pcl::PointXYZ>(pcds[i].string(), expected), 0);
    const auto& got = frames.clouds[i]->points;
    ASSERT_EQ(got.width, expected.width);
    ASSERT_EQ(got.height, expected.height);
    std::size_t valid = 0, nan_mismatch = 0, far = 0;
    double worst = 0.0;
    for (std::size_t k = 0; k < got.size(); ++k) {
      const bool got_nan = std::isnan(got[k].z), expected_nan = std::isnan(expected[k].z);
      if (got_nan != expected_nan) {
        ++nan_mismatch;
        continue;
      }
      if (got_nan) continue;
      ++valid;
      const double d = (got[k].getVector3fMap() - expected[k].getVector3fMap()).norm();
      worst = std::max(worst, d);
      if (d > 1e-3) ++far;
    }
    EXPECT_GT(valid, got.size() / 2) << pcds[i];
    EXPECT_EQ(nan_mismatch, 0u) << pcds[i];
    EXPECT_EQ(far, 0u) << pcds[i] << ": worst distance " << worst << " m";
    std::cout << pcds[i].filename().string() << ": " << valid << " points, worst distance "
              << worst * 1000 << " mm\n";
  }
}

// Median distance from every 4th pixel of `later` to its nearest point of `earlier`, both moved
// into the world by `move_*`, counting distances under 0.2 m.
double median_overlap(const plexus::Cloud& earlier, const Eigen::Isometry3d& move_earlier,
                      const plexus::Cloud& later, const Eigen::Isometry3d& move_later) {
  auto reference = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : earlier.points) {
    if (std::isnan(p.z)) continue;
    const Eigen::Vector3f w = (move_earlier * p.getVector3fMap().cast<double>()).cast<float>();
    reference->push_back(pcl::PointXYZ(w.x(), w.y(), w.z()));
  }
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(reference);
  std::vector<double> distances;
  std::vector<int> index(1);
  std::vector<float> squared(1);
  for (std::uint32_t v = 0; v < later.points.height; v += 4)
    for (std::uint32_t u = 0; u < later.points.width; u += 4) {
      const auto& p = later.points.at(u, v);
      if (std::isnan(p.z)) continue;
      const Eigen::Vector3f w = (move_later * p.getVector3fMap().cast<double>()).cast<float>();
      if (tree.nearestKSearch(pcl::PointXYZ(w.x(), w.y(), w.z()), 1, index, squared) == 1 &&
          squared[0] < 0.04f)
        distances.push_back(std::sqrt(static_cast<double>(squared[0])));
    }
  if (distances.empty()) return INFINITY;
  std::nth_element(distances.begin(), distances.begin() + static_cast<long>(distances.size() / 2),
                   distances.end());
  return distances[distances.size() / 2];
}

TEST(DepthImages, SlambookPosesAlignConsecutiveFrames) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "slambook_rgbd");
  const Frames frames = run_to_clouds(
      "{depth: '" + (dir / "depth" / "*.pgm").string() + "', color: '" +
      (dir / "color" / "*.png").string() + "', poses: '" + (dir / "pose.txt").string() +
      "', fx: 518.0, fy: 519.0, cx: 325.5, cy: 253.5, depth_scale: 1000}");
  ASSERT_EQ(frames.clouds.size(), 5u);
  ASSERT_EQ(frames.poses.size(), 5u);
  ASSERT_EQ(frames.colors.size(), 5u);
  EXPECT_EQ(frames.colors[0]->image.type(), CV_8UC3);
  for (std::size_t i = 1; i < frames.clouds.size(); ++i) {
    const Eigen::Isometry3d a = frames.poses[i - 1]->world_from_sensor;
    const Eigen::Isometry3d b = frames.poses[i]->world_from_sensor;
    const double posed = median_overlap(*frames.clouds[i - 1], a, *frames.clouds[i], b);
    const double inverted =
        median_overlap(*frames.clouds[i - 1], a.inverse(), *frames.clouds[i], b.inverse());
    std::cout << "frames " << i << "-" << i + 1 << ": median " << posed * 100 << " cm, inverted "
              << inverted * 100 << " cm\n";
    EXPECT_LT(posed, 0.05) << "frames " << i << " and " << i + 1;
    EXPECT_GT(inverted, 2.0 * posed) << "frames " << i << " and " << i + 1;
  }
}

TEST(DepthImages, TumLayoutAssociatesNearestStamps) {
  ScratchDir tmp;
  fs::create_directories(tmp.path() / "depth");
  fs::create_directories(tmp.path() / "rgb");
  std::ofstream depth_list(tmp.path() / "depth.txt"), rgb_list(tmp.path() / "rgb.txt"),
      truth(tmp.path() / "groundtruth.txt");
  depth_list << "# depth maps\n# file: 'x.bag'\n# timestamp filename\n";
  rgb_list << "# color images\n";
  truth << "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n";
  // Depth frames at 1.00, 1.10, 1.20, 1.30; rgb near all but 1.20; truth near all but 1.30.
  const double depth_stamps[] = {1.00, 1.10, 1.20, 1.30};
  for (int i = 0; i < 4; ++i) {
    const std::string name = "depth/" + std::to_string(i) + ".png";
    write_depth_png(tmp.path() / name, static_cast<std::uint16_t>(5000 * (i + 1)));
    depth_list << std::to_string(depth_stamps[i]) << " " << name << "\n";
  }
  const double rgb_stamps[] = {1.012, 1.095, 1.26, 1.305};
  for (int i = 0; i < 4; ++i) {
    const std::string name = "rgb/" + std::to_string(i) + ".png";
    ASSERT_TRUE(cv::imwrite((tmp.path() / name).string(),
                            cv::Mat(4, 6, CV_8UC3, cv::Scalar(10 * i, 0, 0))));
    rgb_list << std::to_string(rgb_stamps[i]) << " " << name << "\n";
  }
  // Two truth entries around 1.10: the nearer (x = 2) must win.
  truth << "0.995 1 0 0 0 0 0 1\n1.085 9 0 0 0 0 0 1\n1.098 2 0 0 0 0 0 1\n"
           "1.21 3 0 0 0 0 0 1\n1.40 4 0 0 0 0 0 1\n";
  depth_list.close();
  rgb_list.close();
  truth.close();

  StageHarness source("depth_images", "{layout: tum, path: '" + tmp.path().string() + "'}");
  std::vector<double> stamps, xs, scales, z0;
  std::vector<int> blues;
  for (source.run(); !source.ended(); source.run()) {
    auto depth = source.output<plexus::DepthImage>("depth");
    stamps.push_back(depth->stamp);
    scales.push_back(depth->depth_scale);
    z0.push_back(depth->depth.at<std::uint16_t>(0, 0) / depth->depth_scale);
    EXPECT_DOUBLE_EQ(depth->intrinsics.fx, 525.0);
    xs.push_back(source.output<plexus::Pose>("pose")->world_from_sensor.translation().x());
    blues.push_back(source.output<plexus::ColorImage>("color")->image.at<cv::Vec3b>(0, 0)[0]);
  }
  source.finish();
  // 1.20 has no rgb within 0.02 s and 1.30 no truth: both skipped.
  EXPECT_EQ(stamps, (std::vector<double>{1.00, 1.10}));
  EXPECT_EQ(xs, (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(blues, (std::vector<int>{0, 10}));
  EXPECT_EQ(scales, (std::vector<double>{5000.0, 5000.0}));  // the TUM default
  EXPECT_EQ(z0, (std::vector<double>{1.0, 2.0}));
  const auto& summaries = source.results().summaries();
  ASSERT_TRUE(summaries.count("frames_skipped_unmatched"));
  EXPECT_EQ(std::get<double>(summaries.at("frames_skipped_unmatched")), 2.0);

  // With max_dt 0.11 every frame has a match (1.20: rgb 1.26; 1.30: truth 1.21).
  StageHarness wide("depth_images",
                    "{layout: tum, max_dt: 0.11, path: '" + tmp.path().string() + "'}");
  int frames = 0;
  for (wide.run(); !wide.ended(); wide.run()) ++frames;
  EXPECT_EQ(frames, 4);
}

TEST(DepthImages, LoopsWithIncreasingStamps) {
  ScratchDir tmp;
  write_depth_png(tmp.path() / "a.png", 1000);
  write_depth_png(tmp.path() / "b.png", 2000);
  StageHarness source("depth_images", "{depth: '" + (tmp.path() / "*.png").string() +
                                          "', fx: 1, fy: 1, cx: 0, cy: 0, loop: true}");
  std::vector<double> stamps;
  for (int i = 0; i < 5; ++i) {
    source.run();
    ASSERT_FALSE(source.ended());
    stamps.push_back(source.output<plexus::DepthImage>("depth")->stamp);
  }
  EXPECT_TRUE(std::is_sorted(stamps.begin(), stamps.end()));
  EXPECT_LT(stamps[1], stamps[2]);
  EXPECT_FALSE(source.has_output("pose"));
  EXPECT_FALSE(source.has_output("color"));
}

// The message of the plexus::Error `params` causes, or "" when there is none.
std::string error_of(const std::string& params) {
  try {
    StageHarness source("depth_images", params);
    for (source.run(); !source.ended(); source.run()) {
    }
  } catch (const plexus::Error& e) {
    return e.what();
  }
  return "";
}

TEST(DepthImages, RejectsEightBitAndColourDepth) {
  ScratchDir tmp;
  ASSERT_TRUE(
      cv::imwrite((tmp.path() / "gray.png").string(), cv::Mat(4, 6, CV_8UC1, cv::Scalar(9))));
  ASSERT_TRUE(
      cv::imwrite((tmp.path() / "bgr.png").string(), cv::Mat(4, 6, CV_16UC3, cv::Scalar(9, 9, 9))));
  const std::string k = "fx: 1, fy: 1, cx: 0, cy: 0";
  EXPECT_NE(
      error_of("{depth: '" + (tmp.path() / "gray.png").string() + "', " + k + "}").find("8-bit"),
      std::string::npos);
  EXPECT_NE(error_of("{depth: '" + (tmp.path() / "bgr.png").string() + "', " + k + "}")
                .find("3 channels"),
            std::string::npos);
}

TEST(DepthImages, RejectsMismatchedColourCountMissingFilesAndEmptyGlob) {
  ScratchDir tmp;
  write_depth_png(tmp.path() / "d0.png", 1000);
  write_depth_png(tmp.path() / "d1.png", 1000);
  ASSERT_TRUE(cv::imwrite((tmp.path() / "c0.jpg").string(), cv::Mat(4, 6, CV_8UC3)));
  const std::string depth = "depth: '" + (tmp.path() / "d*.png").string() + "'";
  const std::string k = "fx: 1, fy: 1, cx: 0, cy: 0";
  EXPECT_NE(
      error_of("{" + depth + ", color: '" + (tmp.path() / "c*.jpg").string() + "', " + k + "}")
          .find("1 colour images but `depth` matches 2"),
      std::string::npos);
  EXPECT_NE(error_of("{depth: '" + (tmp.path() / "none*.png").string() + "', " + k + "}")
                .find("no file matches"),
            std::string::npos);
  EXPECT_NE(error_of("{depth: '" + (tmp.path() / "gone" / "*.png").string() + "', " + k + "}")
                .find("no such folder"),
            std::string::npos);
  EXPECT_NE(error_of("{" + depth + ", poses: '" + (tmp.path() / "nothing.txt").string() + "', " +
                     k + "}"),
            "");
  EXPECT_NE(error_of("{" + depth + ", fx: 1, fy: 1, cx: 0}").find("cy"), std::string::npos);

  // A file listed in a TUM depth.txt that is not there.
  std::ofstream(tmp.path() / "depth.txt") << "1.0 depth/missing.png\n";
  EXPECT_NE(error_of("{layout: tum, path: '" + tmp.path().string() + "'}").find("does not exist"),
            std::string::npos);
  // A depth file deleted after configure: a clear error at its frame.
  StageHarness source("depth_images", "{" + depth + ", " + k + "}");
  fs::remove(tmp.path() / "d1.png");
  source.run();
  EXPECT_THROW(source.run(), plexus::Error);
}

TEST(DepthImages, ReadsBothPoseFileForms) {
  ScratchDir tmp;
  std::ofstream(tmp.path() / "tum.txt") << "# tum\n5.0 1 2 3 0 0 0.7071068 0.7071068\n";
  std::ofstream(tmp.path() / "seven.txt") << "1 2 3 0 0 0 1\n\n";
  std::ofstream(tmp.path() / "bad.txt") << "1 2 3 0 0 0 2\n";
  const auto tum = plexus::sources::read_poses(tmp.path() / "tum.txt");
  ASSERT_EQ(tum.size(), 1u);
  ASSERT_TRUE(tum[0].stamp);
  EXPECT_EQ(*tum[0].stamp, 5.0);
  const Eigen::Vector3d moved = tum[0].world_from_camera * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(moved.x(), 1.0, 1e-6);  // 90° about z: x → y, plus (1, 2, 3)
  EXPECT_NEAR(moved.y(), 3.0, 1e-6);
  const auto seven = plexus::sources::read_poses(tmp.path() / "seven.txt");
  ASSERT_EQ(seven.size(), 1u);
  EXPECT_FALSE(seven[0].stamp);
  EXPECT_THROW(plexus::sources::read_poses(tmp.path() / "bad.txt"), plexus::Error);
}

// The CRC-32 of PNG chunks (ISO 3309, as zlib's crc32).
std::uint32_t png_crc(const std::string& bytes) {
  std::uint32_t c = 0xffffffffu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

std::string big_endian(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

// A 16-bit grey PNG whose IHDR claims width x height, with one tiny IDAT: a header OpenCV
// reads, then refuses by size before it decodes anything.
void write_png_claiming(const fs::path& file, std::uint32_t width, std::uint32_t height) {
  auto chunk = [](const std::string& type, const std::string& data) {
    return big_endian(static_cast<std::uint32_t>(data.size())) + type + data +
           big_endian(png_crc(type + data));
  };
  const std::string ihdr = big_endian(width) + big_endian(height) + std::string("\x10\0\0\0\0", 5);
  const std::string idat("\x78\x9c\x03\x00\x00\x00\x00\x01", 8);
  std::ofstream(file, std::ios::binary) << std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) +
                                               chunk("IDAT", idat) + chunk("IEND", "");
}

std::string little_endian(std::uint32_t v, int bytes) {
  std::string out;
  for (int i = 0; i < bytes; ++i) out += static_cast<char>(v >> (8 * i));
  return out;
}

// A one-strip 16-bit grey TIFF whose first directory claims width x height (no pixel data).
void write_tiff_claiming(const fs::path& file, std::uint32_t width, std::uint32_t height) {
  auto entry = [](std::uint16_t tag, bool is_long, std::uint32_t value) {
    return little_endian(tag, 2) + little_endian(is_long ? 4 : 3, 2) + little_endian(1, 4) +
           little_endian(value, 4);
  };
  const std::string directory =
      little_endian(9, 2) + entry(256, true, width) + entry(257, true, height) +
      entry(258, false, 16) + entry(259, false, 1) + entry(262, false, 1) +
      entry(273, true, 8) + entry(277, false, 1) + entry(278, true, height) +
      entry(279, true, 2) + little_endian(0, 4);
  std::ofstream(file, std::ios::binary) << std::string("II*\0", 4) + little_endian(8, 4) + directory;
}

std::string read_error(const fs::path& file) {
  try {
    plexus::sources::read_depth_file(file);
  } catch (const plexus::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "read " << file;
  return "";
}

// OpenCV's refusal of such a header was its assertion text ("pixels <= CV_IO_MAX_IMAGE_PIXELS
// in function 'validateInputImageSize'") with no file name.
TEST(DepthImages, ImagesOfAbsurdSizeAreErrorsNamingFileAndSize) {
  ScratchDir tmp;
  const fs::path huge = tmp.path() / "huge.png";
  write_png_claiming(huge, 65536, 65536);
  EXPECT_EQ(read_error(huge), "depth image " + huge.string() +
                                  ": its header claims 65536 x 65536 pixels, more than the "
                                  "67108864 a camera image may have");
  // A TIFF's size is OpenCV's to check: its refusal comes back with the file's name.
  const fs::path tiff = tmp.path() / "huge.tiff";
  write_tiff_claiming(tiff, 65536, 65536);
  EXPECT_EQ(read_error(tiff), "depth image " + tiff.string() +
                                  ": OpenCV cannot decode it (pixels <= CV_IO_MAX_IMAGE_PIXELS)");
  const fs::path pgm = tmp.path() / "huge.pgm";
  std::ofstream(pgm, std::ios::binary) << "P5\n100000 100000\n65535\n" << std::string(16, '\0');
  EXPECT_NE(read_error(pgm).find("huge.pgm: its header claims 100000 x 100000 pixels"),
            std::string::npos);
  std::ofstream(tmp.path() / "empty.png");
  EXPECT_EQ(read_error(tmp.path() / "empty.png"),
            "depth image " + (tmp.path() / "empty.png").string() + " is empty");
}

// A FIFO blocked in open; /dev/zero was read forever.
TEST(DepthImages, InputsThatAreNotRegularFilesAreRefused) {
  ScratchDir tmp;
  const fs::path fifo = tmp.path() / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const fs::path& file : {fifo, fs::path("/dev/zero")}) {
    const std::string kind = file == fifo ? "is a FIFO" : "is a character device";
    EXPECT_NE(read_error(file).find(kind), std::string::npos) << read_error(file);
    try {
      plexus::sources::read_poses(file);
      ADD_FAILURE() << "read poses from " << file;
    } catch (const plexus::Error& e) {
      EXPECT_NE(std::string(e.what()).find(kind), std::string::npos) << e.what();
    }
  }
  // A TUM folder whose depth.txt is a FIFO: that list is no pipeline parameter.
  ASSERT_EQ(::mkfifo((tmp.path() / "depth.txt").c_str(), 0600), 0);
  try {
    plexus::sources::associate_tum(tmp.path(), 0.02);
    ADD_FAILURE() << "associated a FIFO depth.txt";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("depth.txt' is a FIFO"), std::string::npos) << e.what();
  }
}

TEST(DepthImages, PosesFarFromTheOriginAreErrorsAtTheirLine) {
  ScratchDir tmp;
  const fs::path file = tmp.path() / "poses.txt";
  std::ofstream(file) << "0 0 0 0 0 0 1\n3e38 0 0 0 0 0 1\n";
  try {
    plexus::sources::read_poses(file);
    ADD_FAILURE() << "read a 3e38 m translation";
  } catch (const plexus::Error& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ":2: translation 3e+38 (columns tx ty tz) "
                                                     "is beyond 1000000 m from the origin: a "
                                                     "broken pose");
  }
}

}  // namespace
}  // namespace plexus::sources
