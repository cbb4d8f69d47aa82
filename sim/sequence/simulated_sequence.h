// A simulated Boreas sequence: lidar and radar frames rendered on demand along a route
// through a procedural World under a Weather, with the real Boreas extrinsics and the
// exact render poses as ground truth. The pipeline reads it like a real folder, and
// WriteSequence turns it into one.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "sensors/sequence/sequence.h"
#include "sim/lidar/lidar_simulator.h"
#include "sim/radar/radar_simulator.h"
#include "sim/radar/world_radar_scene.h"
#include "sim/route/route.h"
#include "sim/sequence/ground_truth_error.h"
#include "sim/weather/weather.h"
#include "sim/world/traffic.h"
#include "sim/world/world.h"

namespace whiteout::sim {

struct SimulationOptions {
  Weather weather;                  // both sensors; the blocked sector is lidar-only
  Season season = Season::kSummer;
  uint64_t seed = 1;                // sensor noise, speckle, particles
  uint64_t world_seed = 1;          // permanent layout of the route's surroundings
  uint64_t change_seed = 0;         // 0: layout as world_seed; else cars moved etc.
  bool wet_snow = false;            // snow near 0 C: stronger radar clutter and attenuation
  RadarConfig radar = RadarConfig::BoreasCir304();
  LidarConfig lidar;                // its weather is replaced by `weather`
  bool with_lidar = true;
  bool with_radar = true;
  // Ablations: false renders every azimuth / firing from the frame-stamp pose (no motion
  // distortion); Doppler is switched off with radar.doppler_beta_s = 0.
  bool motion_distortion = true;
  // The streets to render: empty builds the world along the route's own centerline; a
  // repeat drive passes the teach drive's, so that both drive through the same world.
  std::vector<Eigen::Vector3d> world_centerline_enu;
  // What a real benchmark's ground truth carries (all off by default): the written poses
  // get a post-processed GNSS/INS error, the written calibration an extrinsic error, and
  // the radar renders radar_time_offset_us later than its stamps say (its clock runs
  // behind the lidar's). The sensors always render from the true trajectory and
  // extrinsics. The pose error is seeded per drive (seed and route start), the
  // calibration error by calibration_error_seed alone, so that a teach and a repeat drive
  // simulated with other noise seeds share it (one vehicle, one calibration).
  bool ground_truth_error = false;
  GroundTruthErrorConfig ground_truth_error_config;
  bool calibration_error = false;
  CalibrationErrorConfig calibration_error_config;
  uint64_t calibration_error_seed = 1;
  int64_t radar_time_offset_us = 0;
  // The scene out to the radar's range (off by default): the blocks behind the first row
  // out to far_scene_m from the route (WorldConfig::hinterland_m), the streets continued
  // far_scene_m straight past both ends of the window (a real road does not end where the
  // recording window does), the radar's distributed-target radar equation
  // (RadarConfig::extended_surfaces) and multipath off facades (facade_multipath).
  bool far_scene = false;
  double far_scene_m = 200.0;  // the Navtech CIR304-H / CTS350-X instrumented range
  // A street that moves (off by default): cars both ways in the travel lanes (the drive's
  // own lane queueing with it), pedestrians and cyclists on the sidewalks, seen by both
  // sensors at each ray's time (radar with their Doppler), all drawn from `seed`; the
  // parked cars are also drawn from `seed` (each drive its own).
  bool traffic = false;
  TrafficConfig traffic_config;
  // Local cross streets at right angles every 180-460 m (WorldConfig::cross_streets): gaps
  // in everything along the road, their pavement out to the scene's edge; with `traffic`,
  // cars crossing there at a two-way stop.
  bool cross_streets = false;
};

class SimulatedSequence final : public sensors::Sequence {
 public:
  static Result<std::unique_ptr<SimulatedSequence>> Create(Route route,
                                                           const SimulationOptions& options);

  std::string Name() const override { return route_.name; }
  // The calibration as written (with its error when options.calibration_error).
  const boreas::Calibration& Calibration() const override { return written_calibration_; }
  std::span<const int64_t> FrameTimes(sensors::Sensor sensor) const override;
  Result<boreas::LidarScan> Lidar(size_t index) const override;
  Result<boreas::RadarScan> Radar(size_t index) const override;
  std::span<const boreas::PoseRecord> GroundTruth(sensors::Sensor sensor) const override;

  const Route& route() const { return route_; }
  const World& world() const { return *world_; }
  const Traffic* traffic() const { return traffic_.get(); }
  const SimulationOptions& options() const { return options_; }
  // T_local_enu: the World's float frame relative to ENU.
  geometry::SE3 T_local_enu() const;

 private:
  SimulatedSequence() = default;
  uint64_t FrameSeed(uint64_t salt, int64_t stamp_us) const;

  Route route_;
  SimulationOptions options_;
  std::unique_ptr<World> world_;
  std::unique_ptr<Traffic> traffic_;
  std::unique_ptr<LidarSimulator> lidar_;
  std::unique_ptr<RadarSimulator> radar_;
  std::unique_ptr<WorldRadarScene> radar_scene_;
  RadarWeather radar_weather_;
  std::vector<int64_t> lidar_times_, radar_times_;
  std::vector<boreas::PoseRecord> lidar_gt_, radar_gt_;
  boreas::Calibration written_calibration_;
  GroundTruthError ground_truth_error_;
};

}  // namespace whiteout::sim
