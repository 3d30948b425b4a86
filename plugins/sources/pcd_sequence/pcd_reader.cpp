// pcd_reader.cpp — the PCD header parser and the ascii / binary / binary_compressed bodies.
#include "pcd_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>

#include "plexus/error.hpp"

namespace plexus::sources {

const char* to_string(PcdDataFormat format) {
  switch (format) {
    case PcdDataFormat::ascii: return "ascii";
    case PcdDataFormat::binary: return "binary";
    case PcdDataFormat::binary_compressed: return "binary_compressed";
  }
  return "?";
}

const PcdField* PcdHeader::find(const std::string& name) const {
  for (const auto& field : fields)
    if (field.name == name) return &field;
  return nullptr;
}

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw plexus::Error(file + ": " + what);
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// Splits a line at spaces, tabs and carriage returns.
void split(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

// A header line for an error message: at most 60 characters, non-printables as '?'.
std::string quoted(std::string_view line) {
  std::string out = "'";
  for (std::size_t i = 0; i < line.size() && i < 60; ++i)
    out += (line[i] >= 32 && line[i] < 127) ? line[i] : '?';
  if (line.size() > 60) out += "...";
  return out + "'";
}

template <class T>
bool parse_integer(std::string_view s, T& out) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}

// Like strtof (correctly rounded, "nan" and "inf" accepted), which is what PCL's
// istringstream >> float comes down to; from_chars only refuses a leading '+'.
template <class T>
bool parse_real(std::string_view s, T& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}

std::string field_description(const PcdField& f) {
  return std::string("TYPE ") + f.type + " SIZE " + std::to_string(f.size) + " COUNT " +
         std::to_string(f.count);
}

[[noreturn]] void fail_label(std::int64_t value, std::uint64_t point, const std::string& file) {
  fail(file, "label of point " + std::to_string(point) + " is " + std::to_string(value) +
                 ", outside 0.." + std::to_string(std::numeric_limits<std::uint32_t>::max()));
}

inline std::uint32_t label_from_integer(std::int64_t value, std::uint64_t point,
                                        const std::string& file) {
  if (value < 0 || value > std::numeric_limits<std::uint32_t>::max()) fail_label(value, point, file);
  return static_cast<std::uint32_t>(value);
}

// Reads one binary label element of the type the header validated.
inline std::int64_t binary_label(const char* p, const PcdField& f) {
  switch (f.size) {
    case 1: {
      if (f.type == 'U') return static_cast<std::uint8_t>(*p);
      return static_cast<std::int8_t>(*p);
    }
    case 2: {
      std::uint16_t u;
      std::memcpy(&u, p, 2);
      if (f.type == 'U') return u;
      return static_cast<std::int16_t>(u);
    }
    default: {
      std::uint32_t u;
      std::memcpy(&u, p, 4);
      if (f.type == 'U') return u;
      return static_cast<std::int32_t>(u);
    }
  }
}

}  // namespace

