// plexus/stamp.hpp — a time stamp in whole nanoseconds, the way ROS 2 keeps time.
//
//   plexus::Stamp s = 12.25;                         // from seconds, to the nearest nanosecond
//   plexus::Stamp t = s + 1.0 / 30;                  // a Stamp one frame later
//   double dt = t - s;                               // differences are seconds
//   std::int64_t ns = t.nanoseconds();               // exact, for the wire and for equality
//   auto u = plexus::Stamp::from_nanoseconds(1'700'000'000'123'456'789);
//
// Why not double seconds: near today's epoch (1.7e9 s) two doubles are 238 ns apart, so a ROS
// stamp (int32 s + uint32 ns) that passes through a double comes back up to 119 ns off, and a
// consumer that pairs messages by exact stamp (message_filters' ExactTime, tf at a stamp, our
// own pairing of a cloud and its pose) never finds its partner. A Stamp holds the nanoseconds
// exactly, so every stamp survives ROS → plexus → ROS and plexus → ROS → plexus, across
// processes too (issue 13).
//
// A Stamp converts to and from double seconds implicitly, because stamps are mostly copied and
// subtracted, and stage code reads as it did. What stays exact: copying, comparing two Stamps,
// Stamp ± seconds (rounded to the nanosecond once), nanoseconds(), comparing with seconds (by
// their nearest nanosecond). What does not: a stamp passed through a `double` variable on its
// way to another Stamp (write `plexus::Stamp` or `auto`).
#pragma once

#include <cstdint>

namespace plexus {

class Stamp {
 public:
  constexpr Stamp() = default;
  // Seconds, rounded to the nearest nanosecond from the double's exact value. Throws
  // plexus::Error for NaN, an infinity, or more than 292 years from 0 (int64 nanoseconds).
  Stamp(double seconds);  // NOLINT(google-explicit-constructor): see the header comment

  static constexpr Stamp from_nanoseconds(std::int64_t nanoseconds) {
    Stamp s;
    s.ns_ = nanoseconds;
    return s;
  }

  constexpr std::int64_t nanoseconds() const { return ns_; }
  double seconds() const { return static_cast<double>(ns_ / kPerSecond) +
                                  static_cast<double>(ns_ % kPerSecond) * 1e-9; }
  operator double() const { return seconds(); }  // NOLINT(google-explicit-constructor)

  Stamp& operator+=(double seconds);
  Stamp& operator-=(double seconds) { return *this += -seconds; }

  static constexpr std::int64_t kPerSecond = 1'000'000'000;

 private:
  std::int64_t ns_ = 0;
};

// The difference in seconds, from the exact difference in nanoseconds.
inline double operator-(Stamp a, Stamp b) {
  return static_cast<double>(a.nanoseconds() - b.nanoseconds()) * 1e-9;
}
inline Stamp operator+(Stamp a, double seconds) { return a += seconds; }
inline Stamp operator+(double seconds, Stamp a) { return a += seconds; }
inline Stamp operator-(Stamp a, double seconds) { return a -= seconds; }
inline double operator-(double seconds, Stamp a) { return seconds - a.seconds(); }

namespace detail {
// The order of a Stamp and seconds rounded to the nanosecond, as a Stamp made of them would
// hold them: -1, 0 or 1; seconds beyond a Stamp's range (±infinity, a sentinel) order by their
// sign; 2 for NaN (unordered).
int stamp_order(Stamp a, double seconds);
}  // namespace detail

// Two Stamps compare by their nanoseconds, a Stamp and seconds by the seconds' nearest
// nanosecond (so `cloud.stamp == 1.0 / 30` holds for a cloud stamped 1.0 / 30). The mixed
// overloads also keep either implicit conversion from making a comparison ambiguous.
#define PLEXUS_STAMP_COMPARISON(op, unordered)                                                \
  inline bool operator op(Stamp a, Stamp b) { return a.nanoseconds() op b.nanoseconds(); }  \
  inline bool operator op(Stamp a, double b) {                                               \
    const int order = detail::stamp_order(a, b);                                             \
    return order == 2 ? unordered : order op 0;                                              \
  }                                                                                          \
  inline bool operator op(double a, Stamp b) {                                               \
    const int order = detail::stamp_order(b, a);                                             \
    return order == 2 ? unordered : 0 op order;                                              \
  }
PLEXUS_STAMP_COMPARISON(==, false)
PLEXUS_STAMP_COMPARISON(!=, true)
PLEXUS_STAMP_COMPARISON(<, false)
PLEXUS_STAMP_COMPARISON(<=, false)
PLEXUS_STAMP_COMPARISON(>, false)
PLEXUS_STAMP_COMPARISON(>=, false)
#undef PLEXUS_STAMP_COMPARISON

}  // namespace plexus
