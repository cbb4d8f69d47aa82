// Benchmark: Alpha-Prime sweeps along the real Glen Shields route (2021-08-05 ground
// truth, default world: seed 1, summer), with the sensor moving along the real poses.
// Reports sweeps per second, points per sweep, and the same under snow.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>

#include "core/base/data_root.h"
#include "sensors/boreas/pose_csv.h"
#include "sim/lidar/lidar_simulator.h"
#include "sim/weather/weather.h"
#include "sim/world/traffic.h"
#include "sim/world/world.h"

namespace {

using whiteout::geometry::SE3;

}  // namespace

int main(int argc, char** argv) {
  using namespace whiteout;
  auto poses = boreas::ReadPoseCsv(BenchDataRoot(argc, argv) /
                                   "boreas-gt/boreas-2021-08-05-13-34/applanix/lidar_poses.csv");
  if (!poses.ok()) {
    std::fprintf(stderr, "lidar_bench: %s\n", poses.error().message.c_str());
    return 1;
  }
  sim::WorldConfig wc;
  wc.origin_enu = poses->front().T_enu_sensor.Translation();
  for (const auto& p : *poses) wc.centerline_enu.push_back(p.T_enu_sensor.Translation());
  auto world = sim::World::Build(wc);
  if (!world.ok()) {
    std::fprintf(stderr, "lidar_bench: %s\n", world.error().message.c_str());
    return 1;
  }
  const SE3 T_local_enu(geometry::SO3(), -wc.origin_enu);
  // Ground-truth lidar pose at any time: interpolated on SE(3) between records.
  auto pose_at = [&](double t_s) {
    const int64_t t_us = static_cast<int64_t>(std::llround(t_s * 1e6));
    auto it = std::lower_bound(poses->begin(), poses->end(), t_us,
                               [](const boreas::PoseRecord& r, int64_t t) { return r.t_us < t; });
    if (it == poses->begin()) return T_local_enu * it->T_enu_sensor;
    if (it == poses->end()) return T_local_enu * poses->back().T_enu_sensor;
    const auto& a = *(it - 1);
    const auto& b = *it;
    const double u = double(t_us - a.t_us) / double(b.t_us - a.t_us);
    const SE3 d = a.T_enu_sensor.Inverse() * b.T_enu_sensor;
    return T_local_enu * a.T_enu_sensor * SE3::Exp(u * d.Log());
  };
  struct Case {
    const char* name;
    const char* weather;
    const char* blocked;
  };
  const Case cases[] = {{"clear", "clear", nullptr},
                        {"snow 0.5 mm/h", "snow:0.5", nullptr},
                        {"snow 2.5 mm/h", "snow:2.5", nullptr},
                        {"snow 10 mm/h", "snow:10", nullptr},
                        {"rain 10 mm/h", "rain:10", nullptr},
                        {"fog alpha 0.03", "fog:0.03", nullptr},
                        {"clear, 90 deg blocked", "clear", "45:90"}};
  const int kSweeps = 40;
  for (const Case& c : cases) {
    sim::LidarConfig lc;
    lc.weather = *sim::ParseWeather(c.weather);
    if (c.blocked) {
      const auto b = *sim::ParseBlockedSector(c.blocked);
      lc.weather.blocked_from_deg = b.from_deg;
      lc.weather.blocked_width_deg = b.width_deg;
    }
    sim::LidarSimulator lidar(**world, lc);
    size_t points = 0, particle = 0, near5 = 0;
    std::vector<sim::LidarEchoSource> src;
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    for (int i = 0; i < kSweeps; ++i) {
      const auto& rec = (*poses)[static_cast<size_t>(100 + i * 250) % poses->size()];
      const auto scan = lidar.Sweep(rec.t_us, pose_at, static_cast<uint64_t>(i), &src);
      points += scan.points.size();
      for (size_t j = 0; j < src.size(); ++j) {
        if (src[j] == sim::LidarEchoSource::kSurface) continue;
        ++particle;
        const auto& p = scan.points[j];
        near5 += p.x * p.x + p.y * p.y + p.z * p.z < 25.f;
      }
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu_ms = 1e3 * double(std::clock() - c0) / CLOCKS_PER_SEC / kSweeps;
    std::printf("lidar_bench %s: %d sweeps in %.2f s = %.1f sweeps/s, %.0f ms CPU/sweep, %.0f points/sweep "
                "(%.0f from particles/fog, %.0f%% of them within 5 m; world %zu triangles)\n",
                c.name, kSweeps, s, kSweeps / s, cpu_ms, double(points) / kSweeps,
                double(particle) / kSweeps, particle ? 100.0 * near5 / particle : 0.0,
                (*world)->num_triangles());
  }
  // With traffic (whiteout sim --traffic): cars both ways, pedestrians, cyclists along the
  // whole drive, each firing meeting them at its own time.
  {
    std::vector<sim::EgoSample> ego;
    for (size_t i = 0; i < poses->size(); i += 10)
      ego.push_back({(*poses)[i].t_us * 1e-6, (T_local_enu * (*poses)[i].T_enu_sensor).Translation()});
    auto traffic = sim::Traffic::Generate(**world, sim::TrafficConfig{}, ego, poses->front().t_us * 1e-6,
                                          poses->back().t_us * 1e-6, 1);
    if (!traffic.ok()) {
      std::fprintf(stderr, "lidar_bench: %s\n", traffic.error().message.c_str());
      return 1;
    }
    sim::LidarSimulator lidar(**world, sim::LidarConfig{}, traffic->get());
    size_t points = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    for (int i = 0; i < kSweeps; ++i) {
      const auto& rec = (*poses)[static_cast<size_t>(100 + i * 250) % poses->size()];
      points += lidar.Sweep(rec.t_us, pose_at, static_cast<uint64_t>(i)).points.size();
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu_ms = 1e3 * double(std::clock() - c0) / CLOCKS_PER_SEC / kSweeps;
    std::printf("lidar_bench clear, traffic: %d sweeps in %.2f s = %.1f sweeps/s, %.0f ms CPU/sweep, "
                "%.0f points/sweep (%zu agents along the drive)\n",
                kSweeps, s, kSweeps / s, cpu_ms, double(points) / kSweeps, (*traffic)->agents().size());
  }
  // The realism options: the far scene (blocks behind the first row out to 200 m) with
  // mixed pixels, and RADIATE's HDL-32E, clear.
  wc.hinterland_m = 200;
  const auto tb = std::chrono::steady_clock::now();
  auto far_world = sim::World::Build(wc);
  if (!far_world.ok()) {
    std::fprintf(stderr, "lidar_bench: %s\n", far_world.error().message.c_str());
    return 1;
  }
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tb).count();
  for (const bool hdl32 : {false, true}) {
    sim::LidarConfig lc = hdl32 ? sim::Hdl32eConfig() : sim::LidarConfig{};
    lc.mixed_pixels = true;
    sim::LidarSimulator lidar(**far_world, lc);
    size_t points = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kSweeps; ++i) {
      const auto& rec = (*poses)[static_cast<size_t>(100 + i * 250) % poses->size()];
      points += lidar.Sweep(rec.t_us, pose_at, static_cast<uint64_t>(i)).points.size();
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("lidar_bench %s, far scene, mixed pixels: %d sweeps in %.2f s = %.1f sweeps/s, "
                "%.0f points/sweep (world %zu triangles, built in %.1f s)\n",
                hdl32 ? "HDL-32E" : "clear", kSweeps, s, kSweeps / s, double(points) / kSweeps,
                (*far_world)->num_triangles(), build_s);
  }
  return 0;
}
