// pcd_sequence_test.cpp — the PCD reader against pcl::io::loadPCDFile, the pose file parsers
// (TUM and lepp3 params.txt), and the pcd_sequence source run through StageHarness exactly as a
// pipeline loads it.
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/lzf.h>
#include <pcl/io/pcd_io.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include "pcd_reader.hpp"
#include "pcd_sequence.hpp"
#include "pose_file.hpp"
#include "plexus/diagnostics.hpp"
#include "plexus/error.hpp"
#include "plexus/file_glob.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/labels.hpp"
#include "plexus/types/pose.hpp"

namespace fs = std::filesystem;
using plexus::sources::PcdReader;
using plexus::testing::StageHarness;

namespace plexus::sources {
namespace {

std::uint32_t bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_file(const fs::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary);
  out << bytes;
}

// The message of the plexus::Error `f` throws; fails the test when it throws none.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const plexus::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no plexus::Error thrown";
  return {};
}

// Reads `file` with PcdReader and with pcl::io::loadPCDFile and requires the same cloud: size,
// organization, every x, y, z bit for bit (NaN where PCL has NaN), viewpoint, density, and
// the labels PCL reads into PointXYZL. Returns the number of NaN points.
std::size_t expect_same_as_pcl(const fs::path& file) {
  pcl::PointCloud<pcl::PointXYZ> expected;
  EXPECT_EQ(pcl::io::loadPCDFile(file.string(), expected), 0) << file;
  PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> got;
  std::vector<std::uint32_t> labels;
  const bool has_labels = reader.read(file, got, labels);

  EXPECT_EQ(got.width, expected.width);
  EXPECT_EQ(got.height, expected.height);
  EXPECT_EQ(got.size(), expected.size());
  EXPECT_EQ(got.is_dense, expected.is_dense);
  EXPECT_EQ(got.sensor_origin_, expected.sensor_origin_);
  EXPECT_EQ(got.sensor_orientation_.coeffs(), expected.sensor_orientation_.coeffs());
  std::size_t differing = 0, nan_points = 0;
  std::size_t first_difference = got.size();
  for (std::size_t i = 0; i < std::min(got.size(), expected.size()); ++i) {
    const auto& a = got[i];
    const auto& b = expected[i];
    if (bits(a.x) != bits(b.x) || bits(a.y) != bits(b.y) || bits(a.z) != bits(b.z)) {
      if (differing++ == 0) first_difference = i;
    }
    nan_points += std::isnan(b.x) ? 1 : 0;
  }
  EXPECT_EQ(differing, 0u) << "first at point " << first_difference;

  pcl::PCLPointCloud2 blob;
  EXPECT_EQ(pcl::io::loadPCDFile(file.string(), blob), 0);
  bool pcl_has_label = false;
  for (const auto& f : blob.fields) pcl_has_label |= f.name == "label";
  EXPECT_EQ(has_labels, pcl_has_label);
  if (pcl_has_label) {
    pcl::PointCloud<pcl::PointXYZL> expected_labels;
    EXPECT_EQ(pcl::io::loadPCDFile(file.string(), expected_labels), 0);
    EXPECT_EQ(labels.size(), expected_labels.size());
    std::size_t label_differences = 0;
    for (std::size_t i = 0; i < std::min(labels.size(), expected_labels.size()); ++i)
      label_differences += labels[i] != expected_labels[i].label ? 1 : 0;
    EXPECT_EQ(label_differences, 0u);
  } else {
    EXPECT_TRUE(labels.empty());
  }
  return nan_points;
}

class TempDir : public ::testing::Test {
 protected:
  // A copy of the first `bytes` bytes of `file` in the temp dir.
  fs::path truncated_copy(const fs::path& file, std::size_t bytes) {
    const fs::path out = dir_ / ("truncated_" + file.filename().string());
    write_file(out, slurp(file).substr(0, bytes));
    return out;
  }
  // A one-row cloud whose first point's x is `id`, saved binary as `name`.
  void write_tagged(const std::string& name, float id) {
    pcl::PointCloud<pcl::PointXYZ> c;
    c.push_back({id, 0.5f, 2.0f});
    c.push_back({id, -0.5f, 2.5f});
    ASSERT_EQ(pcl::io::savePCDFileBinary((dir_ / name).string(), c), 0);
  }
  // A lepp3 params.txt row: translation, R (row by row, camera from world), frame_num, stamp 1.
  static std::string lepp3_row(const std::string& t, const std::string& r, int frame_num) {
    return t + "\t" + r + "\t0\t0\t0\t0\t0\t" + std::to_string(frame_num) + "\t1\n";
  }
  std::string params(const std::string& extra = "") const {
    return "{path: '" + dir_.string() + "'" + (extra.empty() ? "" : ", " + extra) + "}";
  }
  plexus::testing::ScratchDir scratch_;
  const fs::path dir_ = scratch_.path();
};

// ---------------------------------------------------------------- the reader against PCL

TEST(PcdReader, MatchesPclOnLolaBinaryXyz) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "lola_recording");
  const std::size_t nans = expect_same_as_pcl(dir / "cloud_0000.pcd");
  EXPECT_GT(nans, 0u) << "the recording has no-return pixels; the check must cover NaN";
}

TEST(PcdReader, MatchesPclOnMosdBinaryCompressedWithLabels) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "mosd_learn");
  EXPECT_GT(expect_same_as_pcl(dir / "learn0.pcd"), 0u);
}

TEST(PcdReader, MatchesPclOnFivePeopleBinaryCompressedXyzRgba) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "pcl_samples");
  expect_same_as_pcl(dir / "five_people.pcd");
}

TEST(PcdReader, MosdLabelsAreZeroExactlyOnNanPoints) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "mosd_learn");
  PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  ASSERT_TRUE(reader.read(dir / "learn0.pcd", cloud, labels));
  EXPECT_EQ(cloud.width, 640u);
  EXPECT_EQ(cloud.height, 480u);
  std::size_t objects = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (std::isnan(cloud[i].x)) {
      EXPECT_EQ(labels[i], 0u) << i;
    }
    objects += labels[i] >= 20 ? 1 : 0;
  }
  EXPECT_GT(objects, 1000u);
}

