// openni2_test.cpp — the openni2 source run through StageHarness: the kinect_oni recording
// played end to end, and the configuration errors (missing file, unknown device, uri + file).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include <OpenNI.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "openni2.hpp"
#include "played_file.hpp"
#include "plexus/diagnostics.hpp"
#include "plexus/error.hpp"
#include "plexus/testing/gtest.hpp"
#include "plexus/types/images.hpp"

using plexus::testing::StageHarness;

namespace plexus::sources {
namespace {

// The recording's frame count (shared/data/README.md); it holds colour for every frame.
constexpr int kRecordingFrames = 12;
// fx = 640 / (2 tan(hfov / 2)) with the recording's hfov 1.014469 rad (vfov 0.789809 gives the
// same fy at 480 rows).
constexpr double kRecordingFocal = 575.816;
// Every test runs under an alarm: if OpenNI2 ever blocks (a read with no frame, a device
// probe), SIGALRM kills the test binary instead of hanging the suite.
constexpr unsigned kTestDeadlineSeconds = 60;

class OpenNI2Test : public ::testing::Test {
 protected:
  void SetUp() override { ::alarm(kTestDeadlineSeconds); }
  void TearDown() override { ::alarm(0); }
};

std::string file_params(const std::filesystem::path& file, const std::string& extra = "") {
  return "{file: '" + file.string() + "'" + extra + "}";
}

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

double median_nonzero_metres(const plexus::DepthImage& d) {
  std::vector<std::uint16_t> values;
  for (int v = 0; v < d.depth.rows; ++v)
    for (int u = 0; u < d.depth.cols; ++u)
      if (const auto z = d.depth.at<std::uint16_t>(v, u); z != 0) values.push_back(z);
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2] / d.depth_scale;
}


TEST(OpenNI2DepthMode, ParsesWidthHeightFps) {
  const auto m = plexus::sources::parse_depth_mode("320x240@60");
  EXPECT_EQ(m.width, 320);
  EXPECT_EQ(m.height, 240);
  EXPECT_EQ(m.fps, 60);
  EXPECT_THROW(plexus::sources::parse_depth_mode("640x480"), plexus::ParamError);
  EXPECT_THROW(plexus::sources::parse_depth_mode("0x480@30"), plexus::ParamError);
}

TEST_F(OpenNI2Test, PlaysKinectRecordingOnceThenEnds) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "kinect_oni");
  StageHarness camera("openni2", file_params(dir / "test.oni"));
  double last_stamp = -1.0;
  int color_frames = 0;
  for (int i = 0; i < kRecordingFrames; ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    camera.run();
    ASSERT_FALSE(camera.ended());
    ASSERT_TRUE(camera.has_output("depth"));
    const auto depth = camera.output<plexus::DepthImage>("depth");
    EXPECT_EQ(depth->depth.type(), CV_16UC1);
    EXPECT_EQ(depth->depth.cols, 640);
    EXPECT_EQ(depth->depth.rows, 480);
    EXPECT_EQ(depth->depth_scale, 1000.0);
    EXPECT_EQ(depth->frame_id, "camera");
    const double median = median_nonzero_metres(*depth);
    EXPECT_GT(median, 0.5);
    EXPECT_LT(median, 5.0);
    EXPECT_NEAR(depth->intrinsics.fx, kRecordingFocal, 0.01);
    EXPECT_NEAR(depth->intrinsics.fy, kRecordingFocal, 0.01);
    EXPECT_DOUBLE_EQ(depth->intrinsics.cx, 319.5);
    EXPECT_DOUBLE_EQ(depth->intrinsics.cy, 239.5);
    EXPECT_GT(depth->stamp, last_stamp);
    last_stamp = depth->stamp;
    ASSERT_TRUE(camera.has_output("color"));
    const auto color = camera.output<plexus::ColorImage>("color");
    EXPECT_EQ(color->image.type(), CV_8UC3);
    EXPECT_EQ(color->image.cols, 640);
    EXPECT_EQ(color->image.rows, 480);
    // The file stores no colour field of view: the depth stream's stands in.
    EXPECT_NEAR(color->intrinsics.fx, kRecordingFocal, 0.01);
    EXPECT_NEAR(color->stamp, depth->stamp, 0.02);  // matched: same tick, within a frame
    ++color_frames;
  }
  camera.run();
  EXPECT_TRUE(camera.ended());
  EXPECT_FALSE(camera.has_output("depth"));
  camera.finish();
  EXPECT_EQ(color_frames, kRecordingFrames);
}

