// Radar sweeps per second over a procedural World along a synthetic street, full Boreas
// resolution (400 x 3360), on all cores. `whiteout bench` runs it.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <memory>

#include "sim/radar/radar_simulator.h"
#include "sim/radar/world_radar_scene.h"
#include "sim/route/route.h"
#include "sim/world/sweep_scene.h"
#include "sim/world/traffic.h"
#include "sim/world/world.h"

using namespace whiteout;
using namespace whiteout::sim;

int main() {
  SyntheticRouteConfig rc;
  rc.waypoints_en = {{0, 0}, {80, 0}, {160, 20}, {240, 20}};
  rc.cruise_speed_mps = 10;
  // Boreas extrinsics (from boreas-calib), inlined: the bench runs outside runfiles.
  rc.calibration.T_applanix_lidar =
      geometry::SE3(geometry::SO3::RotZ(M_PI / 2), Eigen::Vector3d(0, 0, 0.45));
  rc.calibration.T_radar_lidar = geometry::SE3(
      geometry::SO3::FromMatrix((Eigen::Matrix3d() << 0.99922785, 0.03928988, 0, 0.03928988,
                                 -0.99922785, 0, 0, 0, -1).finished()),
      Eigen::Vector3d(0, 0, 0.21));
  rc.calibration.has_radar_lidar = true;
  auto route = MakeSyntheticRoute(rc);
  if (!route) { std::fprintf(stderr, "%s\n", route.error().message.c_str()); return 1; }
  // The corridor world, then the far scene (--far-scene: blocks behind the first row out
  // to 200 m, distributed-target returns).
  for (const int variant : {0, 1, 2}) {  // corridor, far scene, corridor with traffic
    const bool far = variant == 1, with_traffic = variant == 2;
    WorldConfig wc;
    wc.centerline_enu = route->centerline_enu;
    wc.origin_enu = route->centerline_enu.front();
    if (far) wc.hinterland_m = 200;
    const auto tb = std::chrono::steady_clock::now();
    auto world = World::Build(wc);
    if (!world) { std::fprintf(stderr, "%s\n", world.error().message.c_str()); return 1; }
    const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tb).count();
    WorldRadarScene static_scene(**world);
    std::unique_ptr<Traffic> traffic;
    if (with_traffic) {
      const geometry::SE3 T_le(geometry::SO3(), -wc.origin_enu);
      std::vector<EgoSample> ego;
      for (int64_t t = route->trajectory.begin_us(); t <= route->trajectory.end_us(); t += 100000)
        ego.push_back({t * 1e-6, T_le * route->trajectory.LidarStateAt(t).T_enu_sensor.Translation()});
      auto generated = Traffic::Generate(**world, TrafficConfig{}, ego, route->trajectory.begin_us() * 1e-6,
                                         route->trajectory.end_us() * 1e-6, 1);
      if (!generated) { std::fprintf(stderr, "%s\n", generated.error().message.c_str()); return 1; }
      traffic = std::move(*generated);
    }
    RadarConfig rcfg = RadarConfig::BoreasCir304();
    rcfg.extended_surfaces = rcfg.facade_multipath = far;
    auto sim = RadarSimulator::Create(rcfg);
    const geometry::SE3 T_lidar_radar = route->T_lidar_radar();
    const geometry::SE3 T_local_enu(geometry::SO3(), -wc.origin_enu);
    RadarMotionFn motion = [&](int64_t t) {
      const SensorState s = route->trajectory.StateAt(t, T_lidar_radar);
      return RadarMotion{T_local_enu * s.T_enu_sensor, s.velocity_enu};
    };
    const int n = std::min<int>(24, route->radar_times_us.size());
    // Each sweep builds its SweepScene (the moving objects' instances), as SimulatedSequence does.
    auto simulate = [&](int64_t stamp) {
      if (!traffic) return sim->Simulate(static_scene, motion, stamp, 1);
      const SweepScene sweep(**world, traffic.get(), sim->AzimuthTimeUs(stamp, 0) * 1e-6,
                             sim->AzimuthTimeUs(stamp, 399) * 1e-6, motion(stamp).T_scene_radar.Translation(),
                             sim->config().MaxRangeM());
      const WorldRadarScene scene(sweep, 0);
      return sim->Simulate(scene, motion, stamp, 1);
    };
    simulate(route->radar_times_us[0]);  // warm-up
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    size_t checksum = 0;
    for (int i = 0; i < n; ++i) {
      const auto scan = simulate(route->radar_times_us[i]);
      checksum += scan.power[scan.power.size() / 2 + i];
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu_ms = 1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC / n;
    std::printf("radar_bench%s: %d sweeps of 400 x 3360 (%d rays/azimuth) in %.2f s: %.2f sweeps/s, %.0f ms CPU "
                "a sweep (world: %zu triangles, built in %.2f s; checksum %zu)\n",
                far ? " far scene" : with_traffic ? " traffic" : "", n, sim->config().rays_azimuth * sim->config().rays_elevation, s, n / s, cpu_ms,
                (*world)->num_triangles(), build_s, checksum);

  }
  return 0;
}
