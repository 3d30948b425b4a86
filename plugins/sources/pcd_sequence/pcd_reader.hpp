// pcd_reader.hpp — a fast reader for PCD files: x, y, z and an optional `label` field.
//
//   plexus::sources::PcdReader reader;                 // keep it: its buffers are reused
//   pcl::PointCloud<pcl::PointXYZ> cloud;
//   std::vector<std::uint32_t> labels;
//   bool has_labels = reader.read("learn0.pcd", cloud, labels);
//   // cloud is width × height as in the file (NaN kept); labels[i] labels cloud[i] when
//   // has_labels, and is empty otherwise.
//
// pcl::io::loadPCDFile costs ~40 ms for one VGA file because it goes through a generic
// PCLPointCloud2 and field-mapping copies; replay needs a few milliseconds. This reader parses
// the header itself, reads the whole file with one read() into a buffer it reuses, and copies
// only the fields it needs. It supports DATA ascii, binary and binary_compressed (LZF, the
// fields stored one after another, "_" padding fields left out — PCL's layout; decoded by
// lzf_decompress below, faster than pcl::lzfDecompress), and gives the
// same values as loadPCDFile bit for bit. Every malformed input throws plexus::Error naming
// the file and what is wrong; sizes the header claims are checked against the file's bytes
// before anything of that size is allocated, and only a regular file of at most
// kMaxPcdFileBytes is read (a FIFO or a device is refused without blocking).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace plexus::sources {

// 1 GiB: a VGA frame of many fields is a few tens of MB; more is not a frame.
inline constexpr std::uint64_t kMaxPcdFileBytes = std::uint64_t{1} << 30;

enum class PcdDataFormat { ascii, binary, binary_compressed };
const char* to_string(PcdDataFormat format);

struct PcdField {
  std::string name;
  std::size_t size = 4;   // bytes of one element: 1, 2, 4 or 8
  char type = 'F';        // 'F' float, 'U' unsigned, 'I' signed
  std::size_t count = 1;  // elements per point
  std::size_t offset = 0; // bytes from the start of a point (binary layout)
  std::size_t bytes() const { return size * count; }
};

struct PcdHeader {
  std::string version;                // as written, e.g. "0.7"; empty when absent
  std::vector<PcdField> fields;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint64_t points = 0;
  std::array<float, 7> viewpoint{0, 0, 0, 1, 0, 0, 0};  // tx ty tz qw qx qy qz, as PCL stores it
  PcdDataFormat data = PcdDataFormat::binary;
  std::size_t data_offset = 0;        // bytes from the file start to the first data byte
  std::size_t point_step = 0;         // bytes of one point in the binary layout

  // The field of that name, or nullptr.
  const PcdField* find(const std::string& name) const;
};

// Parses the header at the start of `bytes` (the whole file or its beginning). `file` names
// the file in error messages. Throws plexus::Error for a header cut short (no DATA line, or
// a last line without '\n'), an unknown or malformed line, FIELDS, SIZE, TYPE, COUNT of
// different lengths, a missing FIELDS, SIZE, TYPE, WIDTH, HEIGHT or POINTS line, POINTS != WIDTH × HEIGHT, x, y or z missing or not single 4-byte floats, or a
// `label` field that is not a single U or I of 1, 2 or 4 bytes.
PcdHeader parse_pcd_header(const char* bytes, std::size_t size, const std::string& file);

// Decodes an LZF stream (the format of liblzf and pcl::lzfCompress) into `out`, which holds
// `out_capacity` bytes. Returns the number of bytes written, or 0 when the stream is corrupt
// or would not fit. Equal in result to pcl::lzfDecompress, about 1.6x as fast: it copies
// literals and back-references in 8-, 16- and 32-byte chunks where the buffers have room.
std::size_t lzf_decompress(const unsigned char* in, std::size_t in_size, unsigned char* out,
                           std::size_t out_capacity);

class PcdReader {
 public:
  // Reads `file` into `cloud` (width × height as in the file, NaN kept, sensor origin and
  // orientation from VIEWPOINT, is_dense false when any x, y or z is not finite). When the file
  // has a `label` field (U or I, 1, 2 or 4 bytes) fills `labels` with one value per point and
  // returns true; otherwise clears `labels` and returns false.
  bool read(const std::filesystem::path& file, pcl::PointCloud<pcl::PointXYZ>& cloud,
            std::vector<std::uint32_t>& labels);
  // The same from the `size` bytes of a whole file already in memory; `file` names it in
  // error messages (read() is read_file + decode; the fuzz target calls this directly).
  bool decode(const char* bytes, std::size_t size, const std::string& file,
              pcl::PointCloud<pcl::PointXYZ>& cloud, std::vector<std::uint32_t>& labels);

  // The header of the file read last.
  const PcdHeader& header() const { return header_; }

 private:
  void read_file(const std::filesystem::path& file);

  std::vector<char> file_bytes_;   // capacity reused across files; file_size_ bytes are valid
  std::size_t file_size_ = 0;
  std::vector<char> unpacked_;     // decompressed binary_compressed data, reused
  PcdHeader header_;
};

}  // namespace plexus::sources