TEST_F(OpenNI2Test, ColorOffGivesDepthOnly) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "kinect_oni");
  StageHarness camera("openni2", file_params(dir / "test.oni", ", color: false"));
  camera.run();
  EXPECT_TRUE(camera.has_output("depth"));
  EXPECT_FALSE(camera.has_output("color"));
}

// The first frames equal what OpenNI2 itself reads from the file: depth unchanged, colour with
// R and B swapped (RGB888 -> BGR).
TEST_F(OpenNI2Test, FirstFrameMatchesOpenNIDirectRead) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "kinect_oni");
  const std::string file = (dir / "test.oni").string();
  StageHarness camera("openni2", file_params(dir / "test.oni"));
  camera.run();
  const auto depth = camera.output<plexus::DepthImage>("depth");
  const auto color = camera.output<plexus::ColorImage>("color");
  // OpenNI2 shares one playback per file within a process: close the stage's before reading.
  camera.finish();

  plexus::sources::PlayedFile played(file);
  openni::VideoStream* depth_stream = played.add_stream(openni::SENSOR_DEPTH);
  openni::VideoStream* color_stream = played.add_stream(openni::SENSOR_COLOR);
  ASSERT_NE(depth_stream, nullptr);
  ASSERT_NE(color_stream, nullptr);
  ASSERT_EQ(depth_stream->start(), openni::STATUS_OK);
  ASSERT_EQ(color_stream->start(), openni::STATUS_OK);
  openni::VideoFrameRef raw_depth, raw_color;
  ASSERT_EQ(depth_stream->readFrame(&raw_depth), openni::STATUS_OK);
  ASSERT_EQ(color_stream->readFrame(&raw_color), openni::STATUS_OK);
  const cv::Mat d(480, 640, CV_16UC1, const_cast<void*>(raw_depth.getData()),
                  static_cast<std::size_t>(raw_depth.getStrideInBytes()));
  EXPECT_EQ(cv::countNonZero(d != depth->depth), 0);
  EXPECT_EQ(depth->stamp, raw_depth.getTimestamp() * 1e-6);
  const cv::Mat rgb(480, 640, CV_8UC3, const_cast<void*>(raw_color.getData()),
                    static_cast<std::size_t>(raw_color.getStrideInBytes()));
  std::vector<cv::Mat> rgb_planes, bgr_planes;
  cv::split(rgb, rgb_planes);
  cv::split(color->image, bgr_planes);
  EXPECT_EQ(cv::countNonZero(rgb_planes[0] != bgr_planes[2]), 0);
  EXPECT_EQ(cv::countNonZero(rgb_planes[1] != bgr_planes[1]), 0);
  EXPECT_EQ(cv::countNonZero(rgb_planes[2] != bgr_planes[0]), 0);
  EXPECT_GT(cv::countNonZero(rgb_planes[0] != rgb_planes[2]), 0);  // the swap is visible
}

// Two stages on one file would share OpenNI2's playback and split its frames: the second is
// refused while the first plays, and allowed once it has finished.
TEST_F(OpenNI2Test, OneFilePlaysInOneStageAtATime) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "kinect_oni");
  auto first = std::make_unique<StageHarness>("openni2", file_params(dir / "test.oni"));
  first->run();
  const auto first_depth = first->output<plexus::DepthImage>("depth");
  try {
    StageHarness second("openni2", file_params(dir / "test.oni"));
    FAIL() << "a second stage opened the file the first is playing";
  } catch (const plexus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("already being played"), std::string::npos)
        << e.what();
  }
  first->finish();
  first.reset();
  StageHarness again("openni2", file_params(dir / "test.oni"));
  again.run();
  const auto depth = again.output<plexus::DepthImage>("depth");
  EXPECT_EQ(depth->stamp, first_depth->stamp);  // from the start again
  EXPECT_EQ(cv::countNonZero(depth->depth != first_depth->depth), 0);
}

