#include "sim/sequence/simulated_sequence.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace whiteout::sim {

namespace {

uint64_t Mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// The polyline continued straight by margin_m past both ends (points every ~2 m).
std::vector<Eigen::Vector3d> ExtendedStraight(const std::vector<Eigen::Vector3d>& line,
                                              double margin_m) {
  auto dir = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    Eigen::Vector3d d = a - b;
    d.z() = 0;
    return d.norm() > 1e-6 ? Eigen::Vector3d(d / d.norm()) : Eigen::Vector3d(1, 0, 0);
  };
  // Tangents over the last ~10 m, so a wiggle in the final samples does not swing them.
  const size_t k = std::min<size_t>(5, line.size() - 1);
  const Eigen::Vector3d back = dir(line.front(), line[k]);
  const Eigen::Vector3d ahead = dir(line.back(), line[line.size() - 1 - k]);
  std::vector<Eigen::Vector3d> out;
  const int steps = int(std::ceil(margin_m / 2.0));
  for (int i = steps; i >= 1; --i) out.push_back(line.front() + back * (2.0 * i));
  out.insert(out.end(), line.begin(), line.end());
  for (int i = 1; i <= steps; ++i) out.push_back(line.back() + ahead * (2.0 * i));
  return out;
}

constexpr uint64_t kLidarSalt = 0x4c494441;  // "LIDA"
constexpr uint64_t kRadarSalt = 0x52414441;  // "RADA"

}  // namespace

Result<std::unique_ptr<SimulatedSequence>> SimulatedSequence::Create(
    Route route, const SimulationOptions& options) {
  if (route.centerline_enu.size() < 2)
    return Error{"simulated sequence " + route.name + ": route has no centerline"};
  std::unique_ptr<SimulatedSequence> seq(new SimulatedSequence());
  seq->options_ = options;
  seq->route_ = std::move(route);
  const Route& r = seq->route_;

  WorldConfig wc;
  wc.centerline_enu =
      options.world_centerline_enu.empty() ? r.centerline_enu : options.world_centerline_enu;
  if (wc.centerline_enu.size() < 2)
    return Error{"simulated sequence " + r.name + ": the world's centerline has < 2 points"};
  wc.origin_enu = wc.centerline_enu.front();
  if (options.far_scene) {
    wc.centerline_enu = ExtendedStraight(wc.centerline_enu, options.far_scene_m);
    wc.hinterland_m = options.far_scene_m;
  }
  wc.seed = options.world_seed;
  wc.season = options.season;
  wc.change_seed = options.change_seed;
  if (options.traffic) wc.parked_car_seed = Mix(options.seed ^ 0x5041524bull);
  wc.cross_streets = options.cross_streets;
  // The ground truth as written: the perturbed calibration composed with the perturbed
  // applanix trajectory (T_enu_applanix_est * T_applanix_lidar_est, as the real lidar
  // poses are made), evaluated on the true motion.
  seq->written_calibration_ =
      options.calibration_error
          ? PerturbCalibration(r.calibration, options.calibration_error_config,
                               options.calibration_error_seed)
          : r.calibration;
  if (options.ground_truth_error) {
    const int64_t t0 = r.trajectory.begin_us(), t1 = r.trajectory.end_us();
    seq->ground_truth_error_ = GroundTruthError::Generate(
        t0, t1, options.ground_truth_error_config, Mix(options.seed ^ Mix(uint64_t(t0))));
  }
  const geometry::SE3 T_lidar_applanix = r.calibration.T_applanix_lidar.Inverse();
  // Where the written lidar frame lies relative to the true one.
  const geometry::SE3 T_lidar_written_lidar =
      T_lidar_applanix * seq->written_calibration_.T_applanix_lidar;
  auto written_record = [&](int64_t t, const geometry::SE3& T_written_lidar_sensor) {
    const boreas::PoseRecord rec =
        r.trajectory.RecordAt(t, T_lidar_written_lidar * T_written_lidar_sensor);
    if (seq->ground_truth_error_.empty()) return rec;
    const Eigen::Vector3d p_applanix =
        (r.trajectory.LidarStateAt(t).T_enu_sensor * T_lidar_applanix).Translation();
    return WithPose(rec, seq->ground_truth_error_.Perturb(t, p_applanix, rec.T_enu_sensor));
  };

  auto world = World::Build(wc);
  if (!world) return Error{"simulated sequence " + r.name + ": " + world.error().message};
  seq->world_ = std::move(*world);
  if (options.traffic) {
    // The drive's own lidar path (every 0.1 s) is what its lane's cars queue around.
    const geometry::SE3 T_local_enu = seq->T_local_enu();
    std::vector<EgoSample> ego;
    for (int64_t t = r.trajectory.begin_us(); t <= r.trajectory.end_us(); t += 100000)
      ego.push_back({t * 1e-6, T_local_enu * r.trajectory.LidarStateAt(t).T_enu_sensor.Translation()});
    auto traffic = Traffic::Generate(*seq->world_, options.traffic_config, ego,
                                     r.trajectory.begin_us() * 1e-6, r.trajectory.end_us() * 1e-6,
                                     Mix(options.seed ^ 0x54524146ull));
    if (!traffic) return Error{"simulated sequence " + r.name + ": " + traffic.error().message};
    seq->traffic_ = std::move(*traffic);
  }

  if (options.with_lidar) {
    LidarConfig lc = options.lidar;
    lc.weather = options.weather;
    seq->lidar_ = std::make_unique<LidarSimulator>(*seq->world_, lc, seq->traffic_.get());
    seq->lidar_times_ = r.lidar_times_us;
    for (int64_t t : seq->lidar_times_)
      seq->lidar_gt_.push_back(written_record(t, geometry::SE3()));
  }
  if (options.with_radar) {
    RadarConfig rc = options.radar;
    if (options.far_scene) rc.extended_surfaces = rc.facade_multipath = true;
    auto radar = RadarSimulator::Create(rc);
    if (!radar) return Error{"simulated sequence " + r.name + ": " + radar.error().message};
    if (options.radar.num_azimuths != kRadarAzimuths || options.radar.sweep_us != kRadarSweepUs)
      return Error{"simulated sequence " + r.name +
                   ": the route's radar frames assume 400 azimuths at 4 Hz"};
    seq->radar_ = std::make_unique<RadarSimulator>(std::move(*radar));
    seq->radar_scene_ = std::make_unique<WorldRadarScene>(*seq->world_);
    seq->radar_weather_ = RadarWeatherFor(options.weather.rain_mm_h, options.weather.snow_mm_h,
                                          options.weather.fog_alpha, options.wet_snow);
    seq->radar_times_ = r.radar_times_us;
    const geometry::SE3 T_lidar_radar_written = seq->written_calibration_.T_radar_lidar.Inverse();
    for (int64_t t : seq->radar_times_) seq->radar_gt_.push_back(written_record(t, T_lidar_radar_written));
  }
  return seq;
}

