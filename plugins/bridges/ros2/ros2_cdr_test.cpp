// ros2_cdr_test.cpp — golden CDR bytes (issue 13): what Cyclone puts on the wire for a few ROS 2
// messages, against bytes derived by hand here from the XCDR1 rules, so an IDL mistake (a
// missing or extra field, a wrong type) cannot pass on both sides of a round trip.
//
// XCDR1, little endian, as rmw_cyclonedds_cpp writes it:
//   * a 4-byte encapsulation header 00 01 (CDR_LE) + 2 option bytes; Cyclone 0.10 pads the
//     payload to a multiple of 4 and puts the pad count in the low bits of the options (XTypes
//     1.3 §7.6.3.1.2); a receiver ignores those bytes;
//   * alignment relative to the first byte after the header, to the primitive's size, 8 bytes
//     for doubles (XCDR2 would cap it at 4);
//   * string: uint32 length counting the NUL, the characters, the NUL;
//   * sequence: uint32 element count, the elements; fixed arrays: the elements only;
//   * boolean, octet: one byte; @final structs: their members back to back, no DHEADER.
// Each message is also decoded from bytes as a ROS 2 node would send them (header 00 01 00 00,
// no end padding): what rmw_cyclonedds_cpp sends must be read here.
#include <chrono>
#include <cstdint>
#include <cstring>
#include <thread>
#include <vector>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include "dds.hpp"
#include "dds_loopback.hpp"
#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/Twist.h"
#include "sensor_msgs/msg/PointCloud2.h"
#include "sensor_msgs/msg/PointField.h"
#include "std_msgs/msg/Header.h"

namespace plexus::ros2 {
namespace {

using Bytes = std::vector<std::uint8_t>;

// One participant for the whole program: the domain a loopback configuration creates can exist
// once per process.
Participant& participant() {
  static Participant p(unique_test_domain(), loopback_config());
  return p;
}

// A writer and a reader on one fresh topic of `type`: send() gives the serialized sample the
// reader received, decode() turns bytes into a sample through the reader's sertype (how a
// sample from another process becomes a C struct).
class Loopback {
 public:
  Loopback(const dds_topic_descriptor_t& type, const char* name)
      : topic_(unique_test_topic(name)),
        writer_(participant(), topic_, type, QosProfile::reliable_keep_all),
        reader_(participant(), topic_, type, QosProfile::reliable_keep_all) {}
  ~Loopback() {
    if (sertype_source_) ddsi_serdata_unref(sertype_source_);
  }
  Loopback(const Loopback&) = delete;
  Loopback& operator=(const Loopback&) = delete;