// Played to the end, closed, and played again, over and over in one process: OpenNI2's file
// player used to crash in its own thread at this teardown now and then (played_file.hpp).
TEST_F(OpenNI2Test, PlayingTheFileRepeatedlyEndsCleanlyEveryTime) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "kinect_oni");
  for (int pass = 0; pass < 8; ++pass) {
    SCOPED_TRACE("pass " + std::to_string(pass));
    StageHarness camera("openni2", file_params(dir / "test.oni"));
    int frames = 0;
    for (camera.run(); !camera.ended(); camera.run()) ++frames;
    EXPECT_EQ(frames, kRecordingFrames);
    camera.finish();
  }
}

TEST_F(OpenNI2Test, NoDeviceIsParamErrorAtConfigure) {
  const std::size_t attached = plexus::sources::attached_device_uris().size();
  if (attached > 0) GTEST_SKIP() << attached << " OpenNI2 device(s) attached";
  try {
    StageHarness camera("openni2", "{}");
    FAIL() << "configure succeeded with no device";
  } catch (const plexus::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("no OpenNI2 device found"), std::string::npos)
        << e.what();
  }
}

// OpenNI2 lists an opened .oni file among its devices; an empty `uri` must not pick it.
TEST_F(OpenNI2Test, PlayedFileIsNotAnAttachedDevice) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "kinect_oni");
  StageHarness camera("openni2", file_params(dir / "test.oni"));
  camera.run();
  ASSERT_TRUE(camera.has_output("depth"));
  openni::Array<openni::DeviceInfo> listed;
  openni::OpenNI::enumerateDevices(&listed);
  bool file_listed = false;
  for (int i = 0; i < listed.getSize(); ++i)
    file_listed |= std::filesystem::path(listed[i].getUri()).filename() == "test.oni";
  EXPECT_TRUE(file_listed);  // what makes the filter necessary
  for (const std::string& uri : plexus::sources::attached_device_uris())
    EXPECT_NE(std::filesystem::path(uri).filename(), "test.oni");
}

// OpenNI2's own DummyDevice driver (in Debian's libopenni2-0 beside libOniFile) is a live
// sensor without hardware: uri "Dummy", 320x240@30 depth in millimetres (its first row at
// 2000 mm) and RGB888 colour, frames every 33 ms from driver threads, no field of view.
constexpr const char* kDummy = "{uri: Dummy, depth_mode: 320x240@30";

TEST_F(OpenNI2Test, LiveDeviceDeliversItsFramesWithTheGivenIntrinsics) {
  StageHarness camera("openni2",
                      std::string(kDummy) + ", fx: 300, fy: 310, cx: 159.5, cy: 119.5}");
  double last_stamp = -1.0;
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    camera.run();
    ASSERT_FALSE(camera.ended());
    const auto depth = camera.output<plexus::DepthImage>("depth");
    EXPECT_EQ(depth->depth.type(), CV_16UC1);
    EXPECT_EQ(depth->depth.cols, 320);
    EXPECT_EQ(depth->depth.rows, 240);
    EXPECT_EQ(depth->depth_scale, 1000.0);
    EXPECT_EQ(depth->depth.at<std::uint16_t>(0, 100), 2000);
    EXPECT_EQ(depth->intrinsics.fx, 300.0);
    EXPECT_EQ(depth->intrinsics.fy, 310.0);
    EXPECT_EQ(depth->intrinsics.cx, 159.5);
    EXPECT_GT(depth->stamp, last_stamp);
    last_stamp = depth->stamp;
    ASSERT_TRUE(camera.has_output("color"));
    const auto color = camera.output<plexus::ColorImage>("color");
    EXPECT_EQ(color->image.cols, 320);
    // No colour field of view: the depth camera's intrinsics, at the same size.
    EXPECT_EQ(color->intrinsics.fx, 300.0);
    EXPECT_EQ(color->intrinsics.cy, 119.5);
  }
  camera.finish();
}

