// pose_file_fuzz.cpp — libFuzzer target of the pose file parsers (plugins/sources/pcd_sequence/
// pose_file.hpp): any text, read as a TUM / 7-column trajectory and as a lepp3 params.txt, must
// give poses a camera can have or a plexus::Error "FILE:LINE: ..." naming the file, never
// another exception, a crash or a pose that would turn points into NaN downstream.
//
//   CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DPLEXUS_FUZZ=ON -DPLEXUS_BUILD_BENCH=OFF
//   cmake --build build-fuzz --target pose_file_fuzz
//   mkdir -p /tmp/pose_units    # libFuzzer adds the inputs it finds to its first folder
//   build-fuzz/fuzz/pose_file_fuzz -max_total_time=300 /tmp/pose_units fuzz/corpus/pose_file
//
// In the ordinary build it runs once over fuzz/corpus/pose_file as the CTest test
// fuzz_regression.pose_file_fuzz (fuzz/README.md).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "plexus/error.hpp"
#include "pose_file.hpp"

namespace {

constexpr const char* kName = "fuzz_poses.txt";

[[noreturn]] void broken(const char* what, const std::string& detail) {
  std::fprintf(stderr, "pose_file_fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

// A pose the parsers return must be usable as it is: finite, within the translation bound,
// a rotation (orthonormal, determinant 1), at a line of the file.
void check_pose(const plexus::sources::StampedPose& pose) {
  const Eigen::Matrix3d r = pose.world_from_camera.linear();
  const Eigen::Vector3d t = pose.world_from_camera.translation();
  if (!t.allFinite() || t.cwiseAbs().maxCoeff() > 2 * plexus::sources::kMaxTranslation)
    broken("translation out of bounds", std::to_string(t.norm()));
  if (!r.allFinite() || !((r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6) ||
      !(std::abs(r.determinant() - 1.0) < 1e-6))
    broken("rotation is not one", std::to_string(r.determinant()));
  if (pose.line < 1) broken("pose without a line", std::to_string(pose.line));
  if (pose.stamp && !std::isfinite(*pose.stamp)) broken("stamp not finite", "");
}

// An error must name the file and the line: "fuzz_poses.txt:LINE: ...".
void check_error(const plexus::Error& e) {
  const std::string what = e.what();
  const std::string prefix = std::string(kName) + ":";
  if (what.rfind(prefix, 0) != 0 || what.size() <= prefix.size() ||
      what[prefix.size()] < '1' || what[prefix.size()] > '9')
    broken("error without FILE:LINE", what);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const auto& pose : plexus::sources::parse_pose_file(text, kName)) check_pose(pose);
  } catch (const plexus::Error& e) {
    check_error(e);
  }
  try {
    for (const auto& row : plexus::sources::parse_lepp3_params(text, kName)) {
      check_pose(row.pose);
      if (row.frame_num < 0) broken("negative frame_num", std::to_string(row.frame_num));
    }
  } catch (const plexus::Error& e) {
    check_error(e);
  }
  return 0;
}
