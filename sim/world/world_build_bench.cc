// Benchmark: build the world along the real 8 km Glen Shields route (2021-08-05 lidar
// ground truth) in both seasons and report build time, triangles, objects and ray rate.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/base/data_root.h"
#include "sensors/boreas/pose_csv.h"
#include "sim/world/world.h"

int main(int argc, char** argv) {
  using namespace whiteout;
  const auto path = BenchDataRoot(argc, argv) /
                    "boreas-gt/boreas-2021-08-05-13-34/applanix/lidar_poses.csv";
  auto poses = boreas::ReadPoseCsv(path);
  if (!poses.ok()) {
    std::fprintf(stderr, "world_build_bench: %s\n", poses.error().message.c_str());
    return 1;
  }
  sim::WorldConfig config;
  config.origin_enu = poses->front().T_enu_sensor.Translation();
  for (const auto& p : *poses) config.centerline_enu.push_back(p.T_enu_sensor.Translation());
  for (sim::Season season : {sim::Season::kSummer, sim::Season::kWinter}) {
    config.season = season;
    const auto t0 = std::chrono::steady_clock::now();
    auto world = sim::World::Build(config);
    const auto t1 = std::chrono::steady_clock::now();
    if (!world.ok()) {
      std::fprintf(stderr, "world_build_bench: %s\n", world.error().message.c_str());
      return 1;
    }
    // Horizontal rays from route points, to gauge the query rate.
    const int n_rays = 200000;
    const auto& cl = config.centerline_enu;
    int hits = 0;
    for (int i = 0; i < n_rays; ++i) {
      const Eigen::Vector3d o = cl[(static_cast<size_t>(i) * 7919) % cl.size()] - config.origin_enu;
      const double a = i * 0.0137, e = -0.3 + 0.35 * ((i * 37) % 128) / 128.0;
      const Eigen::Vector3f d(std::cos(a) * std::cos(e), std::sin(a) * std::cos(e), std::sin(e));
      if ((*world)->FirstHit(o.cast<float>(), d, 0.5f, 300.f)) ++hits;
    }
    const auto t2 = std::chrono::steady_clock::now();
    const double build_s = std::chrono::duration<double>(t1 - t0).count();
    const double ray_s = std::chrono::duration<double>(t2 - t1).count();
    std::printf("world %s: %zu route poses, build %.2f s, %zu triangles, %zu objects, "
                "%.2f Mrays/s single thread (%.0f%% hit)\n",
                season == sim::Season::kSummer ? "summer" : "winter", cl.size(), build_s,
                (*world)->num_triangles(), (*world)->objects().size(), n_rays / ray_s / 1e6,
                100.0 * hits / n_rays);
  }
  return 0;
}
