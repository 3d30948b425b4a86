// stamp_test.cpp — plexus::Stamp keeps whole nanoseconds: epoch stamps that a double cannot
// hold survive, seconds round to the nearest nanosecond, bad seconds are errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "plexus/error.hpp"
#include "plexus/stamp.hpp"

namespace {

using plexus::Stamp;

TEST(Stamp, KeepsEveryNanosecondOfAnEpochStamp) {
  // 1.7e9 s + 123456789 ns: doubles there are 238 ns apart, so +1 ns is the same double.
  const Stamp a = Stamp::from_nanoseconds(1'700'000'000'123'456'789);
  const Stamp b = Stamp::from_nanoseconds(1'700'000'000'123'456'790);
  ASSERT_EQ(a.seconds(), b.seconds());
  EXPECT_NE(a, b);
  EXPECT_LT(a, b);
  EXPECT_DOUBLE_EQ(b - a, 1e-9);
  const Stamp copy = a;
  EXPECT_EQ(copy.nanoseconds(), 1'700'000'000'123'456'789);
}

TEST(Stamp, SecondsRoundToTheNearestNanosecondOfTheDoublesExactValue) {
  EXPECT_EQ(Stamp(12.25).nanoseconds(), 12'250'000'000);
  EXPECT_EQ(Stamp(1.0 / 30).nanoseconds(), 33'333'333);
  EXPECT_EQ(Stamp(-0.5).nanoseconds(), -500'000'000);
  EXPECT_EQ(Stamp(-1e-9).nanoseconds(), -1);
  // The double nearest 1305031102.175304 (a TUM stamp) is 1305031102.17530393600463867...
  // seconds * 1e9 would round to 256 ns there; the split into whole seconds does not.
  EXPECT_EQ(Stamp(1305031102.175304).nanoseconds(), 1'305'031'102'175'303'936);
}

TEST(Stamp, SecondsOfAWholeNanosecondRoundTripThroughTheStamp) {
  for (double s : {0.0, 0.1, 12.25, 1305031102.175304, 1.7e9 + 0.5}) {
    EXPECT_EQ(Stamp(s).seconds(), s) << s;
  }
  // 1/30 s is no whole nanosecond: the Stamp holds 33333333 ns, which compares equal to the
  // seconds it was made of, though its seconds() are another double.
  const Stamp third = 1.0 / 30;
  EXPECT_NE(third.seconds(), 1.0 / 30);
  EXPECT_EQ(third, 1.0 / 30);
  EXPECT_EQ(1.0 / 30, third);
}

TEST(Stamp, MovesBySecondsAndSubtractsToSeconds) {
  Stamp s = Stamp::from_nanoseconds(1'700'000'000'000'000'001);
  const Stamp later = s + 0.5;
  EXPECT_EQ(later.nanoseconds(), 1'700'000'000'500'000'001);
  EXPECT_EQ((later - 0.5).nanoseconds(), s.nanoseconds());
  EXPECT_DOUBLE_EQ(later - s, 0.5);
  s += 1e-9;
  EXPECT_EQ(s.nanoseconds(), 1'700'000'000'000'000'002);
}

TEST(Stamp, ComparesWithSecondsByTheirNearestNanosecond) {
  const Stamp s = 2.5;
  EXPECT_TRUE(s == 2.5);
  EXPECT_TRUE(s == 2.5 + 1e-12);  // the same nanosecond
  EXPECT_TRUE(s < 2.5 + 1e-9);
  EXPECT_TRUE(2.0 <= s);
  EXPECT_FALSE(s > 2.5);
  const double d = s;
  EXPECT_EQ(d, 2.5);
  // Sentinels beyond a Stamp's range order by their sign; NaN is unordered.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(s > -inf);
  EXPECT_TRUE(s < inf);
  EXPECT_TRUE(-inf < s);
  EXPECT_TRUE(s < 1e30);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(s == nan);
  EXPECT_TRUE(s != nan);
  EXPECT_FALSE(s < nan);
  EXPECT_FALSE(nan >= s);
}

TEST(Stamp, NonFiniteOrOutOfRangeSecondsAreErrors) {
  EXPECT_THROW(Stamp(std::numeric_limits<double>::quiet_NaN()), plexus::Error);
  EXPECT_THROW(Stamp(std::numeric_limits<double>::infinity()), plexus::Error);
  EXPECT_THROW(Stamp(1e10), plexus::Error);
  Stamp s;
  EXPECT_THROW(s += std::nan(""), plexus::Error);
  EXPECT_EQ(s.nanoseconds(), 0);
}

}  // namespace
