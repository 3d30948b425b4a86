// oni_check_test.cpp — the .oni structural check on recordings built here byte by byte (every
// codec, both record layouts, and one damage of each kind the check refuses), on the kinect_oni
// recording and the fuzz case that crashed OpenNI2, and on the seed corpus of its fuzz target.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "oni_check.hpp"
#include "plexus/testing/gtest.hpp"

namespace {

using plexus::sources::check_oni;
using plexus::sources::OniCheck;
using plexus::sources::OniStream;
using Bytes = std::vector<std::uint8_t>;

OniCheck check(const Bytes& bytes) { return check_oni(bytes.data(), bytes.size()); }

// Writes .oni recordings in the layout of OpenNI2's recorder (Source/Core/OniRecorder.cpp and
// the driver's DataRecords.h): the file header, then records of a 28-byte header (24 bytes
// with a 32-bit undo position before format 1.0.1.0) and their fields, frame data and seek
// tables with a payload after the fields.
class OniBuilder {
 public:
  enum Type : std::uint32_t {
    kIntProperty = 3, kRealProperty = 4, kStringProperty = 5, kGeneralProperty = 6,
    kNodeRemoved = 7, kDataBegin = 8, kStateReady = 9, kNewData = 10, kEnd = 11,
    kNodeAdded = 13, kSeekTable = 14,
  };
  static constexpr std::uint32_t kDevice = 1, kDepth = 2, kImage = 3, kIr = 5;

  explicit OniBuilder(bool old32 = false) : old32_(old32) {
    put_bytes("NI10");
    put(1, 1);
    put(0, 1);
    put(old32 ? 0 : 1, 2);  // 1.0.1.0, or 1.0.0.5 with 32-bit positions
    put(old32 ? 5 : 0, 4);
    put(0, 8);  // the last timestamp and the largest node id: set by finish()
    put(0, 4);
  }

  // Adds node `id`; a stream's frame count and seek table are filled in by finish().
  void node_added(std::uint32_t id, const std::string& name, std::uint32_t type,
                  const std::string& codec) {
    begin(kNodeAdded, id);
    put_string(name);
    put(type, 4);
    put_bytes(codec);
    node_fields_[id] = bytes_.size();
    put(0, 4);   // frames
    put(0, 8);   // first timestamp
    put(0, 8);   // last timestamp
    put(0, old32_ ? 4 : 8);  // seek table position
    end_record();
    max_node_ = std::max(max_node_, id);
  }
  void int_property(std::uint32_t id, const std::string& name, std::uint64_t value) {
    property(kIntProperty, id, name, little_endian(value, 8));
  }
  void string_property(std::uint32_t id, const std::string& name, const std::string& value) {
    Bytes v(value.begin(), value.end());
    v.push_back(0);
    property(kStringProperty, id, name, v);
  }
  void property(std::uint32_t type, std::uint32_t id, const std::string& name, const Bytes& value) {
    begin(type, id);
    put_string(name);
    put(value.size(), 4);
    bytes_.insert(bytes_.end(), value.begin(), value.end());
    end_record();
  }
  // The resolution property xnMapOutputMode: x, y, fps.
  void resolution(std::uint32_t id, std::uint32_t x, std::uint32_t y) {
    Bytes v = little_endian(x, 4), yv = little_endian(y, 4), fps = little_endian(30, 4);
    v.insert(v.end(), yv.begin(), yv.end());
    v.insert(v.end(), fps.begin(), fps.end());
    property(kGeneralProperty, id, "xnMapOutputMode", v);
  }
  // xnCropping, off: {enabled, x, y, width, height}.
  void no_cropping(std::uint32_t id) { property(kGeneralProperty, id, "xnCropping", Bytes(12, 0)); }
  void simple(std::uint32_t type, std::uint32_t id) {
    begin(type, id);
    end_record();
  }
  void data_begin(std::uint32_t id) {
    begin(kDataBegin, id);
    put(0, 4);
    put(0, 8);
    end_record();
  }
  // Frame data of node `id`, numbered in order; returns its record's position.
  std::size_t frame(std::uint32_t id, const Bytes& payload) {
    const std::size_t at = bytes_.size();
    std::vector<std::size_t>& frames = frames_[id];
    frames.push_back(at);
    timestamp_ += 33333;
    begin(kNewData, id);
    put(timestamp_, 8);
    put(frames.size(), 4);
    end_record(payload.size());
    bytes_.insert(bytes_.end(), payload.begin(), payload.end());
    return at;
  }

