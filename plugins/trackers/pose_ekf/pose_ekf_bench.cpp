// pose_ekf_bench.cpp — EKF updates per second: in order (a gyro, odometry and a visual pose,
// each predict + update), and a visual pose 100 ms late that rewinds and replays.
//
//   build/bench/pose_ekf_bench
#include <benchmark/benchmark.h>

#include "pose_ekf.hpp"

namespace plexus::trackers {
namespace {

void BM_InOrderUpdates(benchmark::State& state) {
  PoseEkf ekf{PoseEkfParams{}};
  const Eigen::Matrix3d R = Eigen::Vector3d(9e-4, 9e-4, 3e-4).asDiagonal();
  double t = 0;
  for (auto _ : state) {
    t += 0.005;
    ekf.add(PoseEkfMeasurement::yaw_rate(t, 0.1, 4e-4));
    ekf.add(PoseEkfMeasurement::velocity(t, 0.4, 0.1, 2.5e-3, 1e-2));
    ekf.add(PoseEkfMeasurement::pose(t, ekf.state()(0), ekf.state()(1), ekf.state()(2), R));
    benchmark::DoNotOptimize(ekf.state().data());
  }
  state.SetItemsProcessed(3 * state.iterations());  // items/s = updates/s
}
BENCHMARK(BM_InOrderUpdates);

// 200 Hz gyro + 100 Hz odometry between 5 Hz visual poses 100 ms late: each visual replays
// 30 measurements. Items are measurements, the replayed ones not counted again.
void BM_DelayedVisual(benchmark::State& state) {
  PoseEkf ekf{PoseEkfParams{}};
  const Eigen::Matrix3d R = Eigen::Vector3d(9e-4, 9e-4, 3e-4).asDiagonal();
  double t = 0;
  for (auto _ : state) {
    for (int i = 0; i < 40; ++i) {
      t += 0.005;
      ekf.add(PoseEkfMeasurement::yaw_rate(t, 0.1, 4e-4));
      if (i % 2 == 0) ekf.add(PoseEkfMeasurement::velocity(t, 0.4, 0.1, 2.5e-3, 1e-2));
    }
    const PoseEkfEstimate e = ekf.estimate_at(t - 0.1);
    ekf.add(PoseEkfMeasurement::pose(t - 0.1, e.x(0), e.x(1), e.x(2), R));
    benchmark::DoNotOptimize(ekf.state().data());
  }
  state.SetItemsProcessed(61 * state.iterations());
}
BENCHMARK(BM_DelayedVisual);

}  // namespace
}  // namespace plexus::trackers

BENCHMARK_MAIN();
