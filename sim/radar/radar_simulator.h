// Ray-traced Navtech-style spinning radar: per azimuth, a fan of rays through the scene,
// every surface inside the beam summed into a range profile (range spread, sidelobes,
// double-bounce ghosts, speckle, Doppler range shift), then receiver noise, saturation
// and 8-bit quantization into a Boreas polar scan. Each azimuth is cast from the sensor
// pose at its own time (motion distortion).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/base/result.h"
#include "core/geometry/se3.h"
#include "sensors/boreas/radar_scan.h"
#include "sim/radar/radar_config.h"
#include "sim/radar/radar_scene.h"
#include "sim/radar/radar_weather.h"

namespace whiteout::sim {

// Radar pose and velocity in the scene frame at one instant (radar z points down).
struct RadarMotion {
  geometry::SE3 T_scene_radar;
  Eigen::Vector3d velocity_scene = Eigen::Vector3d::Zero();
};
// Must be callable for any time inside the sweep.
using RadarMotionFn = std::function<RadarMotion(int64_t t_us)>;

class RadarSimulator {
 public:
  static Result<RadarSimulator> Create(const RadarConfig& config);

  // Time of azimuth i of the sweep whose file stamp (azimuth floor(M/2) - 1) is stamp_us.
  int64_t AzimuthTimeUs(int64_t stamp_us, int azimuth) const;

  // One sweep. Identical inputs and seed give identical output (thread count does not
  // matter: every azimuth draws from its own stream).
  boreas::RadarScan Simulate(const RadarScene& scene, const RadarMotionFn& motion,
                             int64_t stamp_us, uint64_t seed,
                             const RadarWeather& weather = {}) const;

  const RadarConfig& config() const { return config_; }

 private:
  explicit RadarSimulator(const RadarConfig& config);

  RadarConfig config_;
  int kernel_half_ = 0;                  // taps either side of the impulse
  std::vector<float> kernel_;            // kPhases x (2 * kernel_half_ + 1)
  std::vector<float> feedthrough_;       // per bin, relative to noise
};

}  // namespace whiteout::sim