std::size_t lzf_decompress(const unsigned char* ip, std::size_t in_size, unsigned char* op,
                           std::size_t out_capacity) {
  // The liblzf format: a control byte below 32 starts a run of ctrl + 1 literal bytes; any
  // other starts a back-reference of length (ctrl >> 5) + 2 (the 7 case adds the next byte)
  // at distance ((ctrl & 31) << 8) + next byte + 1 behind the output position.
  //
  // Speed: fixed-size copies where both buffers have room for them. A chunk may write past
  // the run's end; the bytes past it are rewritten by what follows before anything reads them
  // (reads only look behind the write position). A back-reference at a distance below 8 is a
  // repeating pattern, so after its first 8 bytes it can copy from a multiple of its distance.
  const unsigned char* const in_end = ip + in_size;
  unsigned char* const out_begin = op;
  unsigned char* const out_end = op + out_capacity;
  while (ip < in_end) {
    const unsigned int ctrl = *ip++;
    if (ctrl < 32) {
      const std::size_t len = ctrl + 1;
      if (len > static_cast<std::size_t>(out_end - op) || len > static_cast<std::size_t>(in_end - ip))
        return 0;
      if (in_end - ip >= 32 && out_end - op >= 32) std::memcpy(op, ip, 32);
      else std::memcpy(op, ip, len);
      op += len;
      ip += len;
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (len == 7) {
      if (ip == in_end) return 0;
      len += *ip++;
    }
    if (ip == in_end) return 0;
    const std::size_t distance = (static_cast<std::size_t>(ctrl & 31) << 8) + *ip++ + 1;
    len += 2;
    if (len > static_cast<std::size_t>(out_end - op) ||
        distance > static_cast<std::size_t>(op - out_begin))
      return 0;
    const unsigned char* ref = op - distance;
    if (static_cast<std::size_t>(out_end - op) < len + 16) {
      for (std::size_t i = 0; i < len; ++i) op[i] = ref[i];
    } else if (distance >= 16) {
      for (std::size_t i = 0; i < len; i += 16) std::memcpy(op + i, ref + i, 16);
    } else if (distance >= 8) {
      for (std::size_t i = 0; i < len; i += 8) std::memcpy(op + i, ref + i, 8);
    } else {
      for (std::size_t i = 0; i < 8; ++i) op[i] = ref[i];
      std::size_t period = distance;
      while (period < 8) period += distance;
      for (std::size_t i = 8; i < len; i += 8) std::memcpy(op + i, op + i - period, 8);
    }
    op += len;
  }
  return static_cast<std::size_t>(op - out_begin);
}

PcdHeader parse_pcd_header(const char* bytes, std::size_t size, const std::string& file) {
  PcdHeader header;
  std::vector<std::string_view> names, sizes, types, counts;
  std::optional<std::uint64_t> width, height, points;
  bool have_data = false;
  std::vector<std::string_view> tokens;

  std::size_t pos = 0;
  int line_number = 0;
  while (pos < size && !have_data) {
    ++line_number;
    const char* eol = static_cast<const char*>(std::memchr(bytes + pos, '\n', size - pos));
    if (eol == nullptr)
      fail(file, "truncated header: the file ends inside header line " +
                     std::to_string(line_number) + ", after " + std::to_string(size) + " bytes");
    const std::size_t end = static_cast<std::size_t>(eol - bytes);
    const std::string_view line(bytes + pos, end - pos);
    pos = end + 1;

    split(line, tokens);
    if (tokens.empty() || tokens[0].front() == '#') continue;
    const std::string_view key = tokens[0];
    const std::string where = "header line " + std::to_string(line_number) + " " + quoted(line);
    auto values = [&] { return std::vector<std::string_view>(tokens.begin() + 1, tokens.end()); };
    auto one_integer = [&](std::optional<std::uint64_t>& out) {
      std::uint64_t v = 0;
      if (tokens.size() != 2 || !parse_integer(tokens[1], v))
        fail(file, "bad header: " + where + " needs one non-negative integer");
      out = v;
    };

    if (key == "VERSION") {
      if (tokens.size() > 1) header.version = std::string(tokens[1]);
    } else if (key == "FIELDS" || key == "COLUMNS") {
      names = values();
    } else if (key == "SIZE") {
      sizes = values();
    } else if (key == "TYPE") {
      types = values();
    } else if (key == "COUNT") {
      counts = values();
    } else if (key == "WIDTH") {
      one_integer(width);
    } else if (key == "HEIGHT") {
      one_integer(height);
    } else if (key == "POINTS") {
      one_integer(points);
    } else if (key == "VIEWPOINT") {
      if (tokens.size() != 8) fail(file, "bad header: " + where + " needs 7 numbers");
      for (std::size_t i = 0; i < 7; ++i)
        if (!parse_real(tokens[i + 1], header.viewpoint[i]))
          fail(file, "bad header: " + where + " holds a value that is not a number");
    } else if (key == "DATA") {
      if (tokens.size() != 2) fail(file, "bad header: " + where + " needs one format");
      if (tokens[1] == "ascii") header.data = PcdDataFormat::ascii;
      else if (tokens[1] == "binary") header.data = PcdDataFormat::binary;
      else if (tokens[1] == "binary_compressed") header.data = PcdDataFormat::binary_compressed;
      else
        fail(file, "bad header: " + where +
                       " names an unknown format (expected ascii, binary or binary_compressed)");
      header.data_offset = pos;
      have_data = true;
    } else {
      fail(file, "bad header: unknown " + where);
    }
  }

  if (!have_data)
    fail(file, "truncated header: the file ends after " + std::to_string(size) +
                   " bytes without a DATA line");
  auto missing = [&](const char* what) { fail(file, std::string("bad header: no ") + what + " line"); };
  if (names.empty()) missing("FIELDS");
  if (sizes.empty()) missing("SIZE");
  if (types.empty()) missing("TYPE");
  if (!width) missing("WIDTH");
  if (!height) missing("HEIGHT");
  if (!points) missing("POINTS");
  auto same_length = [&](const std::vector<std::string_view>& v, const char* what) {
    if (v.size() != names.size())
      fail(file, "bad header: " + std::to_string(names.size()) + " FIELDS but " +
                     std::to_string(v.size()) + " " + what + " values");
  };
  same_length(sizes, "SIZE");
  same_length(types, "TYPE");
  if (!counts.empty()) same_length(counts, "COUNT");

  std::size_t offset = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    PcdField f;
    f.name = std::string(names[i]);
    const std::string which = "field " + f.name + ": ";
    if (!parse_integer(sizes[i], f.size) || (f.size != 1 && f.size != 2 && f.size != 4 && f.size != 8))
      fail(file, "bad header: " + which + "SIZE '" + std::string(sizes[i]) + "' is not 1, 2, 4 or 8");
    if (types[i].size() != 1 || (types[i][0] != 'F' && types[i][0] != 'U' && types[i][0] != 'I'))
      fail(file, "bad header: " + which + "TYPE '" + std::string(types[i]) + "' is not F, U or I");
    f.type = types[i][0];
    if (f.type == 'F' && f.size != 4 && f.size != 8)
      fail(file, "bad header: " + which + "a float of SIZE " + std::to_string(f.size));
    if (!counts.empty() && (!parse_integer(counts[i], f.count) || f.count == 0 || f.count > (1u << 20)))
      fail(file, "bad header: " + which + "COUNT '" + std::string(counts[i]) + "' is not a positive integer");
    f.offset = offset;
    offset += f.bytes();
    header.fields.push_back(std::move(f));
  }
  header.point_step = offset;

  if (*width > std::numeric_limits<std::uint32_t>::max() ||
      *height > std::numeric_limits<std::uint32_t>::max())
    fail(file, "bad header: WIDTH or HEIGHT beyond 2^32");
  header.width = static_cast<std::uint32_t>(*width);
  header.height = static_cast<std::uint32_t>(*height);
  header.points = *points;
  if (header.points != *width * *height)
    fail(file, "size mismatch: POINTS " + std::to_string(header.points) + " but WIDTH " +
                   std::to_string(*width) + " x HEIGHT " + std::to_string(*height) + " = " +
                   std::to_string(*width * *height));
  if (header.points > std::numeric_limits<std::size_t>::max() / 2 / header.point_step)
    fail(file, "bad header: " + std::to_string(header.points) + " points cannot be held");

  for (const char* axis : {"x", "y", "z"}) {
    const PcdField* f = header.find(axis);
    if (f == nullptr) {
      std::string list;
      for (const auto& field : header.fields) list += (list.empty() ? "" : " ") + field.name;
      fail(file, std::string("no ") + axis + " field (FIELDS " + list + ")");
    }
    if (f->type != 'F' || f->size != 4 || f->count != 1)
      fail(file, std::string("field ") + axis + " must be TYPE F SIZE 4 COUNT 1, found " +
                     field_description(*f));
  }
  if (const PcdField* f = header.find("label")) {
    if (f->type == 'F' || f->size == 8 || f->count != 1)
      fail(file, "field label must be a single U or I of SIZE 1, 2 or 4, found " +
                     field_description(*f));
  }
  return header;
}