  // Removes every stream, writes its seek table and the end record, and fills in the header
  // and the node records as the recorder does when it closes the file.
  Bytes finish() {
    for (const auto& [id, at] : node_fields_) {
      const std::vector<std::size_t>& frames = frames_[id];
      simple(kNodeRemoved, id);
      if (frames.empty()) continue;
      set(at, frames.size(), 4);
      set(at + 12, timestamp_, 8);
      set(at + 20, bytes_.size(), old32_ ? 4 : 8);
      const std::size_t entry = old32_ ? 16 : 20;
      begin(kSeekTable, id);
      end_record((frames.size() + 1) * entry);
      put(0, entry);  // the empty entry 0
      for (std::size_t n = 0; n < frames.size(); ++n) {
        put(33333 * (n + 1), 8);
        put(1, 4);
        put(frames[n], old32_ ? 4 : 8);
      }
    }
    begin(kEnd, 0xFFFFFFFFu);
    end_record();
    set(12, timestamp_, 8);
    set(20, max_node_, 4);
    return bytes_;
  }

  static Bytes little_endian(std::uint64_t v, int n) {
    Bytes out;
    // Bytes past the 8th (a 16- or 20-byte zero entry) are 0; shifting a uint64 by 64 or more
    // is undefined.
    for (int i = 0; i < n; ++i) out.push_back(static_cast<std::uint8_t>(i < 8 ? v >> (8 * i) : 0));
    return out;
  }

