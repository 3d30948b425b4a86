// plexus/stamp.cpp — seconds to whole nanoseconds, exactly (see plexus/stamp.hpp).
#include "plexus/stamp.hpp"

#include <cmath>
#include <string>

#include "plexus/error.hpp"

namespace plexus {
namespace {

// |seconds| below this fits int64 nanoseconds with room for the rounding (2^63 ns ≈ 292 years).
constexpr double kLimitSeconds = 9.2e9;

// The nearest whole nanosecond to `seconds`: the integer seconds and the fraction apart, since
// seconds * 1e9 itself rounds to 256 ns near today's epoch.
std::int64_t nanoseconds_of(double seconds, const char* what) {
  if (!std::isfinite(seconds) || std::abs(seconds) >= kLimitSeconds)
    throw Error(std::string(what) + " " + std::to_string(seconds) +
                " s is not a stamp: plexus stamps are finite and within 292 years of 0");
  const double whole = std::floor(seconds);
  const double fraction = seconds - whole;  // exact: both are within a factor 2 of each other
  return static_cast<std::int64_t>(whole) * Stamp::kPerSecond +
         static_cast<std::int64_t>(std::llround(fraction * 1e9));
}

}  // namespace

namespace detail {
int stamp_order(Stamp a, double seconds) {
  if (std::isnan(seconds)) return 2;
  if (std::abs(seconds) >= kLimitSeconds) return seconds > 0 ? -1 : 1;
  const std::int64_t b = nanoseconds_of(seconds, "seconds compared with");
  return a.nanoseconds() < b ? -1 : (a.nanoseconds() > b ? 1 : 0);
}
}  // namespace detail

Stamp::Stamp(double seconds) : ns_(nanoseconds_of(seconds, "a stamp of")) {}

Stamp& Stamp::operator+=(double seconds) {
  ns_ += nanoseconds_of(seconds, "a stamp moved by");
  return *this;
}

}  // namespace plexus
