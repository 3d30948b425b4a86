// Tests of output_filtered: the three ports, the input's frame and stamp, labels only when
// asked for, and the size checks.
#include "plexus/filter_output.hpp"

#include <map>

#include <gtest/gtest.h>

#include "plexus/types/index_map.hpp"
#include "plexus/types/labels.hpp"

namespace plexus {
namespace {

// A StageContext that keeps what the stage outputs, by port.
class RecordingContext final : public StageContext {
 public:
  std::int64_t frame() const override { return 0; }
  const std::string& stage_id() const override { return id_; }
  Results& results() override { return results_; }
  void end_of_stream() override {}
  std::optional<plexus::Stamp> tick_stamp() const override { return std::nullopt; }
  void set_stamp(plexus::Stamp) override {}
  bool stop_requested() const override { return false; }
  std::shared_ptr<const void> raw_input(const std::string&, const char*) const override {
    return nullptr;
  }
  void raw_output(const std::string& port, const char* type,
                  std::shared_ptr<const void> value) override {
    outputs[port] = {type, std::move(value)};
  }
  template <class T>
  const T& get(const std::string& port) const {
    const auto& [type, value] = outputs.at(port);
    EXPECT_STREQ(type, PortTypeName<T>::value) << port;
    return *static_cast<const T*>(value.get());
  }
  std::map<std::string, std::pair<const char*, std::shared_ptr<const void>>> outputs;

 private:
  std::string id_ = "voxel";
  Results results_;
};

// Four input points in frame "camera" at stamp 2.5; points 0 and 2 kept, 1 and 3 dropped.
Cloud four_points() {
  Cloud c;
  c.frame_id = "camera";
  c.stamp = 2.5;
  for (int i = 0; i < 4; ++i) c.points.push_back(pcl::PointXYZ(i, 0, 1));
  return c;
}

FilteredPoints two_kept() {
  FilteredPoints f;
  f.points.push_back(pcl::PointXYZ(0, 0, 1));
  f.points.push_back(pcl::PointXYZ(2, 0, 1));
  f.labels = {7, 9};
  f.index_of = {0, -1, 1, -1};
  return f;
}

TEST(OutputFiltered, PublishesCloudLabelsAndIndexMapInTheInputsFrameAndStamp) {
  RecordingContext ctx;
  output_filtered(ctx, four_points(), true, two_kept(), "kept");
  ASSERT_EQ(ctx.outputs.size(), 3u);
  const Cloud& cloud = ctx.get<Cloud>("cloud");
  EXPECT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.points[1].x, 2.0f);
  EXPECT_EQ(cloud.frame_id, "camera");
  EXPECT_EQ(cloud.stamp, 2.5);
  const Labels& labels = ctx.get<Labels>("labels");
  EXPECT_EQ(labels.values, (std::vector<std::uint32_t>{7, 9}));
  EXPECT_EQ(labels.frame_id, "camera");
  EXPECT_EQ(labels.stamp, 2.5);
  const IndexMap& kept = ctx.get<IndexMap>("kept");
  EXPECT_EQ(kept.target, (std::vector<std::int32_t>{0, -1, 1, -1}));
  EXPECT_EQ(kept.target_size, 2u);
}

TEST(OutputFiltered, NoLabelsPortWithoutLabels) {
  RecordingContext ctx;
  FilteredPoints f = two_kept();
  f.labels.clear();
  output_filtered(ctx, four_points(), false, std::move(f), "voxel_of");
  EXPECT_EQ(ctx.outputs.count("labels"), 0u);
  EXPECT_EQ(ctx.get<IndexMap>("voxel_of").target_size, 2u);
  EXPECT_EQ(ctx.get<Cloud>("cloud").size(), 2u);
}

TEST(OutputFiltered, SizesThatDoNotFitTheInputAreABugNamingTheStage) {
  RecordingContext ctx;
  FilteredPoints short_map = two_kept();
  short_map.index_of.pop_back();
  try {
    output_filtered(ctx, four_points(), true, std::move(short_map), "kept");
    ADD_FAILURE() << "no error for 3 index entries and 4 points";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("voxel: 3 index entries for 4 input points"),
              std::string::npos)
        << e.what();
  }
  FilteredPoints one_label = two_kept();
  one_label.labels.pop_back();
  EXPECT_THROW(output_filtered(ctx, four_points(), true, std::move(one_label), "kept"),
               std::logic_error);
  EXPECT_TRUE(ctx.outputs.empty()) << "nothing published by a failed call";
}

}  // namespace
}  // namespace plexus