 private:
  void put(std::uint64_t v, int n) {
    const Bytes b = little_endian(v, n);
    bytes_.insert(bytes_.end(), b.begin(), b.end());
  }
  void set(std::size_t at, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes_[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void put_bytes(const std::string& s) { bytes_.insert(bytes_.end(), s.begin(), s.end()); }
  void put_string(const std::string& s) {
    put(s.size() + 1, 4);
    put_bytes(s);
    put(0, 1);
  }
  void begin(std::uint32_t type, std::uint32_t id) {
    record_ = bytes_.size();
    put(0x0052494E, 4);
    put(type, 4);
    put(id, 4);
    put(0, 4);  // fields size, set by end_record
    put(0, 4);  // payload size
    put(0, old32_ ? 4 : 8);  // undo position: none
  }
  void end_record(std::size_t payload = 0) {
    set(record_ + 12, bytes_.size() - record_, 4);
    set(record_ + 16, payload, 4);
  }

  bool old32_;
  Bytes bytes_;
  std::size_t record_ = 0;
  std::uint32_t max_node_ = 0;
  std::uint64_t timestamp_ = 0;
  std::map<std::uint32_t, std::size_t> node_fields_;  // node id -> its frame count's offset
  std::map<std::uint32_t, std::vector<std::size_t>> frames_;
};

// Payloads for 4x3 streams, each decoding to exactly 12 pixels (see oni_check.cpp's walkers):
// 16zP: the value 1000, a run of 10 copies (0xE5), one unchanged value (0x6D).
const Bytes k16zP = {0xE8, 0x03, 0xE5, 0x6D};
// 16zT: a table {1000, 1200}, index 0, 10 copies, then the index one up (0x5D: 6 - 5).
const Bytes k16zT = {0x02, 0x00, 0xE8, 0x03, 0xB0, 0x04, 0x00, 0x00, 0xE5, 0x5D};
// Im8z, 36 bytes of RGB: 128, a run of 30 (0xEF), a run of 4 (0xE2), one more (0x6D).
const Bytes kIm8z = {0x80, 0xEF, 0xE2, 0x6D};
// JPEG: the check only looks for the start-of-image marker.
const Bytes kJpeg = {0xFF, 0xD8, 0xFF, 0xD9};
const Bytes kRawIr(24, 7);

struct Tiny {
  std::string depth_codec = "16zT";
  Bytes depth_frame = k16zT;
  std::string image_codec = "Im8z";
  Bytes image_frame = kIm8z;
  bool old32 = false;
  bool depth_cropping = true;
  // Called after the nodes are ready, before the data: a place to add damage.
  std::function<void(OniBuilder&)> before_data;
  std::function<void(OniBuilder&)> after_data;
};

// A device and two 4x3 streams of two frames each, interleaved as a recorder writes them.
Bytes tiny_recording(const Tiny& t = {}) {
  OniBuilder b(t.old32);
  b.node_added(1, "Device1", OniBuilder::kDevice, "NONE");
  b.string_property(1, "USBPath", "045e/02ae@29/10");
  b.simple(OniBuilder::kStateReady, 1);
  b.node_added(2, "Depth1", OniBuilder::kDepth, t.depth_codec);
  b.resolution(2, 4, 3);
  if (t.depth_cropping) b.no_cropping(2);
  b.int_property(2, "xnDeviceMaxDepth", 10000);
  b.int_property(2, "RequiredDataSize", 24);
  b.simple(OniBuilder::kStateReady, 2);
  b.node_added(3, "Image1", OniBuilder::kImage, t.image_codec);
  b.resolution(3, 4, 3);
  b.no_cropping(3);
  b.simple(OniBuilder::kStateReady, 3);
  if (t.before_data) t.before_data(b);
  b.data_begin(3);
  b.frame(3, t.image_frame);
  b.data_begin(2);
  b.frame(2, t.depth_frame);
  b.frame(3, t.image_frame);
  b.frame(2, t.depth_frame);
  if (t.after_data) t.after_data(b);
  return b.finish();
}

void expect_refused(const Bytes& bytes, const std::string& reason) {
  const OniCheck c = check(bytes);
  EXPECT_FALSE(c.ok()) << "accepted; expected: " << reason;
  EXPECT_NE(c.problem.find(reason), std::string::npos) << c.problem;
  EXPECT_TRUE(c.streams.empty());
}

void set_u32(Bytes& b, std::size_t at, std::uint32_t v) {
  const Bytes le = OniBuilder::little_endian(v, 4);
  std::copy(le.begin(), le.end(), b.begin() + static_cast<std::ptrdiff_t>(at));
}

// The position of the `n`th record (from 0) of a recording with 28-byte record headers.
std::size_t record_at(const Bytes& b, int n) {
  std::size_t at = 24;
  for (int i = 0; i < n; ++i) {
    std::uint32_t fields = 0, payload = 0;
    std::memcpy(&fields, &b[at + 12], 4);
    std::memcpy(&payload, &b[at + 16], 4);
    at += fields + payload;
  }
  return at;
}

Bytes slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(OniCheck, TinyRecordingsOfEveryCodecAreSound) {
  struct Case {
    std::string depth_codec;
    Bytes depth;
    std::string image_codec;
    Bytes image;
  };
  for (const Case& c : {Case{"16zT", k16zT, "Im8z", kIm8z}, Case{"16zP", k16zP, "JPEG", kJpeg},
                        Case{"NONE", kRawIr, "NONE", Bytes(36, 9)}}) {
    SCOPED_TRACE(c.depth_codec + " + " + c.image_codec);
    Tiny t;
    t.depth_codec = c.depth_codec;
    t.depth_frame = c.depth;
    t.image_codec = c.image_codec;
    t.image_frame = c.image;
    const OniCheck result = check(tiny_recording(t));
    ASSERT_TRUE(result.ok()) << result.problem;
    ASSERT_EQ(result.streams.size(), 2u);
    EXPECT_EQ(result.streams[0].node_id, 2u);
    EXPECT_EQ(result.streams[0].name, "Depth1");
    EXPECT_EQ(result.streams[0].kind, OniStream::Kind::depth);
    EXPECT_EQ(result.streams[0].codec, c.depth_codec);
    EXPECT_EQ(result.streams[0].frames, 2u);
    EXPECT_EQ(result.streams[1].name, "Image1");
    EXPECT_EQ(result.streams[1].kind, OniStream::Kind::image);
    EXPECT_EQ(result.streams[1].codec, c.image_codec);
    EXPECT_EQ(result.streams[1].frames, 2u);
  }
}

// Files before format 1.0.1.0 have 24-byte record headers and 32-bit positions; read with the
// newer layout, their chain breaks at once.
TEST(OniCheck, OldLayoutRecordingIsSound) {
  Tiny t;
  t.old32 = true;
  Bytes old = tiny_recording(t);
  const OniCheck result = check(old);
  ASSERT_TRUE(result.ok()) << result.problem;
  EXPECT_EQ(result.streams.size(), 2u);
  old[6] = 1;  // claim 1.0.1.0: the same bytes, read with 28-byte headers
  old[8] = 0;
  EXPECT_FALSE(check(old).ok());
}

TEST(OniCheck, EveryCutOfARecordingIsRefused) {
  const Bytes whole = tiny_recording();
  ASSERT_TRUE(check(whole).ok());
  for (std::size_t size = 0; size < whole.size(); ++size) {
    const OniCheck c = check_oni(whole.data(), size);
    ASSERT_FALSE(c.ok()) << "a recording cut to " << size << " of " << whole.size()
                         << " bytes was accepted";
    EXPECT_FALSE(c.problem.empty());
  }
}

// What each refusal says: one damage per rule of the check.
TEST(OniCheck, DamageIsRefusedWithItsReason) {
  const Bytes good = tiny_recording();
  const std::size_t first = 24;  // the device's node record
  auto with = [&](const std::function<void(Bytes&)>& damage) {
    Bytes b = good;
    damage(b);
    return b;
  };
  expect_refused({}, "the file is empty");
  expect_refused(Bytes(good.begin(), good.begin() + 10), "10 bytes, fewer than an .oni header");
  const std::string text = "not a recording, just text\n";
  expect_refused(Bytes(text.begin(), text.end()), "does not start with the .oni magic 'NI10'");
  expect_refused(with([](Bytes& b) { b[4] = 2; }), "format version 2.0.1.0");
  expect_refused(with([](Bytes& b) { set_u32(b, 20, 100000); }), "node ids up to 100000");
  expect_refused(with([](Bytes& b) { set_u32(b, 20, 2); }),
                 "names node 3, but the header allows ids up to 2");
  expect_refused(with([&](Bytes& b) { b[first + 1] = 'X'; }),
                 "record 0 at byte 24 has no record marker 'NIR'");
  expect_refused(with([&](Bytes& b) { set_u32(b, first + 4, 0x42); }),
                 "has the unknown record type 66");
  expect_refused(with([&](Bytes& b) { set_u32(b, first + 12, 99999999); }),
                 "record 0 at byte 24 (node added) claims 99999999 bytes, beyond the end of the "
                 "file (" + std::to_string(good.size()) + " bytes)");
  expect_refused(with([&](Bytes& b) { set_u32(b, first + 12, 20); }),
                 "claims 20 bytes of fields, fewer than its 28-byte header");
  expect_refused(with([&](Bytes& b) { set_u32(b, first + 16, 0xFFFFFFF0u); }),
                 "beyond the end of the file");
  expect_refused(with([&](Bytes& b) { set_u32(b, record_at(b, 1) + 20, 77); }),
                 "undo position at byte 77, which is no earlier record");
  // The fuzz case of ../shared/fuzz-cases/oni_1_0047: a property name with a byte above 0x7f.
  expect_refused(with([&](Bytes& b) { b[record_at(b, 1) + 32 + 3] = 0xEF; }),
                 "property name 'USB\\xefath' with byte 0xef at 3");
  expect_refused(with([&](Bytes& b) { b[record_at(b, 1) + 32 + 7] = 'x'; }),
                 "property name of 8 bytes without its terminating NUL");
  expect_refused(with([&](Bytes& b) { set_u32(b, record_at(b, 1) + 28, 200); }),
                 "ends inside its property name");
}

TEST(OniCheck, BrokenStreamsAreRefusedWithTheirReason) {
  auto recording = [](const std::function<void(Tiny&)>& change) {
    Tiny t;
    change(t);
    return tiny_recording(t);
  };
  expect_refused(recording([](Tiny& t) { t.depth_codec = std::string(4, '\0'); }),
                 "gives stream 'Depth1' the codec '\\x00\\x00\\x00\\x00', which OpenNI2's file "
                 "player does not have");
  expect_refused(recording([](Tiny& t) {
                   t.before_data = [](OniBuilder& b) {
                     b.int_property(2, "RequiredDataSize", 1ull << 40);
                   };
                 }),
                 "sets the frame size of 'Depth1' to 1099511627776 bytes");
  expect_refused(recording([](Tiny& t) {
                   t.before_data = [](OniBuilder& b) { b.resolution(2, 100000, 100000); };
                 }),
                 "gives 'Depth1' the resolution 100000x100000");
  expect_refused(recording([](Tiny& t) {
                   t.before_data = [](OniBuilder& b) {
                     b.property(OniBuilder::kIntProperty, 2, "Gain", Bytes(4, 0));
                   };
                 }),
                 "gives 'Gain' 4 bytes; it has 8");
  expect_refused(recording([](Tiny& t) {
                   t.before_data = [](OniBuilder& b) {
                     b.property(OniBuilder::kGeneralProperty, 2, "xnFOV", Bytes(8, 0));
                   };
                 }),
                 "gives 'xnFOV' 8 bytes; it has 16");
  expect_refused(recording([](Tiny& t) { t.depth_cropping = false; }),
                 "holds frame 1 of 'Depth1' before the stream's cropping (xnCropping), without "
                 "which OpenNI2 drops its frames");
  expect_refused(recording([](Tiny& t) {
                   t.before_data = [](OniBuilder& b) { b.int_property(7, "Gain", 1); };
                 }),
                 "names node 7");
  expect_refused(recording([](Tiny& t) {
                   t.after_data = [](OniBuilder& b) { b.frame(1, k16zT); };
                 }),
                 "holds a frame of node 1 'Device1', which is no stream");
  expect_refused(recording([](Tiny& t) {
                   t.after_data = [](OniBuilder& b) {
                     b.simple(OniBuilder::kNodeRemoved, 3);
                     b.int_property(3, "Gain", 1);
                   };
                 }),
                 "is for node 3, which is not in the recording any more");
}

TEST(OniCheck, DamagedFramesAreRefusedWithTheirReason) {
  Bytes good = tiny_recording();
  // Records: 0-2 the device, 3-8 Depth1, 9-12 Image1, 13-18 the data, 19-23 removals and seek
  // tables, 24 the end.
  const std::size_t image_1 = record_at(good, 14), depth_1 = record_at(good, 16);
  auto frame_refused = [](Tiny t, const std::string& reason) {
    expect_refused(tiny_recording(t), reason);
  };
  Tiny t;
  t.depth_frame = {0x02, 0x00, 0xE8, 0x03, 0xB0, 0x04, 0x00, 0x00, 0xE5, 0xFF, 0x01};
  frame_refused(t, "holds frame 1 of 'Depth1', whose 16zT data (11 bytes) ends inside a step at "
                   "byte 9");  // a full value cut after its first byte
  t.depth_frame = {0x02, 0x00, 0xE8, 0x03, 0xB0, 0x04, 0x00, 0x00, 0xE5, 0x4D};  // index 2
  frame_refused(t, "looks up depth value 2 in a table of 2");
  t.depth_frame = {0x09, 0x00, 0xE8, 0x03};
  frame_refused(t, "claims a table of 9 depth values, longer than the frame");
  t.depth_codec = "16zP";
  t.depth_frame = {0xE8, 0x03, 0x6F};  // a delta byte announcing a value that is not there
  frame_refused(t, "16zP data (3 bytes) ends inside a step at byte 2");
  t.depth_frame = Bytes(60000, 0xFE);  // runs of 60 values: 3.6 million, beyond the buffer
  t.depth_frame[0] = 0;
  t.depth_frame[1] = 0;
  frame_refused(t, "decodes to more than 2880000 depth values");
  Tiny image;
  image.image_frame = Bytes(200000, 0xEF);  // 8z never checks its output: 6 million bytes
  frame_refused(image, "Im8z data (200000 bytes) decodes to more than 5760000 bytes");
  image.image_frame = {0x80, 0xF1};
  frame_refused(image, "Im8z data (2 bytes) ends inside a step at byte 1");
  image.image_codec = "JPEG";
  image.image_frame = {0x00, 0xD8, 0xFF, 0xD9};
  frame_refused(image, "does not start with a JPEG start-of-image marker");

  // Frame numbers, counts and the seek tables that list the frames.
  Bytes b = good;
  set_u32(b, image_1 + 36, 2);
  expect_refused(b, "holds frame 2 of 'Image1' where frame 1 comes next");
  b = good;
  set_u32(b, 12, 1);  // the recording's last timestamp: 1 us
  expect_refused(b, "stamps frame 1 of 'Image1' 33333 us, later than the recording's last "
                    "timestamp (1 us)");
  b = good;
  set_u32(b, record_at(b, 3) + 28 + 4 + 7 + 4 + 4, 3);  // Depth1 claims 3 frames
  expect_refused(b, "ends stream 'Depth1' after 2 frames, but it claims 3");
  b = good;
  const std::size_t seek_table = record_at(b, 21);  // Depth1's, after its removal
  set_u32(b, seek_table + 28 + 20 + 12, static_cast<std::uint32_t>(depth_1 + 1));
  expect_refused(b, "the seek table of 'Depth1' (named by record 3) puts frame 1 at byte " +
                        std::to_string(depth_1 + 1));
  b = good;
  set_u32(b, record_at(b, 3) + 28 + 4 + 7 + 4 + 4 + 4 + 16, 24);
  expect_refused(b, "should be at byte 24, where the file has no seek table of that stream");
}

TEST(OniCheck, ChainsWithoutDataOrEndAreRefused) {
  OniBuilder no_data;
  no_data.node_added(1, "Device1", OniBuilder::kDevice, "NONE");
  no_data.simple(OniBuilder::kStateReady, 1);
  expect_refused(no_data.finish(), "holds no frames");
  OniBuilder never_ready;
  never_ready.node_added(2, "Depth1", OniBuilder::kDepth, "16zT");
  never_ready.data_begin(2);
  expect_refused(never_ready.finish(), "node 2 'Depth1' was never made ready");
  Bytes no_end = tiny_recording();
  no_end.resize(no_end.size() - 28);  // the end record
  expect_refused(no_end, "is missing: the file ends before the end record of its chain");
  // A record larger than OpenNI2's record buffer, inside the file.
  Tiny big;
  big.depth_codec = "NONE";
  big.depth_frame = Bytes(6000000, 0);
  expect_refused(tiny_recording(big), "more than OpenNI2's record buffer (5760121)");
}

TEST(OniCheck, KinectRecordingIsSound) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "kinect_oni");
  const OniCheck c = plexus::sources::check_oni_file((dir / "test.oni").string());
  ASSERT_TRUE(c.ok()) << c.problem;
  ASSERT_EQ(c.streams.size(), 2u);
  EXPECT_EQ(c.streams[0].node_id, 2u);
  EXPECT_EQ(c.streams[0].name, "Depth1");
  EXPECT_EQ(c.streams[0].kind, OniStream::Kind::depth);
  EXPECT_EQ(c.streams[0].codec, "16zT");
  EXPECT_EQ(c.streams[0].frames, 12u);
  EXPECT_EQ(c.streams[1].node_id, 3u);
  EXPECT_EQ(c.streams[1].kind, OniStream::Kind::image);
  EXPECT_EQ(c.streams[1].codec, "JPEG");
  EXPECT_EQ(c.streams[1].frames, 12u);
}

// The .oni of ../shared/fuzz-cases/oni_1_0047 segfaulted inside OpenNI2's Device::open: its
// byte 441 turns the property name "USBPath" into "USBPa\xefh".
TEST(OniCheck, FuzzCaseIsRefusedForItsPropertyName) {
  PLEXUS_REQUIRE_SHARED_DATA(dir, "../fuzz-cases/oni_1_0047");
  const std::string file = (dir / "test.oni").string();
  const OniCheck c = plexus::sources::check_oni_file(file);
  EXPECT_FALSE(c.ok());
  EXPECT_EQ(c.problem.rfind(file + ": record 6 at byte 404 (string property) has the property "
                                   "name 'USBPa\\xefh' with byte 0xef at 5",
                            0),
            0u)
      << c.problem;
}

// The fuzz target's seed corpus: which seeds are sound and why the others are refused.
TEST(OniCheck, SeedCorpusHoldsWhatItsReadmeSays) {
  const std::filesystem::path corpus =
      std::filesystem::path(PLEXUS_TEST_SOURCE_DIR) / "fuzz" / "corpus" / "oni_check";
  struct Seed {
    const char* name;
    const char* refusal;  // nullptr: sound
  };
  const Seed seeds[] = {
      {"tiny_16zT_8z.oni", nullptr},
      {"tiny_old32.oni", nullptr},
      {"kinect_head.oni", "claims 4136 bytes, beyond the end of the file (4096 bytes)"},
      {"oni_1_0047_head.oni", "'USBPa\\xefh' with byte 0xef at 5"},
  };
  for (const Seed& seed : seeds) {
    SCOPED_TRACE(seed.name);
    const OniCheck c = check(slurp(corpus / seed.name));
    if (seed.refusal == nullptr) {
      EXPECT_TRUE(c.ok()) << c.problem;
    } else {
      EXPECT_NE(c.problem.find(seed.refusal), std::string::npos) << c.problem;
    }
  }
  Tiny old32;
  old32.old32 = true;
  EXPECT_EQ(slurp(corpus / "tiny_16zT_8z.oni"), tiny_recording());
  EXPECT_EQ(slurp(corpus / "tiny_old32.oni"), tiny_recording(old32));
}

}  // namespace
