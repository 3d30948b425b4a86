// visual_odometry_bench.cpp — one visual-odometry frame (track, filter, rigid fit, refill) at
// 320 × 240 and at 640 × 480, on a blurred random texture shifted by one pixel per frame with
// a constant 2 m depth.
//
//   build/bench/visual_odometry_bench
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "visual_odometry.hpp"

namespace plexus::trackers {
namespace {

void BM_VisualOdometryFrame(benchmark::State& state) {
  const int w = int(state.range(0)), h = int(state.range(1));
  cv::Mat texture(h + 200, w + 200, CV_8UC1);
  cv::RNG rng(5);
  rng.fill(texture, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 2.0 * w / 640.0);
  cv::normalize(texture, texture, 0, 255, cv::NORM_MINMAX);
  const cv::Mat depth(h, w, CV_32FC1, cv::Scalar(2.0f));
  const double f = 525.0 * w / 640.0;
  const PinholeIntrinsics k{f, f, (w - 1) / 2.0, (h - 1) / 2.0};
  VisualOdometry vo{VisualOdometryParams{}};
  int shift = 0;
  vo.process(texture(cv::Rect(0, 0, w, h)).clone(), depth, k);
  for (auto _ : state) {
    shift = (shift + 1) % 200;
    state.PauseTiming();
    const cv::Mat gray = texture(cv::Rect(shift, shift / 2, w, h)).clone();
    state.ResumeTiming();
    const VoFrame out = vo.process(gray, depth, k);
    benchmark::DoNotOptimize(out.odom_from_camera.data());
  }
}
BENCHMARK(BM_VisualOdometryFrame)->Args({320, 240})->Args({640, 480})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace plexus::trackers

BENCHMARK_MAIN();
