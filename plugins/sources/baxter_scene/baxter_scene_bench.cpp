// baxter_scene_bench.cpp — time to build and ray-cast one VGA frame of the Baxter scene, with
// the ground truth (target: well under the 33 ms of a 30 Hz frame, on one core).
#include <vector>

#include <benchmark/benchmark.h>

#include "baxter_scene.hpp"

namespace plexus::sources {
namespace {

void BM_BaxterSceneVgaFrame(benchmark::State& state) {
  const BaxterScene scene(BaxterSceneConfig{});
  BaxterRenderer renderer(PinholeCamera{});
  DepthModel depth;
  depth.dropout = 0.01;
  std::vector<ScenePrimitive> shapes;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  std::uint64_t frame = 0;
  for (auto _ : state) {
    const double t = static_cast<double>(frame % 300) / 30.0;
    const JointState joints = scene.joints_at(t);
    scene.primitives_at(t, joints, shapes);
    renderer.render(shapes, scene.config(), depth, frame, cloud, labels);
    const CollisionPoints truth = scene.truth(shapes, t);
    benchmark::DoNotOptimize(cloud.points.data());
    benchmark::DoNotOptimize(truth.arms.data());
    ++frame;
  }
  state.SetItemsProcessed(state.iterations());
}

// The ground truth alone: the analytic nearest pairs of both arms.
void BM_BaxterSceneTruth(benchmark::State& state) {
  const BaxterScene scene(BaxterSceneConfig{});
  std::vector<ScenePrimitive> shapes;
  std::uint64_t frame = 0;
  for (auto _ : state) {
    const double t = static_cast<double>(frame % 300) / 30.0;
    scene.primitives_at(t, scene.joints_at(t), shapes);
    benchmark::DoNotOptimize(scene.truth(shapes, t).arms.data());
    ++frame;
  }
}

BENCHMARK(BM_BaxterSceneVgaFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BaxterSceneTruth)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace plexus::sources
BENCHMARK_MAIN();
