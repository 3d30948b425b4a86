// Tests of located diagnostics and the did-you-mean suggestion.
#include "plexus/diagnostics.hpp"

#include <gtest/gtest.h>

namespace plexus {
namespace {

TEST(DidYouMean, SuggestsTheClosestNameWithinReach) {
  EXPECT_EQ(did_you_mean("leef", {"leaf", "loop", "path"}), " (did you mean 'leaf'?)");
  EXPECT_EQ(did_you_mean("gian", {"gain", "delay_ms"}), " (did you mean 'gain'?)");  // swap
  EXPECT_EQ(did_you_mean("voxel_gird", {"voxel_grid", "crop_box"}),
            " (did you mean 'voxel_grid'?)");
}

TEST(DidYouMean, StaysQuietWhenNothingIsClose) {
  EXPECT_EQ(did_you_mean("zz", {"a", "source"}), "");
  EXPECT_EQ(did_you_mean("segmenter", {"leaf"}), "");
  EXPECT_EQ(did_you_mean("x", {}), "");
}

TEST(Diagnostics, FormatsFileLineColumnAndKeepsOrder) {
  Diagnostics d;
  EXPECT_TRUE(d.ok());
  d.error({"a.yaml", 3, 7}, "first");
  d.error({"--set 'x.y=1'", 1, 5}, "second");
  d.error({"whole.yaml"}, "third");
  EXPECT_FALSE(d.ok());
  EXPECT_EQ(d.text(),
            "a.yaml:3:7: error: first\n--set 'x.y=1':1:5: error: second\nwhole.yaml: error: third\n");
  PipelineError e(d);
  EXPECT_EQ(std::string(e.what()), d.text());
}

}  // namespace
}  // namespace plexus