TEST_F(OpenNI2Test, LiveDeviceWithoutFieldOfViewNeedsTheIntrinsics) {
  try {
    StageHarness camera("openni2", std::string(kDummy) + "}");
    FAIL() << "configure succeeded without intrinsics";
  } catch (const plexus::ParamError& e) {
    EXPECT_EQ(e.param(), "fx");
    EXPECT_NE(std::string(e.what()).find("reports no field of view"), std::string::npos)
        << e.what();
  }
  try {
    StageHarness camera("openni2", std::string(kDummy) + ", fx: 300, fy: 300, cx: 159.5}");
    FAIL() << "configure succeeded with three of four intrinsics";
  } catch (const plexus::PipelineError& e) {  // the contract's check: no device opened
    EXPECT_NE(std::string(e.what()).find("parameter 'cy' (not set): give all four intrinsics"),
              std::string::npos) << e.what();
  }
}

TEST_F(OpenNI2Test, LiveDepthModeTheDeviceLacksNamesTheModesItHas) {
  try {
    StageHarness camera("openni2", "{uri: Dummy, depth_mode: 640x480@30, fx: 1, fy: 1, cx: 0, "
                                   "cy: 0}");
    FAIL() << "configure accepted a mode the device does not list";
  } catch (const plexus::ParamError& e) {
    EXPECT_EQ(e.param(), "depth_mode");
    EXPECT_NE(std::string(e.what()).find("it has: 320x240@30"), std::string::npos) << e.what();
  }
}

// Driver threads deliver frames on their own; opening, reading and closing again and again
// must end cleanly every time (the stop, pause, destroy order of played_file.hpp).
TEST_F(OpenNI2Test, LiveDeviceOpensAndClosesRepeatedly) {
  for (int pass = 0; pass < 5; ++pass) {
    SCOPED_TRACE("pass " + std::to_string(pass));
    StageHarness camera("openni2",
                        std::string(kDummy) + ", color: false, fx: 300, fy: 300, cx: 159.5, "
                                              "cy: 119.5}");
    camera.run();
    EXPECT_TRUE(camera.has_output("depth"));
    EXPECT_FALSE(camera.has_output("color"));
    camera.finish();
  }
}

TEST_F(OpenNI2Test, MissingFileIsRefusedBeforeOpenNI2SeesIt) {
  EXPECT_THROW(StageHarness("openni2", "{file: /nonexistent/recording.oni}"),
               plexus::PipelineError);
}

// The records of an .oni file (28-byte headers, format 1.0.1.0): where each starts, its type,
// node, field and payload sizes, and a frame record's frame number.
struct Record {
  std::size_t at = 0;
  std::uint32_t type = 0, node = 0, fields = 0, payload = 0, frame = 0;
};

std::uint32_t u32_at(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

std::vector<Record> records(const std::string& bytes) {
  std::vector<Record> out;
  for (std::size_t at = 24; at + 28 <= bytes.size();) {
    Record r{at, u32_at(bytes, at + 4), u32_at(bytes, at + 8), u32_at(bytes, at + 12),
             u32_at(bytes, at + 16), 0};
    if (r.type == 10) r.frame = u32_at(bytes, at + 36);
    out.push_back(r);
    if (r.type == 11) break;
    at += std::size_t(r.fields) + r.payload;
  }
  return out;
}

constexpr std::uint32_t kFrameRecord = 10;
constexpr std::uint32_t kColorNode = 3;  // Image1 in the kinect_oni recording

// The record of colour frame `n` of the kinect_oni recording.
Record color_frame(const std::string& bytes, std::uint32_t n) {
  for (const Record& r : records(bytes))
    if (r.type == kFrameRecord && r.node == kColorNode && r.frame == n) return r;
  ADD_FAILURE() << "no colour frame " << n;
  return {};
}

void write_file(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
}

// The recording of ../shared/fuzz-cases/oni_1_0047 (byte 441 flipped, so that a property name
// holds 0xef) crashed OpenNI2's file driver inside Device::open. It is refused before.
TEST_F(OpenNI2Test, FuzzCaseIsRefusedBeforeOpenNI2ReadsIt) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "../fuzz-cases/oni_1_0047");  // ../shared/fuzz-cases/...
  try {
    StageHarness camera("openni2", file_params(dir / "test.oni", ", color: false"));
    FAIL() << "configure accepted the fuzz case";
  } catch (const plexus::ParamError& e) {
    EXPECT_EQ(e.param(), "file");
    const std::string what = e.what();
    EXPECT_NE(what.find("damaged recording"), std::string::npos) << what;
    EXPECT_NE(what.find("record 6 at byte 404 (string property) has the property name "
                        "'USBPa\\xefh'"),
              std::string::npos)
        << what;
  }
}