  Bytes send(const void* sample) {
    EXPECT_TRUE(writer_.wait_for_readers(1, std::chrono::seconds(5)));
    writer_.write_sample(sample);
    ddsi_serdata* serdata = nullptr;
    dds_sample_info_t info;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    dds_return_t n = 0;
    while ((n = dds_takecdr(reader_.get(), &serdata, 1, &info, 0)) == 0 &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (n <= 0) {
      ADD_FAILURE() << "no sample arrived on " << topic_ << " (" << n << ")";
      return {};
    }
    Bytes bytes(ddsi_serdata_size(serdata));
    ddsi_serdata_to_ser(serdata, 0, bytes.size(), bytes.data());
    if (sertype_source_) ddsi_serdata_unref(sertype_source_);
    sertype_source_ = serdata;  // keeps the reader's sertype for decode()
    return bytes;
  }

  // Only after send(): the sertype comes from the sample received there.
  bool decode(const Bytes& bytes, void* sample) const {
    if (!sertype_source_) return false;
    ddsrt_iovec_t iov;
    iov.iov_base = const_cast<std::uint8_t*>(bytes.data());
    iov.iov_len = static_cast<decltype(iov.iov_len)>(bytes.size());
    ddsi_serdata* serdata =
        ddsi_serdata_from_ser_iov(sertype_source_->type, SDK_DATA, 1, &iov, bytes.size());
    if (serdata == nullptr) return false;
    const bool ok = ddsi_serdata_to_sample(serdata, sample, nullptr, nullptr);
    ddsi_serdata_unref(serdata);
    return ok;
  }

 private:
  struct RawWriter : WriterBase {
    using WriterBase::WriterBase;
    using WriterBase::write_sample;
  };
  std::string topic_;
  RawWriter writer_;
  ReaderBase reader_;
  ddsi_serdata* sertype_source_ = nullptr;
};

// Without Cyclone's end padding: the message as rmw_cyclonedds_cpp serializes it.
Bytes unpadded(Bytes bytes) {
  const std::size_t pad = bytes[3] & 3u;
  bytes.resize(bytes.size() - pad);
  bytes[3] = 0;
  return bytes;
}

TEST(Ros2Cdr, HeaderWithTime) {
  std_msgs_msg_dds__Header_ msg{};
  msg.stamp.sec = 1700000000;       // 0x6553F100
  msg.stamp.nanosec = 123456789;    // 0x075BCD15
  msg.frame_id = const_cast<char*>("map");
  const Bytes expected = {
      0x00, 0x01, 0x00, 0x00,  // encapsulation CDR_LE, no end padding (16 bytes)
      0x00, 0xF1, 0x53, 0x65,  //  0 stamp.sec int32
      0x15, 0xCD, 0x5B, 0x07,  //  4 stamp.nanosec uint32
      0x04, 0x00, 0x00, 0x00,  //  8 frame_id length 4 (3 chars + NUL)
      'm',  'a',  'p',  0x00,  // 12 "map\0"
  };
  Loopback loop(std_msgs_msg_dds__Header__desc, "header");
  EXPECT_EQ(loop.send(&msg), expected);

  std_msgs_msg_dds__Header_ back{};
  ASSERT_TRUE(loop.decode(expected, &back));
  EXPECT_EQ(back.stamp.sec, 1700000000);
  EXPECT_EQ(back.stamp.nanosec, 123456789u);
  EXPECT_STREQ(back.frame_id, "map");
  dds_sample_free(&back, &std_msgs_msg_dds__Header__desc, DDS_FREE_CONTENTS);
}

TEST(Ros2Cdr, PointField) {
  sensor_msgs_msg_dds__PointField_ msg{};
  msg.name = const_cast<char*>("x");
  msg.offset = 0x01020304;
  msg.datatype = 7;  // FLOAT32
  msg.count = 1;
  const Bytes expected = {
      0x00, 0x01, 0x00, 0x00,  // encapsulation, 20 bytes: no end padding
      0x02, 0x00, 0x00, 0x00,  //  0 name length 2
      'x',  0x00,              //  4 "x\0"
      0x00, 0x00,              //  6 pad to 8 for the uint32
      0x04, 0x03, 0x02, 0x01,  //  8 offset uint32
      0x07,                    // 12 datatype uint8
      0x00, 0x00, 0x00,        // 13 pad to 16
      0x01, 0x00, 0x00, 0x00,  // 16 count uint32
  };
  Loopback loop(sensor_msgs_msg_dds__PointField__desc, "point_field");
  EXPECT_EQ(loop.send(&msg), expected);
}

// The two points' x y z as float32 little endian: (1, 2, 3) and (-1.5, 0.5, 0.25).
const std::uint8_t kTwoPoints[24] = {
    0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x00, 0x40, 0x00, 0x00, 0x40, 0x40,
    0x00, 0x00, 0xC0, 0xBF, 0x00, 0x00, 0x00, 0x3F, 0x00, 0x00, 0x80, 0x3E,
};

TEST(Ros2Cdr, PointCloud2WithTwoPoints) {
  sensor_msgs_msg_dds__PointField_ fields[3] = {};
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    fields[i].name = const_cast<char*>(names[i]);
    fields[i].offset = static_cast<std::uint32_t>(4 * i);
    fields[i].datatype = 7;
    fields[i].count = 1;
  }
  std::uint8_t data[24];
  std::memcpy(data, kTwoPoints, sizeof data);
  sensor_msgs_msg_dds__PointCloud2_ msg{};
  msg.header.stamp.sec = 1;
  msg.header.stamp.nanosec = 2;
  msg.header.frame_id = const_cast<char*>("lidar");
  msg.height = 1;
  msg.width = 2;
  msg.fields._buffer = fields;
  msg.fields._length = msg.fields._maximum = 3;
  msg.fields._release = false;
  msg.is_bigendian = false;
  msg.point_step = 12;
  msg.row_step = 24;
  msg.data._buffer = data;
  msg.data._length = msg.data._maximum = 24;
  msg.data._release = false;
  msg.is_dense = true;