geometry::SE3 SimulatedSequence::T_local_enu() const {
  return geometry::SE3(geometry::SO3(), -world_->origin_enu());
}

uint64_t SimulatedSequence::FrameSeed(uint64_t salt, int64_t stamp_us) const {
  return Mix(options_.seed ^ Mix(salt ^ Mix(uint64_t(stamp_us))));
}

std::span<const int64_t> SimulatedSequence::FrameTimes(sensors::Sensor sensor) const {
  return sensor == sensors::Sensor::kLidar ? std::span<const int64_t>(lidar_times_)
                                           : std::span<const int64_t>(radar_times_);
}

std::span<const boreas::PoseRecord> SimulatedSequence::GroundTruth(sensors::Sensor sensor) const {
  return sensor == sensors::Sensor::kLidar ? std::span<const boreas::PoseRecord>(lidar_gt_)
                                           : std::span<const boreas::PoseRecord>(radar_gt_);
}

Result<boreas::LidarScan> SimulatedSequence::Lidar(size_t index) const {
  if (index >= lidar_times_.size())
    return Error{Name() + ": lidar frame " + std::to_string(index) + " out of range (" +
                 std::to_string(lidar_times_.size()) + " frames)"};
  const int64_t stamp = lidar_times_[index];
  const geometry::SE3 T_local_enu = this->T_local_enu();
  LidarPoseAt pose = [&](double t_s) {
    const int64_t t_us = options_.motion_distortion ? int64_t(std::llround(t_s * 1e6)) : stamp;
    return T_local_enu * route_.trajectory.LidarStateAt(t_us).T_enu_sensor;
  };
  return lidar_->Sweep(stamp, pose, FrameSeed(kLidarSalt, stamp));
}

Result<boreas::RadarScan> SimulatedSequence::Radar(size_t index) const {
  if (index >= radar_times_.size())
    return Error{Name() + ": radar frame " + std::to_string(index) + " out of range (" +
                 std::to_string(radar_times_.size()) + " frames)"};
  const int64_t stamp = radar_times_[index];
  const geometry::SE3 T_local_enu = this->T_local_enu();
  const geometry::SE3 T_lidar_radar = route_.T_lidar_radar();
  // A radar clock behind the lidar's: the azimuth stamped t was measured at t + offset.
  RadarMotionFn motion = [&](int64_t t_us) {
    const SensorState s = route_.trajectory.StateAt(
        (options_.motion_distortion ? t_us : stamp) + options_.radar_time_offset_us, T_lidar_radar);
    return RadarMotion{T_local_enu * s.T_enu_sensor, s.velocity_enu};
  };
  if (!traffic_)
    return radar_->Simulate(*radar_scene_, motion, stamp, FrameSeed(kRadarSalt, stamp), radar_weather_);
  // The moving objects over this sweep, within the radar's range of its middle.
  const int64_t t0 = radar_->AzimuthTimeUs(stamp, 0) + options_.radar_time_offset_us;
  const int64_t t1 = radar_->AzimuthTimeUs(stamp, options_.radar.num_azimuths - 1) + options_.radar_time_offset_us;
  const SweepScene sweep(*world_, traffic_.get(), t0 * 1e-6, t1 * 1e-6,
                         motion(stamp).T_scene_radar.Translation(), radar_->config().MaxRangeM());
  const WorldRadarScene scene(sweep, options_.radar_time_offset_us);
  return radar_->Simulate(scene, motion, stamp, FrameSeed(kRadarSalt, stamp), radar_weather_);
}

}  // namespace whiteout::sim
