// playlist_test.cpp — the frame order of recorded sources: once, or looping with stamps that
// keep increasing by one frame step across the lap.
#include <gtest/gtest.h>

#include "plexus/playlist.hpp"

namespace {

TEST(Playlist, PlaysOnceThenEnds) {
  plexus::Playlist p;
  p.reset(3, false, 10.0, 10.2, 0.05);
  EXPECT_EQ(p.next(), 0u);
  EXPECT_EQ(p.next(), 1u);
  EXPECT_EQ(p.next(), 2u);
  EXPECT_FALSE(p.next());
  EXPECT_FALSE(p.next());
  EXPECT_DOUBLE_EQ(p.on_this_lap(10.1), 10.1);
}

TEST(Playlist, LoopsWithTheNextLapOneStepAfterTheLast) {
  plexus::Playlist p;
  p.reset(3, true, 10.0, 10.2, 0.05);  // a step of 0.1 s
  for (int i = 0; i < 3; ++i) p.next();
  EXPECT_EQ(p.next(), 0u);
  EXPECT_NEAR(p.on_this_lap(10.0), 10.3, 1e-12);  // 0.1 s after 10.2
  for (int i = 0; i < 3; ++i) p.next();
  EXPECT_NEAR(p.on_this_lap(10.2), 10.8, 1e-12);  // third lap
}

TEST(Playlist, OneFrameLoopsByItsLoneStep) {
  plexus::Playlist p;
  p.reset(1, true, 5.0, 5.0, 0.05);
  p.next();
  p.next();
  EXPECT_NEAR(p.on_this_lap(5.0), 5.05, 1e-12);
}

}  // namespace
