// plexus/playlist.hpp — the order a recorded source hands out its frames: once, or looping,
// with stamps that never run back (pcd_sequence, depth_images).
//
//   playlist_.reset(files.size(), loop, first_stamp, last_stamp, 1.0 / 30);   // in configure()
//   const std::optional<std::size_t> i = playlist_.next();                     // in process()
//   if (!i) { ctx.end_of_stream(); return; }
//   cloud->stamp = playlist_.on_this_lap(stamp_of_file[*i]);
//
// next() advances before the frame is read, so with on_error: skip_frame a broken file is
// skipped rather than read for ever. Each lap adds the recording's span plus one frame step to
// its stamps: lap 1 starts one step after lap 0 ended.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

namespace plexus {

class Playlist {
 public:
  // `size` frames stamped `first_stamp` .. `last_stamp`; `lone_step` is the frame step of a
  // recording of one frame, where no step can be measured.
  void reset(std::size_t size, bool loop, double first_stamp, double last_stamp,
             double lone_step) {
    size_ = size;
    loop_ = loop;
    const double span = last_stamp - first_stamp;
    lap_shift_ = span + (size > 1 ? span / static_cast<double>(size - 1) : lone_step);
    next_ = 0;
    lap_ = 0;
  }

  // The index of the next frame, or nothing when a recording played once has ended.
  std::optional<std::size_t> next() {
    if (next_ == size_) {
      if (!loop_ || size_ == 0) return std::nullopt;
      next_ = 0;
      ++lap_;
    }
    return next_++;
  }

  // A frame's recorded `stamp`, moved to the lap now playing.
  double on_this_lap(double stamp) const { return stamp + static_cast<double>(lap_) * lap_shift_; }

 private:
  std::size_t size_ = 0;
  bool loop_ = false;
  double lap_shift_ = 0.0;
  std::size_t next_ = 0;
  std::int64_t lap_ = 0;
};

}  // namespace plexus
