// Boreas file I/O at real sizes: a 220k-point lidar .bin, a 400 x 3371 polar radar PNG,
// and the real 10790-row lidar_poses.csv (path as argv[1], default ../shared/data/...).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <random>
#include <vector>

#include "sensors/boreas/lidar_bin.h"
#include "sensors/boreas/pose_csv.h"
#include "sensors/boreas/radar_png.h"

namespace {

using whiteout::boreas::LidarScan;
using whiteout::boreas::RadarScan;

// Median milliseconds of `runs` calls (after one warm-up); false if a call failed.
bool Time(int runs, const std::function<bool()>& fn, double* median_ms) {
  std::vector<double> ms;
  for (int r = 0; r <= runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!fn()) return false;
    const auto t1 = std::chrono::steady_clock::now();
    if (r > 0) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  *median_ms = ms[ms.size() / 2];
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() /
                       ("whiteout_boreas_io_bench." + std::to_string(static_cast<long>(getpid())));
  fs::create_directories(dir);
  std::mt19937 rng(2022);
  std::uniform_real_distribution<float> u(-100.f, 100.f);
  std::uniform_int_distribution<int> byte(0, 255);

  LidarScan lidar;
  lidar.stamp_us = 1628184886518266;
  for (int i = 0; i < 220000; ++i) lidar.points.push_back({u(rng), u(rng), u(rng), 0.5f, float(i % 128), u(rng) * 5e-4f});
  RadarScan radar;
  radar.num_bins = 3360;
  for (int a = 0; a < 400; ++a) {
    radar.azimuth_times_us.push_back(1628184886301599 + 625 * a);
    radar.encoder.push_back(static_cast<uint16_t>(a * 14));
    radar.valid.push_back(255);
  }
  radar.stamp_us = radar.azimuth_times_us[199];
  // Speckle-like power: mostly low values, so PNG compression sees realistic entropy.
  for (int i = 0; i < 400 * 3360; ++i) radar.power.push_back(static_cast<uint8_t>(byte(rng) / 4));

  int status = 0;
  double ms = 0;
  fs::path lidar_path, radar_path;
  if (Time(10, [&] { auto p = whiteout::boreas::WriteLidarBin(lidar, dir); lidar_path = p.ok() ? *p : fs::path(); return p.ok(); }, &ms))
    std::printf("lidar .bin write, 220000 points: median %.2f ms\n", ms);
  else status = 1;
  if (Time(10, [&] { return whiteout::boreas::ReadLidarBin(lidar_path, whiteout::sensors::AlphaPrimeLidarModel()).ok(); }, &ms))
    std::printf("lidar .bin read + validate, 220000 points: median %.2f ms\n", ms);
  else status = 1;
  if (Time(5, [&] { auto p = whiteout::boreas::WriteRadarPng(radar, dir); radar_path = p.ok() ? *p : fs::path(); return p.ok(); }, &ms))
    std::printf("radar PNG write, 400 x 3371: median %.2f ms\n", ms);
  else status = 1;
  if (Time(5, [&] { return whiteout::boreas::ReadRadarPng(radar_path, whiteout::sensors::BoreasRadarModelByDate(radar.stamp_us)).ok(); }, &ms))
    std::printf("radar PNG read, 400 x 3371: median %.2f ms\n", ms);
  else status = 1;

  const fs::path csv = argc > 1 ? fs::path(argv[1])
                                : fs::path("../shared/data/boreas-gt/boreas-2021-08-05-13-34/applanix/lidar_poses.csv");
  size_t rows = 0;
  if (fs::exists(csv)) {
    if (Time(5, [&] { auto p = whiteout::boreas::ReadPoseCsv(csv); rows = p.ok() ? p->size() : 0; return p.ok(); }, &ms))
      std::printf("pose CSV read, %zu rows (%s): median %.2f ms\n", rows, csv.filename().c_str(), ms);
    else status = 1;
  } else {
    std::printf("pose CSV read: skipped, %s not found\n", csv.c_str());
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  if (status) std::fprintf(stderr, "boreas_io_bench: a read or write failed\n");
  return status;
}