TEST_F(TempDir, ReaderMatchesPclOnAsciiWrittenByPcl) {
  pcl::PointCloud<pcl::PointXYZL> c(8, 6);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coord(-5.0f, 5.0f);
  for (std::size_t i = 0; i < c.size(); ++i) {
    c[i].x = coord(rng);
    c[i].y = coord(rng) * 1e-3f;
    c[i].z = coord(rng) * 1e3f;
    c[i].label = static_cast<std::uint32_t>(rng() % 100000);
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c[3].x = c[3].y = c[3].z = nan;
  c[17].x = c[17].y = c[17].z = nan;
  c[5].x = -0.0f;
  c[6].y = 1e-30f;
  c[7].z = 3.0e38f;
  c[8].label = 4294967295u;
  c.is_dense = false;
  const fs::path file = dir_ / "ascii.pcd";
  ASSERT_EQ(pcl::io::savePCDFileASCII(file.string(), c), 0);
  ASSERT_NE(slurp(file).find("DATA ascii"), std::string::npos);
  EXPECT_EQ(expect_same_as_pcl(file), 2u);
}

TEST_F(TempDir, ReaderMatchesPclOnBinaryAndCompressedWithPadding) {
  // toPCLPointCloud2 of PointXYZL leaves gaps between z and label and after label, which PCL
  // writes as "_" fields: raw in binary, left out of binary_compressed.
  pcl::PointCloud<pcl::PointXYZL> c(5, 4);
  for (std::size_t i = 0; i < c.size(); ++i) {
    c[i].x = 0.1f * i;
    c[i].y = -0.2f * i;
    c[i].z = 1.0f + 0.3f * i;
    c[i].label = 100 + i;
  }
  c[2].x = c[2].y = c[2].z = std::numeric_limits<float>::quiet_NaN();
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(c, blob);
  pcl::PCDWriter writer;
  const fs::path binary = dir_ / "padded_binary.pcd";
  const fs::path compressed = dir_ / "padded_compressed.pcd";
  ASSERT_EQ(writer.writeBinary(binary.string(), blob), 0);
  ASSERT_EQ(writer.writeBinaryCompressed(compressed.string(), blob), 0);
  EXPECT_NE(slurp(binary).find("\nFIELDS x y z _ label _\n"), std::string::npos)
      << "expected padding fields";
  EXPECT_EQ(expect_same_as_pcl(binary), 1u);
  EXPECT_EQ(expect_same_as_pcl(compressed), 1u);
}

TEST_F(TempDir, ReaderSkipsPaddingColumnsInCompressed) {
  // PCL's writer leaves "_" out of binary_compressed headers. Its reader means to skip "_"
  // columns when unpacking but checks the unpacked size against a size that includes them, so
  // it misreads such a file (with a warning); there is no reference to compare with. This
  // reader expects no data for "_" columns, as PCL's unpacking loop does.
  const std::size_t n = 6;
  std::vector<float> xs, ys, zs;
  std::vector<std::uint32_t> ls;
  for (std::size_t i = 0; i < n; ++i) {
    xs.push_back(0.5f * i);
    ys.push_back(-1.0f * i);
    zs.push_back(2.0f + i);
    ls.push_back(static_cast<std::uint32_t>(7 * i));
  }
  std::string unpacked;
  for (const auto* column : {&xs, &ys, &zs})
    unpacked.append(reinterpret_cast<const char*>(column->data()), 4 * n);
  unpacked.append(reinterpret_cast<const char*>(ls.data()), 4 * n);
  std::string packed(unpacked.size() * 2 + 16, '\0');
  const unsigned int packed_size = pcl::lzfCompress(unpacked.data(), unpacked.size(),
                                                    packed.data(), packed.size());
  ASSERT_GT(packed_size, 0u);
  std::string file_bytes =
      "VERSION 0.7\nFIELDS x _ y z label\nSIZE 4 4 4 4 4\nTYPE F U F F U\nCOUNT 1 3 1 1 1\n"
      "WIDTH 3\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\nDATA binary_compressed\n";
  const std::uint32_t sizes[2] = {packed_size, static_cast<std::uint32_t>(unpacked.size())};
  file_bytes.append(reinterpret_cast<const char*>(sizes), 8);
  file_bytes.append(packed.data(), packed_size);
  const fs::path file = dir_ / "padded.pcd";
  write_file(file, file_bytes);
  PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  ASSERT_TRUE(reader.read(file, cloud, labels));
  EXPECT_EQ(cloud[4].y, -4.0f);
  EXPECT_EQ(cloud[5].z, 7.0f);
  EXPECT_EQ(labels[3], 21u);
}

TEST_F(TempDir, ReaderConvertsSmallIntegerLabelTypes) {
  const fs::path file = dir_ / "u2.pcd";
  write_file(file,
             "# hand-written\nVERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 2\nTYPE F F F U\n"
             "COUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 1 2 3 1 0 0 0\nPOINTS 3\nDATA ascii\n"
             "1 2 3 65535\n\n+4.5 nan -6e-1 0\r\n7 8 9 12\n");
  PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  ASSERT_TRUE(reader.read(file, cloud, labels));
  ASSERT_EQ(cloud.size(), 3u);
  EXPECT_EQ(labels, (std::vector<std::uint32_t>{65535, 0, 12}));
  EXPECT_EQ(cloud[1].x, 4.5f);
  EXPECT_TRUE(std::isnan(cloud[1].y));
  EXPECT_EQ(cloud[1].z, -0.6f);
  EXPECT_FALSE(cloud.is_dense);
  EXPECT_EQ(cloud.sensor_origin_.head<3>(), Eigen::Vector3f(1, 2, 3));

  const fs::path big = dir_ / "u2_overflow.pcd";
  std::string text = slurp(file);
  text.replace(text.find("65535"), 5, "65536");
  write_file(big, text);
  EXPECT_NE(error_of([&] { reader.read(big, cloud, labels); }).find("outside its TYPE U SIZE 2"),
            std::string::npos);
}

TEST_F(TempDir, ReaderClearsLabelsForFilesWithout) {
  write_tagged("plain.pcd", 1.0f);
  PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels{1, 2, 3};
  EXPECT_FALSE(reader.read(dir_ / "plain.pcd", cloud, labels));
  EXPECT_TRUE(labels.empty());
  EXPECT_EQ(cloud.size(), 2u);
}

TEST(LzfDecompress, AgreesWithPclOnRandomStreams) {
  std::mt19937 rng(3);
  for (int round = 0; round < 200; ++round) {
    // Repeats at many distances and lengths, with noise, so every decoder branch is taken.
    std::vector<unsigned char> data(1 + rng() % 20000);
    for (std::size_t i = 0; i < data.size(); ++i) {
      const std::size_t distance = 1 + rng() % (round % 3 == 0 ? 4 : 300);
      data[i] = (i >= distance && rng() % 8 != 0) ? data[i - distance]
                                                   : static_cast<unsigned char>(rng() % (round % 5 + 2));
    }
    std::vector<unsigned char> packed(data.size() * 2 + 64);
    const unsigned int packed_size = pcl::lzfCompress(data.data(), data.size(), packed.data(),
                                                      packed.size());
    ASSERT_GT(packed_size, 0u);
    std::vector<unsigned char> ours(data.size()), theirs(data.size());
    ASSERT_EQ(plexus::sources::lzf_decompress(packed.data(), packed_size, ours.data(), ours.size()),
              data.size())
        << round;
    ASSERT_EQ(pcl::lzfDecompress(packed.data(), packed_size, theirs.data(), theirs.size()),
              data.size());
    ASSERT_EQ(ours, data) << round;
    ASSERT_EQ(theirs, data) << round;
    // One byte too little room, or the stream cut short: an error, never a write past the end.
    std::vector<unsigned char> small(data.size() - (data.size() > 1 ? 1 : 0));
    if (small.size() < data.size()) {
      EXPECT_EQ(
          plexus::sources::lzf_decompress(packed.data(), packed_size, small.data(), small.size()),
          0u);
    }
  }
}

TEST(LzfDecompress, RefusesCorruptStreams) {
  unsigned char out[64];
  const unsigned char reference_before_start[] = {0x00, 'a', 0x20, 0x05};  // distance 6 > 1
  EXPECT_EQ(plexus::sources::lzf_decompress(reference_before_start, 4, out, 64), 0u);
  const unsigned char literal_past_input[] = {0x05, 'a', 'b'};
  EXPECT_EQ(plexus::sources::lzf_decompress(literal_past_input, 3, out, 64), 0u);
  const unsigned char reference_without_distance[] = {0x00, 'a', 0x20};
  EXPECT_EQ(plexus::sources::lzf_decompress(reference_without_distance, 3, out, 64), 0u);
  const unsigned char fine[] = {0x01, 'a', 'b', 0x40, 0x01};  // "ab" then 4 bytes from 2 back
  ASSERT_EQ(plexus::sources::lzf_decompress(fine, 5, out, 64), 6u);
  EXPECT_EQ(std::string(reinterpret_cast<char*>(out), 6), "ababab");
}

// ---------------------------------------------------------------- malformed files

TEST_F(TempDir, TruncatedBinaryNamesExpectedAndPresentBytes) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "lola_recording");
  const fs::path file = truncated_copy(dir / "cloud_0000.pcd", 100000);
  PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  const std::string message = error_of([&] { reader.read(file, cloud, labels); });
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("truncated"), std::string::npos) << message;
  EXPECT_NE(message.find("expected 3686400 bytes"), std::string::npos) << message;
  EXPECT_NE(message.find("found " + std::to_string(100000 - 173)), std::string::npos) << message;
}