  Bytes expected = {
      0x00, 0x01, 0x00, 0x03,  // encapsulation; 133 payload bytes, 3 bytes of end padding
      0x01, 0x00, 0x00, 0x00,  //   0 header.stamp.sec
      0x02, 0x00, 0x00, 0x00,  //   4 header.stamp.nanosec
      0x06, 0x00, 0x00, 0x00,  //   8 header.frame_id length 6
      'l',  'i',  'd',  'a',  'r', 0x00,  // 12 "lidar\0"
      0x00, 0x00,              //  18 pad to 20
      0x01, 0x00, 0x00, 0x00,  //  20 height
      0x02, 0x00, 0x00, 0x00,  //  24 width
      0x03, 0x00, 0x00, 0x00,  //  28 fields: 3 elements
      0x02, 0x00, 0x00, 0x00, 'x', 0x00, 0x00, 0x00,  // 32 fields[0].name "x" + pad
      0x00, 0x00, 0x00, 0x00,  //  40 fields[0].offset 0
      0x07, 0x00, 0x00, 0x00,  //  44 fields[0].datatype FLOAT32 + pad
      0x01, 0x00, 0x00, 0x00,  //  48 fields[0].count
      0x02, 0x00, 0x00, 0x00, 'y', 0x00, 0x00, 0x00,  // 52 fields[1].name "y" + pad
      0x04, 0x00, 0x00, 0x00,  //  60 fields[1].offset 4
      0x07, 0x00, 0x00, 0x00,  //  64 fields[1].datatype + pad
      0x01, 0x00, 0x00, 0x00,  //  68 fields[1].count
      0x02, 0x00, 0x00, 0x00, 'z', 0x00, 0x00, 0x00,  // 72 fields[2].name "z" + pad
      0x08, 0x00, 0x00, 0x00,  //  80 fields[2].offset 8
      0x07, 0x00, 0x00, 0x00,  //  84 fields[2].datatype + pad
      0x01, 0x00, 0x00, 0x00,  //  88 fields[2].count
      0x00,                    //  92 is_bigendian false
      0x00, 0x00, 0x00,        //  93 pad to 96
      0x0C, 0x00, 0x00, 0x00,  //  96 point_step 12
      0x18, 0x00, 0x00, 0x00,  // 100 row_step 24
      0x18, 0x00, 0x00, 0x00,  // 104 data: 24 bytes
  };
  expected.insert(expected.end(), kTwoPoints, kTwoPoints + 24);  // 108 data
  expected.push_back(0x01);                                     // 132 is_dense true
  expected.insert(expected.end(), {0x00, 0x00, 0x00});          // 133 end padding
  Loopback loop(sensor_msgs_msg_dds__PointCloud2__desc, "cloud");
  EXPECT_EQ(loop.send(&msg), expected);

