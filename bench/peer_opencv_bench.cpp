// Peers measured in the same run on the same images: OpenCV's histogram
// and Sobel filter, pinned to one thread (cv::setNumThreads(1)) beside the
// one-thread histvs rows, and on two threads beside the two-thread ones.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "bench_images.hpp"

namespace histvs::bench {

namespace {

void calcHist(benchmark::State& state, int w, int h, int bins, int threads) {
  cv::setNumThreads(threads);
  const cv::Mat& im = benchImages(w, h).current;
  cv::Mat hist;
  const int channels[] = {0};
  const int sizes[] = {bins};
  const float range[] = {0, 256};
  const float* ranges[] = {range};
  for (auto _ : state) {
    cv::calcHist(&im, 1, channels, cv::Mat(), hist, 1, sizes, ranges);
    benchmark::DoNotOptimize(hist.data);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

void sobel(benchmark::State& state, int w, int h, int threads) {
  cv::setNumThreads(threads);
  const cv::Mat& im = benchImages(w, h).current;
  cv::Mat dx, dy;
  for (auto _ : state) {
    cv::Sobel(im, dx, CV_32F, 1, 0);
    cv::Sobel(im, dy, CV_32F, 0, 1);
    benchmark::DoNotOptimize(dx.data);
    benchmark::DoNotOptimize(dy.data);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

bool registerAll() {
  for (auto [w, h] : {std::pair{320, 240}, {640, 480}, {1280, 960}}) {
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    for (int threads : {1, 2}) {
      const std::string t = "/threads:" + std::to_string(threads);
      for (int bins : {16, 32, 64, 128})
        benchmark::RegisterBenchmark(("peer/opencv_calchist/size:" + size + "/bins:" + std::to_string(bins) + t).c_str(),
                                     [=](benchmark::State& s) { calcHist(s, w, h, bins, threads); })
            ->Unit(benchmark::kMicrosecond)
            ->UseRealTime();
      benchmark::RegisterBenchmark(("peer/opencv_sobel/size:" + size + t).c_str(),
                                   [=](benchmark::State& s) { sobel(s, w, h, threads); })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
    }
  }
  return true;
}

const bool registered = registerAll();

}  // namespace

}  // namespace histvs::bench
