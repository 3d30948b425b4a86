// obstacle_datagrams.cpp — the datagram encoder of docs/protocols.md (obstacle datagrams, v1).
#include "obstacle_datagrams.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "plexus/error.hpp"

namespace plexus::sinks {

namespace {

constexpr std::size_t kMaxDatagramsPerFrame = 65535;  // datagram_count is a u16
constexpr std::size_t kMaxFragments = 65535;          // fragment is a u16
// Header offsets patched after the datagram's records are known.
constexpr std::size_t kDatagramCountOffset = 8;
constexpr std::size_t kObjectCountOffset = 10;

// Little-endian whatever the host's byte order (docs/protocols.md, "Conventions").
void put_u8(std::vector<unsigned char>& out, std::uint8_t v) { out.push_back(v); }
void put_u16(std::vector<unsigned char>& out, std::uint16_t v) {
  out.push_back(static_cast<unsigned char>(v & 0xffu));
  out.push_back(static_cast<unsigned char>(v >> 8));
}
void put_u32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<unsigned char>(v >> shift));
}
void put_u64(std::vector<unsigned char>& out, std::uint64_t v) {
  for (int shift = 0; shift < 64; shift += 8) out.push_back(static_cast<unsigned char>(v >> shift));
}
void put_f64(std::vector<unsigned char>& out, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  put_u64(out, bits);
}
void put_f32(std::vector<unsigned char>& out, float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  put_u32(out, bits);
}
void patch_u16(std::vector<unsigned char>& out, std::size_t offset, std::uint16_t v) {
  out[offset] = static_cast<unsigned char>(v & 0xffu);
  out[offset + 1] = static_cast<unsigned char>(v >> 8);
}

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

// Writes the fields of one object record, refusing what a receiver could not use.
class RecordWriter {
 public:
  RecordWriter(std::vector<unsigned char>& out, std::int64_t frame, std::size_t index,
               const plexus::Obstacle& object)
      : out_(out), frame_(frame), index_(index), object_(object) {}

  void coordinate(double v, const char* field, std::size_t ssv = kNoSsv, int axis = -1) {
    const float f = static_cast<float>(v);
    if (!std::isfinite(v)) fail(field, ssv, axis, "is not finite (" + number_text(v) + ")");
    if (!std::isfinite(f)) fail(field, ssv, axis, "is beyond the f32 range (" + number_text(v) + ")");
    put_f32(out_, f);
  }
  void vector3(const Eigen::Vector3d& v, const char* field, std::size_t ssv = kNoSsv) {
    for (int axis = 0; axis < 3; ++axis) coordinate(v[axis], field, ssv, axis);
  }
  void radius(double r, const char* field, std::size_t ssv) {
    if (r < 0) fail(field, ssv, -1, "is negative (" + number_text(r) + ")");
    coordinate(r, field, ssv);
  }

  static constexpr std::size_t kNoSsv = static_cast<std::size_t>(-1);

 private:
  [[noreturn]] void fail(const char* field, std::size_t ssv, int axis, const std::string& what) {
    std::string name = field;
    if (ssv != kNoSsv) {
      const std::size_t dot = name.find('.');
      name = name.substr(0, dot) + "[" + std::to_string(ssv) + "]" + name.substr(dot);
    }
    if (axis >= 0) name += std::string(".") + "xyz"[axis];
    throw plexus::Error("frame " + std::to_string(frame_) + ", object " + std::to_string(index_) +
                        " (id " + std::to_string(object_.id) + "): " + name + " " + what +
                        "; nothing of this frame was sent");
  }

  std::vector<unsigned char>& out_;
  std::int64_t frame_;
  std::size_t index_;
  const plexus::Obstacle& object_;
};

}  // namespace

ObstacleDatagrams::ObstacleDatagrams(std::size_t max_datagram_bytes) : max_bytes_(max_datagram_bytes) {
  if (max_bytes_ < kMinDatagramBytes || max_bytes_ > kMaxDatagramBytes)
    throw std::invalid_argument("max_datagram " + std::to_string(max_bytes_) + " outside [" +
                                std::to_string(kMinDatagramBytes) + ", " +
                                std::to_string(kMaxDatagramBytes) + "]");
}

std::size_t ObstacleDatagrams::size(std::size_t datagram) const {
  const std::size_t end = datagram + 1 < starts_.size() ? starts_[datagram + 1] : bytes_.size();
  return end - starts_[datagram];
}

std::size_t ObstacleDatagrams::room() const {
  return max_bytes_ - (bytes_.size() - starts_.back());
}

