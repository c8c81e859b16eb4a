// MarkerMapTexture point sampling vs OpenCV's cv::aruco::drawPlanarBoard drawing the same board
// (the tutorial's 5x7 GridBoard at 1 px per mm: both produce the identical 240x340 image, see
// tests/markers/test_marker_map_texture.cpp), and the reflectance lookup the renderer calls per sample.
#include <benchmark/benchmark.h>

#include <opencv2/aruco.hpp>

#include "armcal/markers/marker_map.hpp"
#include "armcal/markers/marker_map_texture.hpp"

namespace {

armcal::MarkerMap gridBoardMap() {
  auto map = armcal::makeGridMap("gb", "DICT_6X6_250", 5, 7, 0, 0.04, 0.05, 0.05, false);
  for (auto& m : map.markers) {  // move the origin to OpenCV's board corner (top-left of id 0)
    m.x += 0.12;
    m.y -= 0.17;
  }
  return map;
}

void BM_ArmcalTextureImage(benchmark::State& state) {
  const armcal::MarkerMap map = gridBoardMap();
  const armcal::MarkerMapTexture texture(map, armcal::PlaneBounds{0.0, -0.34, 0.24, 0.0});
  const double ppm = 1000.0 * static_cast<double>(state.range(0));
  const int w = static_cast<int>(0.24 * ppm), h = static_cast<int>(0.34 * ppm);
  cv::Mat img(h, w, CV_8UC1);
  for (auto _ : state) {
    for (int v = 0; v < h; ++v) {
      auto* row = img.ptr<uchar>(v);
      for (int u = 0; u < w; ++u)
        row[u] = static_cast<uchar>(255 * texture.reflectance((u + 0.5) / ppm, -(v + 0.5) / ppm));
    }
    benchmark::DoNotOptimize(img.data);
  }
  state.SetItemsProcessed(state.iterations() * w * h);
}
BENCHMARK(BM_ArmcalTextureImage)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);

void BM_OpenCvDrawPlanarBoard(benchmark::State& state) {
  const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_6X6_250);
  const auto board = cv::aruco::GridBoard::create(5, 7, 0.04f, 0.01f, dict);
  const int k = static_cast<int>(state.range(0));
  cv::Mat img;
  for (auto _ : state) {
    cv::aruco::drawPlanarBoard(board, cv::Size(240 * k, 340 * k), img, 0, 1);
    benchmark::DoNotOptimize(img.data);
  }
  state.SetItemsProcessed(state.iterations() * 240 * k * 340 * k);
}
BENCHMARK(BM_OpenCvDrawPlanarBoard)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