  sensor_msgs_msg_dds__PointCloud2_ back{};
  ASSERT_TRUE(loop.decode(unpadded(expected), &back));
  EXPECT_STREQ(back.header.frame_id, "lidar");
  EXPECT_EQ(back.width, 2u);
  ASSERT_EQ(back.fields._length, 3u);
  EXPECT_STREQ(back.fields._buffer[2].name, "z");
  EXPECT_EQ(back.fields._buffer[2].offset, 8u);
  EXPECT_EQ(back.row_step, 24u);
  ASSERT_EQ(back.data._length, 24u);
  EXPECT_EQ(std::memcmp(back.data._buffer, kTwoPoints, 24), 0);
  EXPECT_TRUE(back.is_dense);
  dds_sample_free(&back, &sensor_msgs_msg_dds__PointCloud2__desc, DDS_FREE_CONTENTS);
}

#define PLEXUS_DOUBLE_ONE 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F       // 1.0
#define PLEXUS_DOUBLE_HALF 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F      // 0.5
#define PLEXUS_DOUBLE_ZERO 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00      // 0.0

TEST(Ros2Cdr, PoseStampedAlignsDoublesToEight) {
  geometry_msgs_msg_dds__PoseStamped_ msg{};
  msg.header.stamp.sec = 5;
  msg.header.stamp.nanosec = 6;
  msg.header.frame_id = const_cast<char*>("odom");
  msg.pose.position.x = 1.0;
  msg.pose.position.y = -2.0;
  msg.pose.position.z = 0.5;
  msg.pose.orientation.x = msg.pose.orientation.y = 0.5;
  msg.pose.orientation.z = msg.pose.orientation.w = 0.5;
  const Bytes expected = {
      0x00, 0x01, 0x00, 0x00,  // encapsulation, 88 bytes: no end padding
      0x05, 0x00, 0x00, 0x00,  //  0 header.stamp.sec
      0x06, 0x00, 0x00, 0x00,  //  4 header.stamp.nanosec
      0x05, 0x00, 0x00, 0x00,  //  8 header.frame_id length 5
      'o',  'd',  'o',  'm',  0x00,          // 12 "odom\0"
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // 17 pad to 24: XCDR1 aligns doubles to 8
      PLEXUS_DOUBLE_ONE,                                      // 24 pose.position.x 1.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0,         // 32 pose.position.y -2.0
      PLEXUS_DOUBLE_HALF,                                     // 40 pose.position.z 0.5
      PLEXUS_DOUBLE_HALF,                                     // 48 pose.orientation.x
      PLEXUS_DOUBLE_HALF,                                     // 56 pose.orientation.y
      PLEXUS_DOUBLE_HALF,                                     // 64 pose.orientation.z
      PLEXUS_DOUBLE_HALF,                                     // 72 pose.orientation.w
  };
  Loopback loop(geometry_msgs_msg_dds__PoseStamped__desc, "pose");
  EXPECT_EQ(loop.send(&msg), expected);

  geometry_msgs_msg_dds__PoseStamped_ back{};
  ASSERT_TRUE(loop.decode(expected, &back));
  EXPECT_STREQ(back.header.frame_id, "odom");
  EXPECT_EQ(back.pose.position.y, -2.0);
  EXPECT_EQ(back.pose.orientation.w, 0.5);
  dds_sample_free(&back, &geometry_msgs_msg_dds__PoseStamped__desc, DDS_FREE_CONTENTS);
}

TEST(Ros2Cdr, Twist) {
  geometry_msgs_msg_dds__Twist_ msg{};
  msg.linear.x = 1.0;
  msg.angular.z = -0.25;
  const Bytes expected = {
      0x00, 0x01, 0x00, 0x00,                           // encapsulation, 48 bytes
      PLEXUS_DOUBLE_ONE,                                // 0 linear.x 1.0
      PLEXUS_DOUBLE_ZERO,                               // 8 linear.y
      PLEXUS_DOUBLE_ZERO,                               // 16 linear.z
      PLEXUS_DOUBLE_ZERO,                               // 24 angular.x
      PLEXUS_DOUBLE_ZERO,                               // 32 angular.y
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xD0, 0xBF,   // 40 angular.z -0.25
  };
  Loopback loop(geometry_msgs_msg_dds__Twist__desc, "twist");
  EXPECT_EQ(loop.send(&msg), expected);
}

}  // namespace
}  // namespace plexus::ros2