TEST_F(TempDir, TruncatedCompressedIsAnError) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "mosd_learn");
  PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  for (std::size_t bytes : {std::size_t{190}, std::size_t{5000}, std::size_t{1000000}}) {
    const fs::path file = truncated_copy(dir / "learn0.pcd", bytes);
    const std::string message = error_of([&] { reader.read(file, cloud, labels); });
    EXPECT_NE(message.find("truncated"), std::string::npos) << bytes << ": " << message;
  }
}

TEST_F(TempDir, TruncatedAsciiCountsPoints) {
  pcl::PointCloud<pcl::PointXYZ> c(10, 1);
  const fs::path full = dir_ / "full_ascii.pcd";
  ASSERT_EQ(pcl::io::savePCDFileASCII(full.string(), c), 0);
  const std::string text = slurp(full);
  std::size_t cut = text.find("DATA ascii\n") + 11;
  for (int line = 0; line < 4; ++line) cut = text.find('\n', cut) + 1;
  const fs::path file = truncated_copy(full, cut);
  PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  const std::string message = error_of([&] { reader.read(file, cloud, labels); });
  EXPECT_NE(message.find("truncated ascii data: expected 10 points, found 4"), std::string::npos)
      << message;
}

TEST_F(TempDir, HeaderErrorsSayWhatIsWrong) {
  const std::string good =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n";
  auto error_for = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const fs::path file = dir_ / "bad.pcd";
    write_file(file, text);
    PcdReader reader;
    pcl::PointCloud<pcl::PointXYZ> cloud;
    std::vector<std::uint32_t> labels;
    return error_of([&] { reader.read(file, cloud, labels); });
  };
  EXPECT_NE(error_for("SIZE 4 4 4\n", "").find("no SIZE line"), std::string::npos);
  EXPECT_NE(error_for("TYPE F F F\n", "").find("no TYPE line"), std::string::npos);
  EXPECT_NE(error_for("FIELDS x y z\n", "").find("no FIELDS line"), std::string::npos);
  EXPECT_NE(error_for("HEIGHT 1\n", "").find("no HEIGHT line"), std::string::npos);
  EXPECT_NE(error_for("DATA ascii\n", "").find("unknown header line 10 '1 2 3'"), std::string::npos);
  EXPECT_NE(error_for("FIELDS x y z", "FIELDS x y w").find("no z field (FIELDS x y w)"),
            std::string::npos);
  EXPECT_NE(error_for("SIZE 4 4 4", "SIZE 4 4").find("3 FIELDS but 2 SIZE values"),
            std::string::npos);
  EXPECT_NE(error_for("TYPE F F F", "TYPE F F U").find("z must be TYPE F SIZE 4 COUNT 1"),
            std::string::npos);
  EXPECT_NE(error_for("POINTS 2", "POINTS 3").find("size mismatch: POINTS 3 but WIDTH 2 x HEIGHT 1"),
            std::string::npos);
  EXPECT_NE(error_for("WIDTH 2", "WIDTH two").find("needs one non-negative integer"),
            std::string::npos);
  EXPECT_NE(error_for("DATA ascii", "DATA binary_lz4").find("unknown format"), std::string::npos);
  EXPECT_NE(error_for("4 5 6\n", "4 555\n").find("line 12 has 2 values"), std::string::npos);
  EXPECT_NE(error_for("4 5 6\n", "4 x 6\n").find("not a number"), std::string::npos);
  EXPECT_NE(error_for("4 5 6\n", "4 5 6\n7 8 9\n").find("more points than POINTS 2"),
            std::string::npos);
  EXPECT_NE(error_for("HEIGHT 1\n", "HEIGHT 1\nBOGUS 1\n").find("unknown header line 8 'BOGUS 1'"),
            std::string::npos);
  EXPECT_NE(error_for("DATA ascii\n1 2 3\n4 5 6\n", "DATA asc").find("truncated header"),
            std::string::npos);

  const fs::path file = dir_ / "good.pcd";
  write_file(file, good);
  PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  ASSERT_NO_THROW(reader.read(file, cloud, labels));
  EXPECT_EQ(cloud[1].y, 5.0f);
}

TEST_F(TempDir, HugePointCountsAreDataErrorsNotAllocations) {
  const std::string header =
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 100000000\nHEIGHT 1\nPOINTS 100000000\n";
  PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  auto error_for = [&](const std::string& body) {
    write_file(dir_ / "huge.pcd", header + body);
    return error_of([&] { reader.read(dir_ / "huge.pcd", cloud, labels); });
  };
  EXPECT_NE(error_for("DATA binary\n0123456789ab").find("expected 1200000000 bytes after the header, found 12"),
            std::string::npos);
  EXPECT_NE(error_for("DATA ascii\n1 2 3\n").find("expected 100000000 points, found 1"),
            std::string::npos);
  std::string sizes(8, '\0');
  const std::uint32_t values[2] = {16, 1200000000u};
  std::memcpy(&sizes[0], values, 8);
  EXPECT_NE(error_for("DATA binary_compressed\n" + sizes + std::string(16, '\0'))
                .find("compressed size inconsistent: 16 compressed bytes cannot unpack"),
            std::string::npos);
}