// Copies of the recording damaged the ways a copy or a disk damages files, and files that are
// no recording: each is refused at configure naming the file and what is wrong, and the
// failure leaves nothing behind (each is tried twice).
TEST_F(OpenNI2Test, DamagedCopiesAreRefusedWithTheReason) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "kinect_oni");
  const plexus::testing::ScratchDir scratch;
  const std::string whole = slurp(dir / "test.oni");
  const std::vector<Record> chain = records(whole);
  ASSERT_EQ(chain.size(), 151u);
  struct Damage {
    std::string file;
    std::string bytes;
    std::string reason;
  };
  std::vector<Damage> damages;
  std::string flipped = whole;
  flipped[1] = static_cast<char>(flipped[1] ^ 0x20);  // "Ni10"
  damages.push_back({"magic.oni", flipped, "does not start with the .oni magic 'NI10'"});
  flipped = whole;
  flipped[4] = 7;  // format version 7.0.1.0
  damages.push_back({"version.oni", flipped, "format version 7.0.1.0"});
  flipped = whole;
  flipped[20] = 1;  // the largest node id, below the streams' ids
  damages.push_back({"node_ids.oni", flipped, "names node 2, but the header allows ids up to 1"});
  damages.push_back({"cut.oni", whole.substr(0, whole.size() / 2), "beyond the end of the file"});
  std::string oversized = whole;
  const Record& s2d = chain[29];  // a general property (the depth camera's S2D table)
  const std::uint32_t huge = 99999999;
  std::memcpy(&oversized[s2d.at + 12], &huge, 4);
  damages.push_back({"oversized.oni", oversized,
                     "record 29 at byte 1728 (general property) claims 99999999 bytes, beyond "
                     "the end of the file (2124474 bytes)"});
  std::string garbage = whole;
  const Record& depth_5 = chain[130];  // a 4 KB block of noise over this frame record's start
  ASSERT_EQ(depth_5.frame, 5u);
  std::uint32_t noise = 12345;
  for (std::size_t i = depth_5.at - 100; i < depth_5.at + 3996; ++i)
    garbage[i] = static_cast<char>((noise = noise * 1103515245u + 12345u) >> 24);
  damages.push_back({"garbage.oni", garbage,
                     "record 130 at byte " + std::to_string(depth_5.at) +
                         " has no record marker 'NIR'"});
  damages.push_back({"empty.oni", "", "the file is empty"});
  damages.push_back({"text.oni", "not a recording\n", "does not start with the .oni magic"});
  for (const Damage& d : damages) write_file(scratch / d.file, d.bytes);
  for (int pass = 0; pass < 2; ++pass) {
    for (const Damage& d : damages) {
      SCOPED_TRACE(d.file + ", pass " + std::to_string(pass));
      try {
        StageHarness camera("openni2", file_params(scratch / d.file));
        FAIL() << "configure accepted " << d.file;
      } catch (const plexus::ParamError& e) {
        EXPECT_EQ(e.param(), "file");
        const std::string what = e.what();
        EXPECT_NE(what.find((scratch / d.file).string() + ": "), std::string::npos) << what;
        EXPECT_NE(what.find(d.reason), std::string::npos) << what;
      }
    }
  }
}

