// visual_odometry_bench.cpp — one visual-odometry frame (track, filter, rigid fit and its
// refinement, refill) on one thread: at 320 × 240 on seed 002's embedded walk (the hubo_ingress
// scene's lower camera, walking at 0.5 m/s with its sway; the frames are rendered before the
// timing), and at 640 × 480 on a blurred random texture shifting by one pixel per frame.
//
//   build/bench/visual_odometry_bench
#include <time.h>

#include <algorithm>
#include <optional>
#include <vector>

#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "hubo_ingress.hpp"
#include "visual_odometry.hpp"

namespace plexus::trackers {
namespace {

// This thread's CPU time: the machine is shared, so wall time carries other processes' load.
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

void BM_VisualOdometryHuboWalk320x240(benchmark::State& state) {
  cv::setNumThreads(1);
  plexus::sources::HuboIngressConfig config;
  config.start_y = 0.45;  // clear of the boxes (visual_odometry_walk_test's path)
  plexus::sources::HuboIngress scene(config);
  const PinholeIntrinsics k{config.camera.fx, config.camera.fy, config.camera.cx,
                            config.camera.cy};
  constexpr int kFrames = 90;  // 3 s, 1.5 m
  std::vector<cv::Mat> grays, depths;
  for (int i = 0; i < kFrames; ++i) {
    plexus::sources::HuboCameraFrame f;
    scene.render(1, std::uint64_t(i), f);
    cv::Mat gray, metres;
    cv::cvtColor(f.color, gray, cv::COLOR_BGR2GRAY);
    f.depth.convertTo(metres, CV_32F, 0.001);
    grays.push_back(gray);
    depths.push_back(metres);
    scene.advance(1.0 / 30, {0.5, 0.0});
  }
  std::optional<VisualOdometry> vo;
  int i = kFrames;
  std::vector<double> cpu_ms;
  for (auto _ : state) {
    if (i == kFrames) {  // the walk again, from a fresh odometry and its first frame
      state.PauseTiming();
      vo.emplace(VisualOdometryParams{});
      vo->process(grays[0], depths[0], k);
      i = 1;
      state.ResumeTiming();
    }
    const double start = thread_cpu_ms();
    const VoFrame out = vo->process(grays[i], depths[i], k);
    cpu_ms.push_back(thread_cpu_ms() - start);
    benchmark::DoNotOptimize(out.odom_from_camera.data());
    ++i;
  }
  // the figure is the median frame; the mean would carry the rare slow one
  std::nth_element(cpu_ms.begin(), cpu_ms.begin() + cpu_ms.size() / 2, cpu_ms.end());
  state.counters["median_cpu_ms"] = cpu_ms[cpu_ms.size() / 2];
}
BENCHMARK(BM_VisualOdometryHuboWalk320x240)->Unit(benchmark::kMillisecond);

void BM_VisualOdometryFrame(benchmark::State& state) {
  cv::setNumThreads(1);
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