TEST_F(TempDir, CorruptedFilesNeverCrash) {
  // Random byte damage to small files of every format: each read either succeeds or throws
  // plexus::Error; anything else (another exception, a crash) fails the test.
  pcl::PointCloud<pcl::PointXYZL> c(6, 5);
  for (std::size_t i = 0; i < c.size(); ++i) {
    c[i].x = 0.25f * i;
    c[i].y = 1.0f;
    c[i].z = -0.5f * (i % 7);
    c[i].label = i % 3;
  }
  ASSERT_EQ(pcl::io::savePCDFileASCII((dir_ / "a.pcd").string(), c), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinary((dir_ / "b.pcd").string(), c), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed((dir_ / "c.pcd").string(), c), 0);
  std::mt19937 rng(11);
  PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  int errors = 0, reads = 0;
  for (const char* name : {"a.pcd", "b.pcd", "c.pcd"}) {
    const std::string original = slurp(dir_ / name);
    for (int round = 0; round < 200; ++round) {
      std::string damaged = original;
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int k = 0; k < flips; ++k)
        damaged[rng() % damaged.size()] = static_cast<char>(rng() % 256);
      if (round % 10 == 0) damaged.resize(rng() % damaged.size());
      write_file(dir_ / "damaged.pcd", damaged);
      try {
        reader.read(dir_ / "damaged.pcd", cloud, labels);
        ++reads;
        EXPECT_EQ(cloud.size(), static_cast<std::size_t>(cloud.width) * cloud.height);
      } catch (const plexus::Error& e) {
        ++errors;
        EXPECT_NE(std::string(e.what()).find("damaged.pcd: "), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_GT(errors, 60);
  EXPECT_GT(reads, 10);
}

TEST_F(TempDir, MissingFileIsNamed) {
  PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  const fs::path file = dir_ / "absent.pcd";
  const std::string message = error_of([&] { reader.read(file, cloud, labels); });
  EXPECT_EQ(message, file.string() + ": no such file");
}

// Headers whose sizes cannot be the file's: each an error naming the file and the cause, found
// before anything of the claimed size is allocated (WIDTH 2^31 of binary data would be 24 GiB).
TEST_F(TempDir, AbsurdHeaderSizesAreErrorsNamingTheFile) {
  const fs::path file = dir_ / "absurd.pcd";
  PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  auto error_for = [&](const std::string& size_lines, const std::string& data) {
    write_file(file, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n" + size_lines + data);
    return error_of([&] { reader.read(file, cloud, labels); });
  };
  const std::string named = file.string() + ": ";
  EXPECT_EQ(error_for("WIDTH 2147483648\nHEIGHT 1\nPOINTS 2147483648\n", "DATA binary\n" +
                                                                         std::string(24, '\0')),
            named + "truncated binary data: expected 25769803776 bytes after the header, found 24");
  EXPECT_EQ(error_for("WIDTH 4294967296\nHEIGHT 1\nPOINTS 4294967296\n", "DATA ascii\n"),
            named + "bad header: WIDTH or HEIGHT beyond 2^32");
  EXPECT_EQ(error_for("WIDTH 65536\nHEIGHT 65536\nPOINTS 4294967296\n", "DATA ascii\n0 0 0\n"),
            named + "truncated ascii data: expected 4294967296 points, found 1");
  EXPECT_EQ(error_for("WIDTH 2\nHEIGHT 2\nPOINTS 5\n", "DATA ascii\n"),
            named + "size mismatch: POINTS 5 but WIDTH 2 x HEIGHT 2 = 4");
  write_file(file, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\n"
                   "POINTS 1\nDATA ascii\n0 0 0\n");
  EXPECT_EQ(error_of([&] { reader.read(file, cloud, labels); }),
            named + "bad header: 3 FIELDS but 2 COUNT values");
  // Compressed sizes past the end of the file: 2^32 - 1 compressed bytes claimed, 4 there.
  std::string sizes(8, '\0');
  const std::uint32_t claimed[2] = {0xffffffffu, 12u};
  std::memcpy(&sizes[0], claimed, 8);
  EXPECT_EQ(error_for("WIDTH 1\nHEIGHT 1\nPOINTS 1\n", "DATA binary_compressed\n" + sizes + "abcd"),
            named + "truncated binary_compressed data: expected 4294967295 compressed bytes "
                    "after the header, found 4");
}

// A FIFO blocked in open, /dev/zero was read forever.
TEST_F(TempDir, CloudsThatAreNotRegularFilesAreRefused) {
  const fs::path fifo = dir_ / "fifo.pcd";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  for (const fs::path& file : {fifo, fs::path("/dev/zero")})
    EXPECT_EQ(error_of([&] { reader.read(file, cloud, labels); }),
              file.string() + ": not a regular file (a FIFO, device, socket or folder)");
}

TEST_F(TempDir, InconsistentCompressedSizesAreErrors) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "mosd_learn");
  const std::string original = slurp(dir / "learn0.pcd");
  const std::size_t sizes_at = original.find("DATA binary_compressed\n") + 23;
  std::uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, original.data() + sizes_at, 4);
  std::memcpy(&uncompressed, original.data() + sizes_at + 4, 4);
  ASSERT_EQ(uncompressed, 307200u * 20u);
  PcdReader reader;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;

  std::string wrong_unpacked = original;
  const std::uint32_t smaller = uncompressed - 4;
  std::memcpy(&wrong_unpacked[sizes_at + 4], &smaller, 4);
  write_file(dir_ / "a.pcd", wrong_unpacked);
  std::string message = error_of([&] { reader.read(dir_ / "a.pcd", cloud, labels); });
  EXPECT_NE(message.find("compressed size inconsistent"), std::string::npos) << message;
  EXPECT_NE(message.find("6143996"), std::string::npos) << message;

  std::string short_stream = original;
  const std::uint32_t fewer = compressed - 1000;
  std::memcpy(&short_stream[sizes_at], &fewer, 4);
  write_file(dir_ / "b.pcd", short_stream);
  message = error_of([&] { reader.read(dir_ / "b.pcd", cloud, labels); });
  EXPECT_NE(message.find("compressed size inconsistent"), std::string::npos) << message;
}

// ---------------------------------------------------------------- the pose file

TEST_F(TempDir, PoseFileWithStampsInTumOrder) {
  const fs::path file = dir_ / "poses.txt";
  write_file(file,
             "# timestamp tx ty tz qx qy qz qw\n"
             "10.0 1 2 3 0 0 0 1\n"
             "\n"
             "10.5 0 0 0 0.7071068 0 0 0.7071068\n");
  const auto poses = plexus::sources::read_pose_file(file);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(*poses[0].stamp, 10.0);
  EXPECT_EQ(*poses[1].stamp, 10.5);
  EXPECT_EQ(poses[1].line, 4);
  EXPECT_TRUE(poses[0].world_from_camera.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  // qx = qw = sqrt(1/2): +90 degrees about x, so camera y maps to world z. Reading the columns
  // as (qw qx qy qz) would give a rotation about z instead.
  const Eigen::Vector3d y_in_world = poses[1].world_from_camera.linear() * Eigen::Vector3d::UnitY();
  EXPECT_TRUE(y_in_world.isApprox(Eigen::Vector3d::UnitZ(), 1e-6)) << y_in_world.transpose();
}

TEST_F(TempDir, PoseFileWithoutStamps) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "slambook_rgbd");
  const auto poses = plexus::sources::read_pose_file(dir / "pose.txt");
  ASSERT_EQ(poses.size(), 5u);
  for (const auto& p : poses) EXPECT_FALSE(p.stamp.has_value());
  EXPECT_TRUE(poses[0].world_from_camera.translation().isApprox(
      Eigen::Vector3d(-0.228993, 0.00645704, 0.0287837)));
  const Eigen::Quaterniond q(poses[0].world_from_camera.linear());
  EXPECT_NEAR(q.w(), 0.993042, 1e-5);
  EXPECT_NEAR(q.y(), -0.113131, 1e-5);
}

