// g1_room_bench.cpp — one tick of the G1 room at the default resolution (160 × 120): the
// simulation of 1/15 s with its streams and the ray cast of the camera frame, while walking.
//   build/bench/g1_room_bench
#include <benchmark/benchmark.h>

#include "g1_room.hpp"

namespace plexus::sources {
namespace {

void BM_G1RoomTick(benchmark::State& state) {
  G1RoomConfig config;
  config.camera = camera_from_fov(160, 120, 87.0 * 3.14159265358979 / 180.0,
                                  58.0 * 3.14159265358979 / 180.0);
  G1Room room(config);
  G1RoomStreams streams;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::uint64_t frame = 0;
  for (auto _ : state) {
    streams.clear();
    room.advance(static_cast<double>(frame) / 15.0, {0.1, 0.3}, streams);
    room.render(frame, cloud);
    benchmark::DoNotOptimize(cloud.points.data());
    ++frame;
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK(BM_G1RoomTick)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace plexus::sources
BENCHMARK_MAIN();
