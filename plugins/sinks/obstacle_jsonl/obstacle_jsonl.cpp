// obstacle_jsonl.cpp — JSON line formatting (std::to_chars) and the whole-line file writer.
#include "obstacle_jsonl.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>

#include "plexus/error.hpp"

namespace plexus::sinks {

namespace {

std::string io_error(const char* what, const std::filesystem::path& path, int err) {
  return std::string("cannot ") + what + " '" + path.string() +
         "': " + std::strerror(err);
}

template <class Vector>
void write_vector(JsonLineBuilder& b, const Vector& v, const std::string& what) {
  b.raw("[");
  b.number(v.x(), what);
  b.raw(",");
  b.number(v.y(), what);
  b.raw(",");
  b.number(v.z(), what);
  b.raw("]");
}

}  // namespace

void JsonLineBuilder::refuse(double v, const std::string& what) const {
  throw Error(sink_ + ": frame " + std::to_string(frame_) + ", " + what + " is " +
              (std::isnan(v) ? "NaN" : "infinite") +
              " — JSON has no such number; nothing was written for this frame");
}

void JsonLineBuilder::integer(std::int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  line_.append(buf, r.ptr);
}

void JsonLineBuilder::number(double v, const std::string& what) {
  if (!std::isfinite(v)) refuse(v, what);
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  line_.append(buf, r.ptr);
}

void JsonLineBuilder::number(float v, const std::string& what) {
  if (!std::isfinite(v)) refuse(v, what);
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  line_.append(buf, r.ptr);
}

void JsonLineBuilder::vector(const Eigen::Vector3d& v, const std::string& what) {
  write_vector(*this, v, what);
}

void JsonLineBuilder::vector(const Eigen::Vector3f& v, const std::string& what) {
  write_vector(*this, v, what);
}

std::string obstacles_json_line(std::int64_t frame, const Obstacles& obstacles) {
  JsonLineBuilder b("obstacle_jsonl", frame);
  b.raw("{\"frame\": ");
  b.integer(frame);
  b.raw(", \"stamp\": ");
  b.number(obstacles.stamp, "the stamp");
  b.raw(", \"obstacles\": [");
  bool first_object = true;
  for (const Obstacle& o : obstacles.objects) {
    const std::string who = "obstacle " + std::to_string(o.id) + ": ";
    if (!first_object) b.raw(", ");
    first_object = false;
    b.raw("{\"id\": ");
    b.integer(o.id);
    b.raw(", \"state\": \"");
    b.raw(to_string(o.state));
    b.raw("\", \"centroid\": ");
    b.vector(o.centroid, who + "the centroid");
    b.raw(", \"parts\": [");
    bool first_part = true;
    for (std::size_t i = 0; i < o.point_ssvs.size(); ++i) {
      const PointSsv& s = o.point_ssvs[i];
      const std::string part = who + "point-SSV " + std::to_string(i);
      if (!first_part) b.raw(", ");
      first_part = false;
      b.raw("{\"shape\": \"point\", \"center\": ");
      b.vector(s.center, part + " center");
      b.raw(", \"radius\": ");
      b.number(s.radius, part + " radius");
      b.raw("}");
    }
    for (std::size_t i = 0; i < o.line_ssvs.size(); ++i) {
      const LineSsv& s = o.line_ssvs[i];
      const std::string part = who + "line-SSV " + std::to_string(i);
      if (!first_part) b.raw(", ");
      first_part = false;
      b.raw("{\"shape\": \"line\", \"p1\": ");
      b.vector(s.p1, part + " p1");
      b.raw(", \"p2\": ");
      b.vector(s.p2, part + " p2");
      b.raw(", \"radius\": ");
      b.number(s.radius, part + " radius");
      b.raw("}");
    }
    b.raw("]}");
  }
  b.raw("]}\n");
  return b.take();
}

JsonlFile::JsonlFile(std::filesystem::path path) : path_(std::move(path)) {
  std::error_code ec;
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path(), ec);
  if (ec)
    throw Error("cannot create the folder '" + path_.parent_path().string() +
                "': " + ec.message());
  do {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  } while (fd_ < 0 && errno == EINTR);
  if (fd_ < 0) throw Error(io_error("open", path_, errno));
}

JsonlFile::~JsonlFile() {
  if (fd_ >= 0) ::close(fd_);
}

void JsonlFile::append(const std::string& line) {
  if (fd_ < 0) throw Error("'" + path_.string() + "' is already closed");
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      // Cut a partly written line off again, so the file only ever holds whole lines.
      if (done > 0 && ::ftruncate(fd_, static_cast<off_t>(size_)) != 0) {
        throw Error(io_error("write to", path_, err) + " (and cutting the partial line failed: " +
                    std::strerror(errno) + ")");
      }
      throw Error(io_error("write to", path_, err));
    }
    done += static_cast<std::size_t>(n);
  }
  size_ += line.size();
}

void JsonlFile::close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  // EINVAL/EROFS: a special file (a FIFO, /dev/null) that cannot be synchronised.
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    const int err = errno;
    ::close(fd);
    throw Error(io_error("fsync", path_, err));
  }
  if (::close(fd) != 0) throw Error(io_error("close", path_, errno));
}

}  // namespace plexus::sinks