TEST_F(TempDir, PoseFileErrorsNameTheLine) {
  const fs::path file = dir_ / "poses.txt";
  auto error_for = [&](const std::string& text) {
    write_file(file, text);
    return error_of([&] { plexus::sources::read_pose_file(file); });
  };
  const std::string ok = "1 0 0 0 0 0 0 1\n";
  EXPECT_NE(error_for(ok + "# c\n2 0 0 0 0 0 1\n").find(file.string() + ":3: malformed pose line: 7 columns, but line 1 has 8"),
            std::string::npos);
  EXPECT_NE(error_for(ok + "2 0 0 zero 0 0 0 1\n").find(":2: malformed pose line: column 4 'zero'"),
            std::string::npos);
  EXPECT_NE(error_for(ok + "2 0 0\n").find(":2: malformed pose line: 3 columns"), std::string::npos);
  EXPECT_NE(error_for(ok + "2 0 nan 0 0 0 0 1\n").find(":2: pose line holds a NaN"), std::string::npos);
  EXPECT_NE(error_for(ok + "2 0 0 0 0 0 0 2\n").find(":2: quaternion (qx qy qz qw) = (0 0 0 2) has norm 2"),
            std::string::npos);
  write_file(file, "# only a comment\n\n");
  EXPECT_TRUE(plexus::sources::read_pose_file(file).empty());
  const std::string missing = error_of([&] { plexus::sources::read_pose_file(dir_ / "absent.txt"); });
  EXPECT_NE(missing.find("absent.txt': no such file"), std::string::npos) << missing;
}

// Finite poses that are no camera's: each a "FILE:LINE:" error, never a pose whose points
// become NaN voxels downstream (a 3e38 translation did).
TEST_F(TempDir, PoseFileRefusesBrokenPoses) {
  const fs::path file = dir_ / "poses.txt";
  auto error_for = [&](const std::string& text) {
    write_file(file, text);
    return error_of([&] { plexus::sources::read_pose_file(file); });
  };
  const std::string ok = "1 0 0 0 0 0 0 1\n";
  const std::string far = error_for(ok + "2 3e38 0 0 0 0 0 1\n");
  EXPECT_NE(far.find(file.string() + ":2: translation (tx ty tz) (3e38 0 0) is beyond 1000000 m"),
            std::string::npos) << far;
  EXPECT_NE(error_for("0 0 -1000001 0 0 0 1\n").find(":1: translation (tx ty tz) (0 0 -1000001)"),
            std::string::npos);
  write_file(file, "0 0 -999999 0 0 0 1\n");  // within the bound: read as written
  EXPECT_EQ(plexus::sources::read_pose_file(file).at(0).world_from_camera.translation().z(), -999999);
  EXPECT_NE(error_for(ok + "2 0 0 0 0 0 0 0\n").find(":2: quaternion (qx qy qz qw) = (0 0 0 0) has norm 0"),
            std::string::npos);
  // The norm of (1e200, 0, 0, 0) overflows to inf: still refused.
  EXPECT_NE(error_for("0 0 0 1e200 0 0 0\n").find(":1: quaternion"), std::string::npos);
  const std::string long_line = error_for(ok + "2 0 0 0 0 0 0 1" + std::string(5000, ' ') + "\n");
  EXPECT_NE(long_line.find(file.string() + ":2: a line of 5015 bytes, longer than the 4096"),
            std::string::npos) << long_line;
}

TEST_F(TempDir, PoseFileNormalisesSmallQuaternionDeviations) {
  const fs::path file = dir_ / "poses.txt";
  write_file(file, "0 0 0 0 0 0 1.0004\n");
  const auto poses = plexus::sources::read_pose_file(file);
  ASSERT_EQ(poses.size(), 1u);
  plexus::Pose pose;
  pose.world_from_sensor = poses[0].world_from_camera;
  EXPECT_NO_THROW(plexus::require_valid(pose, "test", 1e-12));
}

// ---------------------------------------------------------------- the file list

// A folder plays its *.pcd files in byte order of their names (plexus/file_glob.hpp); hidden
// files (a sink's temporary among them), other extensions and folders are left out.
TEST_F(TempDir, AFolderPlaysItsPcdFilesInByteOrderAndNothingElse) {
  write_tagged("c9.pcd", 3);
  write_tagged("b.pcd", 1);
  write_tagged("c10.pcd", 2);
  write_tagged(".hidden.pcd", 7);
  write_tagged(".frame_000004.tmp.pcd", 8);
  write_file(dir_ / "notes.txt", "not a cloud");
  fs::create_directory(dir_ / "folder.pcd");
  StageHarness source("pcd_sequence", params());
  for (float id : {1.0f, 2.0f, 3.0f}) {
    source.run();
    ASSERT_FALSE(source.ended()) << "file " << id;
    EXPECT_EQ(source.output<plexus::Cloud>("cloud")->points[0].x, id);
  }
  source.run();
  EXPECT_TRUE(source.ended()) << "three PCD files, nothing else";
}

// ---------------------------------------------------------------- the stage, through StageHarness

TEST_F(TempDir, SourcePlaysFilesInNameOrderThenEnds) {
  write_tagged("frame_b.pcd", 2);
  write_tagged("frame_a.pcd", 1);
  write_tagged("frame_c.pcd", 3);
  write_file(dir_ / "notes.txt", "not a cloud");
  StageHarness source("pcd_sequence", params());
  for (float id : {1.0f, 2.0f, 3.0f}) {
    source.run();
    ASSERT_FALSE(source.ended());
    const auto cloud = source.output<plexus::Cloud>("cloud");
    EXPECT_EQ(cloud->points[0].x, id);
    EXPECT_EQ(cloud->frame_id, "camera");
    EXPECT_FALSE(source.has_output("pose"));
    EXPECT_FALSE(source.has_output("labels"));
  }
  source.run();
  EXPECT_TRUE(source.ended());
  EXPECT_FALSE(source.has_output("cloud"));
  source.run();
  EXPECT_TRUE(source.ended());
}

TEST_F(TempDir, SourceLoopsAroundWithGrowingStamps) {
  write_tagged("0.pcd", 10);
  write_tagged("1.pcd", 11);
  StageHarness source("pcd_sequence", params("loop: true"));
  const std::vector<float> ids{10, 11, 10, 11, 10};
  for (std::size_t i = 0; i < ids.size(); ++i) {
    source.run();
    ASSERT_FALSE(source.ended()) << i;
    const auto cloud = source.output<plexus::Cloud>("cloud");
    EXPECT_EQ(cloud->points[0].x, ids[i]) << i;
    EXPECT_EQ(cloud->stamp, static_cast<double>(i) / 30.0) << i;
  }
  EXPECT_EQ(source.results().counters().at("frames"), 5);
}

TEST_F(TempDir, SourceStampsFollowRate) {
  write_tagged("0.pcd", 0);
  write_tagged("1.pcd", 1);
  StageHarness source("pcd_sequence", params("rate_hz: 200"));
  source.run();
  EXPECT_EQ(source.output<plexus::Cloud>("cloud")->stamp, 0.0);
  source.run();
  EXPECT_EQ(source.output<plexus::Cloud>("cloud")->stamp, 1.0 / 200.0);
}