void PcdReader::read_file(const std::filesystem::path& file) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it.
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT) fail(file.string(), "no such file");
    fail(file.string(), std::string("cannot open: ") + std::strerror(err));
  }
  struct CloseOnExit {
    int fd;
    ~CloseOnExit() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail(file.string(), std::string("cannot stat: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail(file.string(), "not a regular file (a FIFO, device, socket or folder)");
  if (static_cast<std::uint64_t>(st.st_size) > kMaxPcdFileBytes)
    fail(file.string(), "holds " + std::to_string(st.st_size) + " bytes, more than the " +
                            std::to_string(kMaxPcdFileBytes) + " a frame's PCD file may have");
  file_size_ = static_cast<std::size_t>(st.st_size);
  if (file_bytes_.size() < file_size_) file_bytes_.resize(file_size_);
  std::size_t done = 0;
  while (done < file_size_) {
    const ssize_t n = ::read(fd, file_bytes_.data() + done, file_size_ - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(file.string(), std::string("read failed: ") + std::strerror(errno));
    if (n == 0) break;  // the file shrank while being read
    done += static_cast<std::size_t>(n);
  }
  file_size_ = done;
}

bool PcdReader::read(const std::filesystem::path& path, pcl::PointCloud<pcl::PointXYZ>& cloud,
                     std::vector<std::uint32_t>& labels) {
  read_file(path);
  return decode(file_bytes_.data(), file_size_, path.string(), cloud, labels);
}

bool PcdReader::decode(const char* bytes, std::size_t size, const std::string& file,
                       pcl::PointCloud<pcl::PointXYZ>& cloud, std::vector<std::uint32_t>& labels) {
  header_ = parse_pcd_header(bytes, size, file);
  const PcdHeader& h = header_;
  const std::size_t n = static_cast<std::size_t>(h.points);
  const PcdField& fx = *h.find("x");
  const PcdField& fy = *h.find("y");
  const PcdField& fz = *h.find("z");
  const PcdField* fl = h.find("label");

  cloud.sensor_origin_ = Eigen::Vector4f(h.viewpoint[0], h.viewpoint[1], h.viewpoint[2], 0.0f);
  cloud.sensor_orientation_ =
      Eigen::Quaternionf(h.viewpoint[3], h.viewpoint[4], h.viewpoint[5], h.viewpoint[6]);
  // Called once the data is known to hold n points, so a header claiming billions of points
  // is an error about the data, not an allocation failure.
  auto allocate = [&] {
    cloud.resize(h.width, h.height);
    if (fl != nullptr) labels.resize(n);
    else labels.clear();
  };

  const char* data = bytes + h.data_offset;
  const std::size_t available = size - h.data_offset;

  if (h.data == PcdDataFormat::binary) {
    const std::size_t expected = n * h.point_step;
    if (available < expected)
      fail(file, "truncated binary data: expected " + std::to_string(expected) +
                     " bytes after the header, found " + std::to_string(available));
    allocate();
    for (std::size_t i = 0; i < n; ++i) {
      const char* p = data + i * h.point_step;
      auto& q = cloud.points[i];
      std::memcpy(&q.x, p + fx.offset, 4);
      std::memcpy(&q.y, p + fy.offset, 4);
      std::memcpy(&q.z, p + fz.offset, 4);
    }
    if (fl != nullptr)
      for (std::size_t i = 0; i < n; ++i)
        labels[i] = label_from_integer(binary_label(data + i * h.point_step + fl->offset, *fl), i, file);
  } else if (h.data == PcdDataFormat::binary_compressed) {
    // PCL's layout: compressed size, uncompressed size (little-endian uint32), then LZF data
    // that unpacks to each field's values for all points, field after field, without the
    // "_" padding fields.
    if (available < 8)
      fail(file, "truncated binary_compressed data: expected 8 bytes of sizes after the header, found " +
                     std::to_string(available));
    std::uint32_t compressed = 0, uncompressed = 0;
    std::memcpy(&compressed, data, 4);
    std::memcpy(&uncompressed, data + 4, 4);
    std::size_t expected = 0;
    std::vector<std::size_t> starts(h.fields.size(), 0);
    for (std::size_t k = 0; k < h.fields.size(); ++k) {
      if (h.fields[k].name == "_") continue;
      starts[k] = expected;
      expected += h.fields[k].bytes() * n;
    }
    if (uncompressed != expected)
      fail(file, "compressed size inconsistent: the data says it unpacks to " +
                     std::to_string(uncompressed) + " bytes, but " + std::to_string(n) +
                     " points of these FIELDS need " + std::to_string(expected));
    if (available - 8 < compressed)
      fail(file, "truncated binary_compressed data: expected " + std::to_string(compressed) +
                     " compressed bytes after the header, found " + std::to_string(available - 8));
    // An LZF stream grows at most 88-fold (3 bytes for a 264-byte back-reference).
    if (expected > 88 * static_cast<std::size_t>(compressed) + 8)
      fail(file, "compressed size inconsistent: " + std::to_string(compressed) +
                     " compressed bytes cannot unpack to the " + std::to_string(expected) +
                     " bytes the data says");
    if (unpacked_.size() < expected) unpacked_.resize(expected);
    allocate();
    if (expected > 0) {
      const std::size_t got =
          lzf_decompress(reinterpret_cast<const unsigned char*>(data + 8), compressed,
                         reinterpret_cast<unsigned char*>(unpacked_.data()), expected);
      if (got != expected)
        fail(file, "compressed size inconsistent: " + std::to_string(compressed) +
                       " compressed bytes unpack to " + std::to_string(got) + " bytes, not the " +
                       std::to_string(expected) + " the data says (corrupt LZF stream)");
    }
    auto column = [&](const PcdField& f) {
      return unpacked_.data() + starts[static_cast<std::size_t>(&f - h.fields.data())];
    };
    const char* xs = column(fx);
    const char* ys = column(fy);
    const char* zs = column(fz);
    for (std::size_t i = 0; i < n; ++i) {
      auto& q = cloud.points[i];
      std::memcpy(&q.x, xs + 4 * i, 4);
      std::memcpy(&q.y, ys + 4 * i, 4);
      std::memcpy(&q.z, zs + 4 * i, 4);
    }
    if (fl != nullptr) {
      const char* ls = column(*fl);
      for (std::size_t i = 0; i < n; ++i)
        labels[i] = label_from_integer(binary_label(ls + fl->size * i, *fl), i, file);
    }
  } else {
    // One point per non-blank line, each element of each field one token.
    std::size_t tokens_per_point = 0, ix = 0, iy = 0, iz = 0, il = 0;
    for (const auto& f : h.fields) {
      if (&f == &fx) ix = tokens_per_point;
      if (&f == &fy) iy = tokens_per_point;
      if (&f == &fz) iz = tokens_per_point;
      if (&f == fl) il = tokens_per_point;
      tokens_per_point += f.count;
    }
    auto truncated = [&](std::size_t found) {
      fail(file, "truncated ascii data: expected " + std::to_string(n) + " points, found " +
                     std::to_string(found));
    };
    // Each value takes at least 2 bytes ("0 " or "0\n", the last newline optional), so fewer
    // bytes cannot hold n points.
    if ((available + 1) / 2 / tokens_per_point < n) {
      std::size_t lines = 0;
      std::vector<std::string_view> tokens;
      for (std::size_t pos = 0; pos < available;) {
        const char* eol = static_cast<const char*>(std::memchr(data + pos, '\n', available - pos));
        const std::size_t end = eol ? static_cast<std::size_t>(eol - data) : available;
        split(std::string_view(data + pos, end - pos), tokens);
        lines += tokens.empty() ? 0 : 1;
        pos = end + 1;
      }
      truncated(lines);
    }
    allocate();
    std::vector<std::string_view> tokens;
    std::size_t pos = 0, point = 0;
    std::size_t line_number = 0;
    for (const char* c = bytes; c < data; ++c) line_number += (*c == '\n');
    while (pos < available) {
      ++line_number;
      const char* eol = static_cast<const char*>(std::memchr(data + pos, '\n', available - pos));
      const std::size_t end = eol ? static_cast<std::size_t>(eol - data) : available;
      const std::string_view line(data + pos, end - pos);
      pos = eol ? end + 1 : available;
      split(line, tokens);
      if (tokens.empty()) continue;
      auto where = [&] { return "line " + std::to_string(line_number); };
      if (point == n)
        fail(file, "ascii data has more points than POINTS " + std::to_string(n) + " (" + where() + ")");
      if (tokens.size() != tokens_per_point)
        fail(file, "malformed ascii data: " + where() + " has " + std::to_string(tokens.size()) +
                       " values, FIELDS and COUNT need " + std::to_string(tokens_per_point));
      auto& q = cloud.points[point];
      if (!parse_real(tokens[ix], q.x) || !parse_real(tokens[iy], q.y) || !parse_real(tokens[iz], q.z))
        fail(file, "malformed ascii data: " + where() + " holds an x, y or z that is not a number");
      if (fl != nullptr) {
        std::int64_t v = 0;
        if (!parse_integer(tokens[il], v))
          fail(file, "malformed ascii data: " + where() + " holds a label '" + std::string(tokens[il]) +
                         "' that is not an integer");
        const std::int64_t hi = fl->type == 'U' ? (std::int64_t{1} << (8 * fl->size)) - 1
                                                : (std::int64_t{1} << (8 * fl->size - 1)) - 1;
        const std::int64_t lo = fl->type == 'U' ? 0 : -(std::int64_t{1} << (8 * fl->size - 1));
        if (v < lo || v > hi)
          fail(file, "malformed ascii data: " + where() + " holds a label " + std::to_string(v) +
                         " outside its TYPE " + fl->type + " SIZE " + std::to_string(fl->size));
        labels[point] = label_from_integer(v, point, file);
      }
      ++point;
    }
    if (point < n) truncated(point);
  }

  cloud.is_dense = true;
  for (const auto& q : cloud.points)
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
      cloud.is_dense = false;
      break;
    }
  return fl != nullptr;
}

}  // namespace plexus::sources
