// plexus/sample_stream.hpp — which samples of a stamped stream a source delivers on a tick.
//
//   plexus::SampleCursor cursor(stamps);           // increasing sample stamps, seconds
//   // each tick, in process():
//   if (cursor.done()) return ctx.end_of_stream();  // ran dry: empty from then on
//   const plexus::SampleBatch b = cursor.next(ctx.tick_stamp(), delay);
//   if (!ctx.tick_stamp()) ctx.set_stamp(b.to);      // no clock: this stream stamps the tick
//   for (std::size_t i = b.begin; i < b.end; ++i) emit(sample[i]);
//
// A tick is one frame of the pipeline's clock (docs/architecture.md §5). A stream faster than
// the clock (an IMU at 200 Hz) delivers the batch of samples stamped in (previous tick, this
// tick]; a slower one (a 5 Hz localisation) an empty batch on most ticks. A sample that
// arrives `delay` seconds after its stamp (a localisation's latency) is delivered on the first
// tick at or after stamp + delay, still with its own stamp: the consumer fuses it where it
// belongs. The first tick delivers everything up to its stamp. Without a clock (the stream is
// the clock, or the pipeline names none) each tick takes the next sample alone.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "plexus/error.hpp"

namespace plexus {

struct SampleBatch {
  std::size_t begin = 0;  // the samples [begin, end) of the stream
  std::size_t end = 0;
  double from = -std::numeric_limits<double>::infinity();  // the previous tick's stamp
  double to = 0.0;                                         // this tick's
  bool empty() const { return begin == end; }
};

class SampleCursor {
 public:
  SampleCursor() = default;
  explicit SampleCursor(std::vector<double> stamps) : stamps_(std::move(stamps)) {}

  // Every sample has been delivered.
  bool done() const { return next_ == stamps_.size(); }
  std::size_t size() const { return stamps_.size(); }

  // With a clock, the samples whose stamp + delay is at most `tick`, not delivered before;
  // without (`tick` empty), the next sample alone, `to` its stamp. Needs !done() without a
  // clock. Throws plexus::Error when `tick` is earlier than the previous one (time ran back).
  SampleBatch next(std::optional<double> tick, double delay = 0.0) {
    if (!tick) return take(stamps_.at(next_), 0.0);
    return take(*tick, delay);
  }

 private:
  SampleBatch take(double tick, double delay) {
    if (tick < last_tick_)
      throw Error("the tick's stamp " + std::to_string(tick) + " s is before the previous " +
                  "tick's " + std::to_string(last_tick_) + " s: time ran back");
    SampleBatch b;
    b.from = last_tick_;
    b.to = tick;
    b.begin = next_;
    while (next_ < stamps_.size() && stamps_[next_] + delay <= tick) ++next_;
    b.end = next_;
    last_tick_ = tick;
    return b;
  }

  std::vector<double> stamps_;
  std::size_t next_ = 0;
  double last_tick_ = -std::numeric_limits<double>::infinity();
};

}  // namespace plexus