TEST_F(TempDir, SourcePosesWithStamps) {
  write_tagged("a.pcd", 0);
  write_tagged("b.pcd", 1);
  write_tagged("c.pcd", 2);
  write_file(dir_ / "poses.txt",
             "# stamp tx ty tz qx qy qz qw\n"
             "10.0 1 2 3 0 0 0 1\n"
             "10.5 0 0 0 0.7071068 0 0 0.7071068\n"
             "11.0 0 0 0 0 0 0 1\n"
             "11.5 0 0 0 0 0 0 1\n");  // more poses than files: the first three are used
  StageHarness source("pcd_sequence",
                      params("poses: '" + (dir_ / "poses.txt").string() + "', loop: true"));
  const std::vector<double> stamps{10.0, 10.5, 11.0, 11.5, 12.0};
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    source.run();
    const auto pose = source.output<plexus::Pose>("pose");
    const auto cloud = source.output<plexus::Cloud>("cloud");
    EXPECT_EQ(pose->stamp, stamps[i]) << i;
    EXPECT_EQ(cloud->stamp, stamps[i]) << i;
    EXPECT_EQ(pose->frame_id, plexus::kWorldFrame);
    EXPECT_EQ(pose->sensor_frame_id, "camera");
    EXPECT_NO_THROW(plexus::require_valid(*pose, "test"));
    if (i == 0) {
      EXPECT_TRUE(pose->world_from_sensor.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
    }
    if (i == 1) {
      const Eigen::Vector3d y = pose->world_from_sensor.linear() * Eigen::Vector3d::UnitY();
      EXPECT_TRUE(y.isApprox(Eigen::Vector3d::UnitZ(), 1e-6)) << y.transpose();
    }
  }
}

TEST_F(TempDir, SourcePosesWithoutStamps) {
  write_tagged("a.pcd", 0);
  write_tagged("b.pcd", 1);
  write_file(dir_ / "poses.txt", "1 0 0 0 0 0 1\n0 1 0 0 0 0 1\n");
  StageHarness source("pcd_sequence", params("poses: '" + (dir_ / "poses.txt").string() + "'"));
  source.run();
  EXPECT_EQ(source.output<plexus::Pose>("pose")->stamp, 0.0);
  EXPECT_TRUE(source.output<plexus::Pose>("pose")->world_from_sensor.translation().isApprox(
      Eigen::Vector3d(1, 0, 0)));
  source.run();
  EXPECT_EQ(source.output<plexus::Pose>("pose")->stamp, 1.0 / 30.0);
  EXPECT_TRUE(source.output<plexus::Pose>("pose")->world_from_sensor.translation().isApprox(
      Eigen::Vector3d(0, 1, 0)));
}

TEST_F(TempDir, SourceRefusesTooFewPoses) {
  write_tagged("a.pcd", 0);
  write_tagged("b.pcd", 1);
  write_tagged("c.pcd", 2);
  write_file(dir_ / "poses.txt", "0 0 0 0 0 0 1\n0 0 0 0 0 0 1\n");
  try {
    StageHarness source("pcd_sequence", params("poses: '" + (dir_ / "poses.txt").string() + "'"));
    ADD_FAILURE() << "configured with too few poses";
  } catch (const plexus::ParamError& e) {
    EXPECT_EQ(e.param(), "poses");
    EXPECT_NE(std::string(e.what()).find("has 2 poses but path matches 3 PCD files"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(TempDir, SourceReportsBadPoseFileOnPosesParam) {
  write_tagged("a.pcd", 0);
  write_file(dir_ / "poses.txt", "0 0 0 0 0 0 3\n");
  try {
    StageHarness source("pcd_sequence", params("poses: '" + (dir_ / "poses.txt").string() + "'"));
    ADD_FAILURE() << "configured with a non-unit quaternion";
  } catch (const plexus::ParamError& e) {
    EXPECT_EQ(e.param(), "poses");
    EXPECT_NE(std::string(e.what()).find("poses.txt:1: quaternion"), std::string::npos) << e.what();
  }
}

TEST_F(TempDir, SourceRefusesEmptyGlob) {
  write_tagged("a.pcd", 0);
  const fs::path pattern = dir_ / "learn*.pcd";
  try {
    StageHarness source("pcd_sequence", "{path: '" + pattern.string() + "'}");
    ADD_FAILURE() << "configured with a glob matching nothing";
  } catch (const plexus::ParamError& e) {
    EXPECT_EQ(e.param(), "path");
    EXPECT_EQ(std::string(e.what()), "no file matches '" + pattern.string() + "'");
  }
  // A missing folder is refused by validation, before the stage is made.
  try {
    StageHarness source("pcd_sequence", "{path: '" + (dir_ / "absent" / "*.pcd").string() + "'}");
    ADD_FAILURE() << "configured with a missing folder";
  } catch (const plexus::PipelineError& e) {
    EXPECT_NE(std::string(e.what()).find("parameter 'path': no such folder '" +
                                         (dir_ / "absent").string() + "'"),
              std::string::npos) << e.what();
  }
}

TEST_F(TempDir, SourceNamesABrokenFileAndMovesOn) {
  write_tagged("a.pcd", 0);
  write_file(dir_ / "b.pcd", "VERSION 0.7\nFIELDS x y z\n");
  write_tagged("c.pcd", 2);
  StageHarness source("pcd_sequence", params());
  source.run();
  const std::string message = error_of([&] { source.run(); });
  EXPECT_NE(message.find((dir_ / "b.pcd").string() + ": truncated header"),
            std::string::npos)
      << message;
  source.run();
  EXPECT_EQ(source.output<plexus::Cloud>("cloud")->points[0].x, 2.0f);
}

TEST(PcdSequenceSource, MosdHasLabelsAlignedWithTheCloud) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "mosd_learn");
  StageHarness source("pcd_sequence", "{path: '" + (dir / "learn0.pcd").string() + "'}");
  source.run();
  const auto cloud = source.output<plexus::Cloud>("cloud");
  const auto labels = source.output<plexus::Labels>("labels");
  EXPECT_EQ(cloud->points.width, 640u);
  EXPECT_EQ(cloud->points.height, 480u);
  EXPECT_TRUE(cloud->organized());
  EXPECT_EQ(labels->values.size(), cloud->size());
  EXPECT_EQ(labels->frame_id, "camera");
  EXPECT_EQ(labels->stamp, cloud->stamp);
  source.run();
  EXPECT_TRUE(source.ended());
}

TEST(PcdSequenceSource, LolaFolderHasNoLabelsAndKeepsNan) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "lola_recording");
  StageHarness source("pcd_sequence", "{path: '" + dir.string() + "'}");
  for (int i = 0; i < 4; ++i) {
    source.run();
    ASSERT_FALSE(source.ended()) << i;
    EXPECT_FALSE(source.has_output("labels"));
    const auto cloud = source.output<plexus::Cloud>("cloud");
    EXPECT_EQ(cloud->points.width, 640u);
    EXPECT_EQ(cloud->points.height, 480u);
    EXPECT_FALSE(cloud->points.is_dense);
    EXPECT_TRUE(std::isnan(cloud->points[0].x)) << "the top-left pixel has no return";
  }
  source.run();
  EXPECT_TRUE(source.ended());
}

TEST(PcdSequenceSource, GlobSelectsMosdFilesInLexicographicOrder) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "mosd_learn");
  std::vector<std::string> names;
  for (const auto& f : plexus::list_files(dir / "learn1*.pcd", "path"))
    names.push_back(f.filename().string());
  EXPECT_EQ(names, (std::vector<std::string>{"learn10.pcd", "learn17.pcd"}));
}

// ---------------------------------------------------------------- lepp3 recordings

// Lola's head camera as params.txt writes it: R maps world axes into camera axes, 3 decimals.
constexpr const char* kLolaR = "0 -1 0 -0.836 -0.032 -0.548 0.548 0.036 -0.837";
constexpr const char* kLepp3Header =
    "# t_wr_cl[0],\tt_wr_cl[1],\tt_wr_cl[2],\tR_wr_cl[0][0], ...,\tframe_num,\tstamp\n";