// A damaged JPEG frame passes the check (it does not decode JPEG) and OpenNI2 drops it while
// playing: the stage reports the frame it lost and ends the recording there, instead of
// handing out the next frame in its place.
TEST_F(OpenNI2Test, FrameOpenNI2DropsEndsThePlaybackWithTheFrameNumber) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "kinect_oni");
  const plexus::testing::ScratchDir scratch;
  std::string bytes = slurp(dir / "test.oni");
  const Record frame_5 = color_frame(bytes, 5);
  // Zeros after the start-of-image marker: libjpeg finds no marker and OpenNI2 drops it.
  std::fill_n(bytes.begin() + frame_5.at + frame_5.fields + 2, frame_5.payload - 2, '\0');
  write_file(scratch / "jpeg5.oni", bytes);
  StageHarness camera("openni2", file_params(scratch / "jpeg5.oni", ", frame_timeout: 1"));
  for (int i = 0; i < 4; ++i) {
    camera.run();
    ASSERT_TRUE(camera.has_output("color"));
  }
  try {
    camera.run();
    FAIL() << "frame 5 played";
  } catch (const plexus::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("jpeg5.oni' lost its color frame 5 of 12 (numbered from 1, as in the "
                        "file): OpenNI2 delivered frame 6"),
              std::string::npos)
        << what;
  }
  camera.run();
  EXPECT_TRUE(camera.ended());
  camera.finish();
}

// When the lost frame is the last, nothing comes in its place: the wait times out.
TEST_F(OpenNI2Test, LastFrameOpenNI2DropsEndsThePlaybackByTheTimeOut) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "kinect_oni");
  const plexus::testing::ScratchDir scratch;
  std::string bytes = slurp(dir / "test.oni");
  const Record last = color_frame(bytes, kRecordingFrames);
  std::fill_n(bytes.begin() + last.at + last.fields + 2, last.payload - 2, '\0');
  write_file(scratch / "jpeg12.oni", bytes);
  StageHarness camera("openni2", file_params(scratch / "jpeg12.oni", ", frame_timeout: 0.5"));
  for (int i = 1; i < kRecordingFrames; ++i) camera.run();
  const auto start = std::chrono::steady_clock::now();
  try {
    camera.run();
    FAIL() << "the last colour frame played";
  } catch (const plexus::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("jpeg12.oni' delivered no color frame 12 of 12 within 0.5 s"),
              std::string::npos)
        << what;
  }
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(450));
  camera.run();
  EXPECT_TRUE(camera.ended());
  camera.finish();
}

// A recording written byte by byte (oni_check_test.cpp's builder, kept as a seed of the check's
// fuzz target) plays through OpenNI2: its 16zT depth and Im8z colour decode to what was
// written, so the check's reading of the format is OpenNI2's.
TEST_F(OpenNI2Test, TinyRecordingOfTheSeedCorpusPlays) {
  const std::filesystem::path tiny = std::filesystem::path(PLEXUS_TEST_SOURCE_DIR) / "fuzz" /
                                     "corpus" / "oni_check" / "tiny_16zT_8z.oni";
  StageHarness camera("openni2",
                      file_params(tiny, ", fx: 4, fy: 4, cx: 1.5, cy: 1"));
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    camera.run();
    ASSERT_FALSE(camera.ended());
    const auto depth = camera.output<plexus::DepthImage>("depth");
    ASSERT_EQ(depth->depth.cols, 4);
    ASSERT_EQ(depth->depth.rows, 3);
    for (int k = 0; k < 11; ++k) EXPECT_EQ(depth->depth.at<std::uint16_t>(k / 4, k % 4), 1000);
    EXPECT_EQ(depth->depth.at<std::uint16_t>(2, 3), 1200);
    const auto color = camera.output<plexus::ColorImage>("color");
    ASSERT_EQ(color->image.cols, 4);
    EXPECT_EQ(cv::countNonZero(color->image.reshape(1) != 128), 0);
  }
  camera.run();
  EXPECT_TRUE(camera.ended());
}

TEST_F(OpenNI2Test, UnknownDeviceUriFailsQuickly) {
  EXPECT_THROW(StageHarness("openni2", "{uri: 'no-such-device/42@7'}"), plexus::ParamError);
}

TEST_F(OpenNI2Test, UriAndFileTogetherIsRefusedByTheContractsCheck) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "kinect_oni");
  EXPECT_THROW(StageHarness("openni2", file_params(dir / "test.oni", ", uri: 'x'")),
               plexus::PipelineError);
}

}  // namespace
}  // namespace plexus::sources
