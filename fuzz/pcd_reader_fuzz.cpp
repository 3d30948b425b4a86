// pcd_reader_fuzz.cpp — libFuzzer target of the PCD reader (plugins/sources/pcd_sequence/
// pcd_reader.hpp): any bytes, decoded as a whole PCD file, must give a cloud of the size the
// header says or a plexus::Error naming the file, never another exception (std::bad_alloc from
// a size nobody checked), a read outside the bytes or a crash.
//
//   CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DPLEXUS_FUZZ=ON -DPLEXUS_BUILD_BENCH=OFF
//   cmake --build build-fuzz --target pcd_reader_fuzz
//   mkdir -p /tmp/pcd_units    # libFuzzer adds the inputs it finds to its first folder
//   build-fuzz/fuzz/pcd_reader_fuzz -max_total_time=300 -rss_limit_mb=2048 -timeout=10
//       /tmp/pcd_units fuzz/corpus/pcd_reader                        (one command)
//
// In the ordinary build it runs once over fuzz/corpus/pcd_reader as the CTest test
// fuzz_regression.pcd_reader_fuzz (fuzz/README.md).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "pcd_reader.hpp"
#include "plexus/error.hpp"

namespace {

constexpr const char* kName = "fuzz.pcd";

[[noreturn]] void broken(const char* what, const std::string& detail) {
  std::fprintf(stderr, "pcd_reader_fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // One reader for all inputs, as pcd_sequence keeps one for all frames: buffers left by a
  // larger file must not leak into a smaller one's result.
  static plexus::sources::PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  try {
    const bool has_labels =
        reader.decode(reinterpret_cast<const char*>(data), size, kName, cloud, labels);
    const plexus::sources::PcdHeader& h = reader.header();
    if (cloud.width != h.width || cloud.height != h.height || cloud.size() != h.points)
      broken("cloud is not the header's size", std::to_string(cloud.size()));
    if (has_labels != (h.find("label") != nullptr) || (has_labels && labels.size() != cloud.size()) ||
        (!has_labels && !labels.empty()))
      broken("labels do not match the cloud", std::to_string(labels.size()));
    // Every point's bytes lie inside the input (a binary point step times the points).
    if (h.data == plexus::sources::PcdDataFormat::binary && h.points * h.point_step > size)
      broken("binary points beyond the input", std::to_string(h.points));
  } catch (const plexus::Error& e) {
    const std::string what = e.what();
    if (what.rfind(std::string(kName) + ": ", 0) != 0) broken("error without the file", what);
  }
  return 0;
}