double orthonormality_error(const Eigen::Matrix3d& r) {
  return (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
}

TEST_F(TempDir, Lepp3PosesMatchFramesByNumberTransposedAndOrthonormal) {
  write_tagged("cloud_0000.pcd", 0);
  write_tagged("cloud_0001.pcd", 1);
  write_tagged("cloud_0002.pcd", 2);
  // Rows out of order, an extra row beyond the files (ignored), all stamps 1.
  write_file(dir_ / "params.txt", std::string(kLepp3Header) + lepp3_row("0 0 1.2", kLolaR, 2) +
                                      lepp3_row("0 0 1.0", kLolaR, 0) +
                                      lepp3_row("0 0 1.1", kLolaR, 1) +
                                      lepp3_row("0 0 9.9", kLolaR, 7));
  StageHarness source("pcd_sequence", params("format: lepp3, loop: true"));
  for (int i = 0; i < 7; ++i) {
    source.run();
    ASSERT_FALSE(source.ended()) << i;
    const auto cloud = source.output<plexus::Cloud>("cloud");
    const auto pose = source.output<plexus::Pose>("pose");
    ASSERT_TRUE(pose) << i;
    const int file = i % 3;
    EXPECT_EQ(cloud->points[0].x, static_cast<float>(file));
    EXPECT_DOUBLE_EQ(pose->world_from_sensor.translation().z(), 1.0 + 0.1 * file) << i;
    EXPECT_EQ(pose->frame_id, plexus::kWorldFrame);
    EXPECT_EQ(pose->sensor_frame_id, "camera");
    // Stamps from the frame count (the file's stamps are all 1), growing across laps.
    EXPECT_EQ(pose->stamp, i / 30.0) << i;
    EXPECT_EQ(cloud->stamp, pose->stamp);
    const Eigen::Matrix3d rotation = pose->world_from_sensor.linear();
    EXPECT_LT(orthonormality_error(rotation), 1e-9);
    EXPECT_NEAR(rotation.determinant(), 1.0, 1e-9);
    // Transposed: the optical axis (camera z) points forward and down in the world, the
    // camera's x (right) is the world's −y.
    const Eigen::Vector3d forward = rotation * Eigen::Vector3d::UnitZ();
    EXPECT_TRUE(forward.isApprox(Eigen::Vector3d(0.548, 0.036, -0.837), 0.05)) << forward.transpose();
    EXPECT_TRUE((rotation * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY(), 0.05));
  }
}

TEST_F(TempDir, Lepp3OdometryMovesTheCameraAsLepp3Does) {
  write_tagged("cloud_0000.pcd", 0);
  // A level camera looking along world x (R exact), 1 m up; stance-foot odometry
  // (0.5, 0.2, 0) and phi_z_odo 0.3 rad: world = Rz(0.3)ᵀ (Rᵀ p + t + t_odo).
  write_file(dir_ / "params.txt", "0 0 1\t0 -1 0 0 0 -1 1 0 0\t0.5 0.2 0\t0.3\t1\t0\t1\n");
  StageHarness source("pcd_sequence", params("format: lepp3"));
  source.run();
  const auto pose = source.output<plexus::Pose>("pose");
  ASSERT_TRUE(pose);
  Eigen::Matrix3d r;
  r << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  const Eigen::Matrix3d yaw_back = Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, -0.2, 2.0)}) {
    const Eigen::Vector3d expected = yaw_back * (r.transpose() * p + Eigen::Vector3d(0, 0, 1) +
                                                 Eigen::Vector3d(0.5, 0.2, 0));
    EXPECT_TRUE((pose->world_from_sensor * p).isApprox(expected, 1e-12))
        << (pose->world_from_sensor * p).transpose() << " vs " << expected.transpose();
  }
}