void ObstacleDatagrams::open_datagram(std::int64_t frame, double stamp, std::uint32_t frame_objects) {
  if (starts_.size() == kMaxDatagramsPerFrame)
    throw plexus::Error("frame " + std::to_string(frame) + " needs more than " +
                        std::to_string(kMaxDatagramsPerFrame) + " datagrams of " +
                        std::to_string(max_bytes_) + " bytes; nothing of this frame was sent");
  starts_.push_back(bytes_.size());
  put_u32(bytes_, kDatagramMagic);
  put_u16(bytes_, kDatagramVersion);
  put_u16(bytes_, static_cast<std::uint16_t>(starts_.size() - 1));  // datagram_index
  put_u16(bytes_, 0);                                               // datagram_count, patched
  put_u16(bytes_, 0);                                               // object_count, patched
  put_u32(bytes_, frame_objects);
  put_u64(bytes_, static_cast<std::uint64_t>(frame));
  put_f64(bytes_, stamp);
  open_objects_ = 0;
}

void ObstacleDatagrams::close_datagram() {
  patch_u16(bytes_, starts_.back() + kObjectCountOffset, open_objects_);
}

void ObstacleDatagrams::encode(std::int64_t frame, const plexus::Obstacles& obstacles) {
  bytes_.clear();
  starts_.clear();
  try {
    if (obstacles.objects.size() > std::numeric_limits<std::uint32_t>::max())
      throw plexus::Error("frame " + std::to_string(frame) + ": too many objects (" +
                          std::to_string(obstacles.objects.size()) + ")");
    const auto frame_objects = static_cast<std::uint32_t>(obstacles.objects.size());
    const double stamp = obstacles.stamp;
    const std::size_t capacity = max_bytes_ - kHeaderBytes;
    open_datagram(frame, stamp, frame_objects);

    for (std::size_t index = 0; index < obstacles.objects.size(); ++index) {
      const plexus::Obstacle& object = obstacles.objects[index];
      const std::size_t points = object.point_ssvs.size(), lines = object.line_ssvs.size();
      const std::size_t ssvs = points + lines;
      const auto ssv_bytes = [points](std::size_t ssv) {
        return ssv < points ? kPointSsvBytes : kLineSsvBytes;
      };
      // Writes SSVs [first, last) of the list "point-SSVs, then line-SSVs" as one record.
      const auto write_record = [&](std::size_t first, std::size_t last, std::size_t fragment) {
        RecordWriter writer(bytes_, frame, index, object);
        const std::size_t p0 = std::min(first, points), p1 = std::min(last, points);
        const std::size_t l0 = std::max(first, points) - points, l1 = std::max(last, points) - points;
        put_u64(bytes_, static_cast<std::uint64_t>(object.id));
        put_u8(bytes_, object.state == plexus::ObstacleState::real ? 1 : 0);
        put_u8(bytes_, last < ssvs ? kFlagMore : 0);
        put_u16(bytes_, static_cast<std::uint16_t>(fragment));
        put_u16(bytes_, static_cast<std::uint16_t>(p1 - p0));
        put_u16(bytes_, static_cast<std::uint16_t>(l1 - l0));
        writer.vector3(object.centroid, "centroid");
        writer.vector3(object.velocity, "velocity");
        for (std::size_t i = p0; i < p1; ++i) {
          writer.vector3(object.point_ssvs[i].center, "point_ssvs.center", i);
          writer.radius(object.point_ssvs[i].radius, "point_ssvs.radius", i);
        }
        for (std::size_t i = l0; i < l1; ++i) {
          writer.vector3(object.line_ssvs[i].p1, "line_ssvs.p1", i);
          writer.vector3(object.line_ssvs[i].p2, "line_ssvs.p2", i);
          writer.radius(object.line_ssvs[i].radius, "line_ssvs.radius", i);
        }
        ++open_objects_;
      };

      const std::size_t record = kRecordHeaderBytes + points * kPointSsvBytes + lines * kLineSsvBytes;
      if (record <= capacity) {  // a whole object never straddles datagrams
        if (record > room()) {
          close_datagram();
          open_datagram(frame, stamp, frame_objects);
        }
        write_record(0, ssvs, 0);
        continue;
      }
      // Too large for any datagram: fragments fill the rest of this datagram, then the next.
      std::size_t first = 0;
      for (std::size_t fragment = 0; first < ssvs; ++fragment) {
        if (fragment == kMaxFragments)
          throw plexus::Error("frame " + std::to_string(frame) + ", object " +
                              std::to_string(index) + " (id " + std::to_string(object.id) +
                              "): more than " + std::to_string(kMaxFragments) + " fragments");
        if (room() < kRecordHeaderBytes + ssv_bytes(first)) {
          close_datagram();
          open_datagram(frame, stamp, frame_objects);
        }
        std::size_t free_bytes = room() - kRecordHeaderBytes, last = first;
        while (last < ssvs && ssv_bytes(last) <= free_bytes) free_bytes -= ssv_bytes(last++);
        write_record(first, last, fragment);
        first = last;
      }
    }
    close_datagram();
    for (const std::size_t start : starts_)
      patch_u16(bytes_, start + kDatagramCountOffset, static_cast<std::uint16_t>(starts_.size()));
  } catch (...) {
    bytes_.clear();
    starts_.clear();
    throw;
  }
}

}  // namespace plexus::sinks