TEST_F(TempDir, Lepp3RefusesPosesTogether) {
  write_tagged("cloud_0000.pcd", 0);
  write_file(dir_ / "params.txt", lepp3_row("0 0 1", kLolaR, 0));
  write_file(dir_ / "poses.txt", "0 0 0 0 0 0 1\n");
  // The contract's check refuses the pair before the stage is made.
  try {
    StageHarness source("pcd_sequence", params("format: lepp3, poses: '" +
                                               (dir_ / "poses.txt").string() + "'"));
    ADD_FAILURE() << "configured with format lepp3 and poses";
  } catch (const plexus::PipelineError& e) {
    EXPECT_NE(std::string(e.what()).find("parameter 'poses' = " + (dir_ / "poses.txt").string() +
                                         ": format: lepp3 takes the poses from params.txt"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(TempDir, Lepp3ParamsErrorsAreOnFormatAndSayWhatIsWrong) {
  write_tagged("cloud_0000.pcd", 0);
  write_tagged("cloud_0001.pcd", 1);
  write_tagged("cloud_0002.pcd", 2);
  const auto message_for = [&](const std::string& params_txt) -> std::string {
    if (params_txt.empty())
      fs::remove(dir_ / "params.txt");
    else
      write_file(dir_ / "params.txt", params_txt);
    try {
      StageHarness source("pcd_sequence", params("format: lepp3"));
    } catch (const plexus::ParamError& e) {
      EXPECT_EQ(e.param(), "format");
      return e.what();
    }
    ADD_FAILURE() << "configured with params.txt:\n" << params_txt;
    return {};
  };
  const std::string file = (dir_ / "params.txt").string();
  const std::string rows01 = lepp3_row("0 0 1", kLolaR, 0) + lepp3_row("0 0 1", kLolaR, 1);
  EXPECT_NE(message_for("").find(file + "': no such file (format: lepp3 reads the poses from "
                                        "params.txt beside the clouds)"),
            std::string::npos);
  EXPECT_NE(message_for(std::string(kLepp3Header) + rows01)
                .find(file + " has 2 rows but none with frame_num 2, the pose of cloud_0002.pcd"),
            std::string::npos);
  EXPECT_NE(message_for(rows01 + "0 0 1 0 -1 0 -0.836 -0.032 -0.548 0.548 0.036 -0.837 0 0 0 0 0 2\n")
                .find(file + ":3: malformed lepp3 row: 18 columns, expected 19"),
            std::string::npos);
  EXPECT_NE(message_for(rows01 + lepp3_row("0 0 x", kLolaR, 2)).find(file + ":3: malformed lepp3 row: column 3 'x'"),
            std::string::npos);
  EXPECT_NE(message_for(rows01 + lepp3_row("0 0 nan", kLolaR, 2)).find("NaN or infinite value in column 3"),
            std::string::npos);
  EXPECT_NE(message_for(rows01 + lepp3_row("0 0 1", kLolaR, 1)).find(file + ":3: frame_num 1 repeats line 2"),
            std::string::npos);
  const std::string half_frame = rows01 + "0 0 1 " + kLolaR + " 0 0 0 0 0 2.5 1\n";
  EXPECT_NE(message_for(half_frame).find(file + ":3: frame_num (column 18) '2.5' is not a non-negative integer"),
            std::string::npos);
  EXPECT_NE(message_for(rows01 + lepp3_row("0 0 1", "1 0 0 0 1 0 0 0 -1", 2))
                .find(file + ":3: rotation R has determinant -1"),
            std::string::npos);
  EXPECT_NE(message_for(rows01 + lepp3_row("0 0 1", "0.8 0 0 0 0.8 0 0 0 0.8", 2))
                .find(file + ":3: rotation R is 0.2"),
            std::string::npos);
  EXPECT_NE(message_for(rows01 + lepp3_row("3e38 0 1", kLolaR, 2))
                .find(file + ":3: camera translation t (3e38 0 1) is beyond 1000000 m"),
            std::string::npos);
  EXPECT_NE(message_for(rows01 + "0 0 1 " + kLolaR + " 0 -2e6 0 0 0 2 1\n")
                .find(file + ":3: stance-foot odometry t_stance_odo (0 -2e6 0) is beyond"),
            std::string::npos);
  // Entries whose determinant overflows to inf: refused, not orthonormalised into NaN.
  EXPECT_NE(message_for(rows01 + lepp3_row("0 0 1", "1e300 1e300 0 -1e300 1e300 0 0 0 1e300", 2))
                .find(file + ":3: rotation R"),
            std::string::npos);
}

// A params.txt beside the clouds is no pipeline parameter, so nothing checked it before it
// was opened: a FIFO there blocked in open, /dev/zero was read forever.
TEST_F(TempDir, PoseFilesThatAreNotRegularFilesAreRefused) {
  const fs::path fifo = dir_ / "fifo.txt";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const fs::path& file : {fifo, fs::path("/dev/zero")}) {
    const std::string kind = file == fifo ? "is a FIFO" : "is a character device";
    EXPECT_NE(error_of([&] { plexus::sources::read_pose_file(file); }).find(kind), std::string::npos);
    EXPECT_NE(error_of([&] { plexus::sources::read_lepp3_params(file); }).find(kind),
              std::string::npos);
  }
  write_tagged("cloud_0000.pcd", 0);
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo((dir_ / "params.txt").c_str(), 0600), 0);
  try {
    StageHarness source("pcd_sequence", params("format: lepp3"));
    ADD_FAILURE() << "configured with a FIFO for params.txt";
  } catch (const plexus::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("params.txt' is a FIFO, not a regular file"),
              std::string::npos) << e.what();
  }
}

// A RANSAC plane (1.5 cm threshold, PCL's fixed seed: repeatable) through the world-frame
// points with x and z in the given ranges, refined by least squares on its inliers.
struct PlatformFit {
  std::size_t slice_points = 0, inliers = 0;
  double tilt_deg = 90.0;            // between the normal and +z
  double height = 0.0;               // the plane's z at its inliers' centroid
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};
PlatformFit fit_platform(const plexus::Cloud& cloud, const plexus::Pose& pose, double x_min,
                         double x_max, double z_min, double z_max) {
  auto slice = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : cloud.points) {
    if (!std::isfinite(p.x)) continue;
    const Eigen::Vector3d w = pose.world_from_sensor * Eigen::Vector3d(p.x, p.y, p.z);
    if (w.x() >= x_min && w.x() <= x_max && w.z() >= z_min && w.z() <= z_max)
      slice->push_back(pcl::PointXYZ(static_cast<float>(w.x()), static_cast<float>(w.y()),
                                     static_cast<float>(w.z())));
  }
  PlatformFit fit;
  fit.slice_points = slice->size();
  if (slice->size() < 100) return fit;
  auto model = std::make_shared<pcl::SampleConsensusModelPlane<pcl::PointXYZ>>(slice);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, 0.015);
  if (!ransac.computeModel()) return fit;
  std::vector<int> inliers;
  ransac.getInliers(inliers);
  Eigen::VectorXf coefficients, refined;
  ransac.getModelCoefficients(coefficients);
  model->optimizeModelCoefficients(inliers, coefficients, refined);
  // a x + b y + c z + d = 0 with a unit normal pointing up.
  Eigen::Vector4d plane = refined.cast<double>() / refined.head<3>().cast<double>().norm();
  if (plane[2] < 0) plane = -plane;
  fit.inliers = inliers.size();
  fit.tilt_deg = std::acos(std::min(1.0, plane[2])) * 180.0 / M_PI;
  for (int i : inliers) fit.centroid += slice->points[i].getVector3fMap().cast<double>();
  fit.centroid /= static_cast<double>(inliers.size());
  fit.height = -(plane[0] * fit.centroid.x() + plane[1] * fit.centroid.y() + plane[3]) / plane[2];
  return fit;
}

// The real recording moved into the world by its lepp3 poses: the camera 1.78 m up, and the
// walking platform within 3° of horizontal (shared/data/README.md). Its height: the world
// origin is on the ground where the robot stands (seed 000, IV-A), so the platform just in front
// of the feet (x 0.3–0.9 m) is at z ≈ 0. README.md says "z ≈ 0.03 m"; the data do not bear that
// out with lepp3's transform (nor with the raw or otherwise orthonormalised Rᵀ): the plane
// through x 0.7–2.5 m lies at z −0.017…−0.019 m at its centroid (x ≈ 1.2 m), tilted 1.5–2.4°
// down ahead (the recorded pitch is about 2° off), so only its tilt is checked there.
TEST(PcdSequenceSource, Lepp3LolaPlatformIsHorizontalUnderTheCamera) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "lola_recording");
  StageHarness source("pcd_sequence", "{path: '" + dir.string() + "', format: lepp3}");
  for (int frame = 0; frame < 4; ++frame) {
    source.run();
    ASSERT_FALSE(source.ended()) << frame;
    const auto cloud = source.output<plexus::Cloud>("cloud");
    const auto pose = source.output<plexus::Pose>("pose");
    ASSERT_TRUE(pose);
    EXPECT_EQ(pose->stamp, frame / 30.0);
    const Eigen::Matrix3d rotation = pose->world_from_sensor.linear();
    EXPECT_LT(orthonormality_error(rotation), 1e-9);
    EXPECT_NEAR(rotation.determinant(), 1.0, 1e-9);
    EXPECT_TRUE(pose->world_from_sensor.translation().isApprox(Eigen::Vector3d(0, 0, 1.78)));
    EXPECT_NO_THROW(plexus::require_valid(*pose, "test", 1e-9));

    const PlatformFit ahead = fit_platform(*cloud, *pose, 0.7, 2.5, -0.05, 0.1);
    ASSERT_GT(ahead.slice_points, 10000u) << frame;
    EXPECT_GT(ahead.inliers, ahead.slice_points / 2) << "the platform dominates the slice";
    EXPECT_LT(ahead.tilt_deg, 3.0) << frame;
    EXPECT_NEAR(ahead.height, -0.018, 0.015) << frame;  // measured, see above

    const PlatformFit near = fit_platform(*cloud, *pose, 0.3, 0.9, -0.05, 0.1);
    ASSERT_GT(near.slice_points, 10000u) << frame;
    EXPECT_GT(near.inliers, near.slice_points / 2);
    EXPECT_LT(near.tilt_deg, 3.0) << frame;
    EXPECT_NEAR(near.height, 0.0, 0.015) << frame;
    std::printf("lola frame %d: plane x 0.7-2.5 m: %zu of %zu points, tilt %.2f deg, z %.4f m at "
                "(%.2f, %.2f); plane x 0.3-0.9 m: tilt %.2f deg, z %.4f m at (%.2f, %.2f)\n",
                frame, ahead.inliers, ahead.slice_points, ahead.tilt_deg, ahead.height,
                ahead.centroid.x(), ahead.centroid.y(), near.tilt_deg, near.height,
                near.centroid.x(), near.centroid.y());
  }
  source.run();
  EXPECT_TRUE(source.ended());
}

}  // namespace
}  // namespace plexus::sources
