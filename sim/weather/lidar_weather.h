// What weather does to a lidar beam (the physics of SIM.md):
//  - snow (Hahner et al., CVPR 2022): Gunn-Marshall flakes, N(D) = N0 exp(-Lambda D) with
//    N0 = 3800 R^-0.87 m^-3 mm^-1 and Lambda = 25.5 R^-0.48 cm^-1, diameters capped at 2 cm;
//    flakes inside the diverging beam echo with the fraction of the beam they cover; per
//    beam the strongest of the hard target and the particle echoes wins;
//  - rain (LISA, Kilic et al.; Goodin et al.): Marshall-Palmer drops N(D) = 8000
//    exp(-4.1 R^-0.21 D), extinction alpha = 0.01 R^0.6 1/m, a wet road;
//  - fog (Hahner et al., ICCV 2021): hard-target power scaled by exp(-2 alpha R), the fog
//    volume's backscatter (beta = 0.046 / MOR) can replace the return at short range.
// Powers are in the lidar model's units: a Lambertian target of albedo rho at normal
// incidence and range R returns rho / R^2.
#pragma once

#include <optional>
#include <vector>

#include "sim/weather/weather.h"
#include "sim/world/random.h"

namespace whiteout::sim {

struct LidarOptics {
  double beam_radius_exit_m = 0.0125;  // beam radius at the window
  double beam_divergence_rad = 3e-3;   // full angle (Hahner et al.)
  // Biaxial receiver: the field of view overlaps the beam from overlap_start_m and fully
  // from overlap_full_m (suppresses echoes right at the window).
  double overlap_start_m = 1.0;
  double overlap_full_m = 8.0;
  double pulse_half_length_m = 0.45;  // c * tau / 2 for a 3 ns pulse: the gated fog volume
  double flake_albedo = 0.06;  // backscatter of a fluffy flake (mostly air) relative to a Lambertian disc
  double drop_albedo = 0.05;          // water drops are mostly transparent
};

struct ParticleEcho {
  double range_m = 0;
  double power = 0;
};

class LidarWeatherModel {
 public:
  // detection_power: the weakest echo the receiver reports.
  LidarWeatherModel(const Weather& weather, const LidarOptics& optics, double detection_power);

  const Weather& weather() const { return weather_; }
  // Extinction of the hard-target path, 1/m (fog + snow + rain).
  double extinction_per_m() const { return alpha_; }
  // Two-way transmission to range r.
  double Transmission(double range_m) const {  // inline: called for every lidar ray
    if (alpha_ <= 0) return 1.0;
    return std::exp(-2.0 * alpha_ * range_m);
  }
  // Receiver overlap factor in [0, 1].
  double Overlap(double range_m) const;
  // 0 (dry) .. 1 (fully wet road surface).
  double road_wetness() const { return wetness_; }
  // Expected number of detectable particles along a beam up to range r (tests, tuning).
  double ExpectedDetectableParticles(double range_m) const;

  // Strongest detectable particle echo in front of range_limit_m, if any.
  std::optional<ParticleEcho> StrongestParticle(Rng& rng, double range_limit_m) const;
  // Backscatter of the fog volume (range near the overlap peak), if it is detectable.
  std::optional<ParticleEcho> FogEcho(Rng& rng, double range_limit_m) const;

 private:
  struct Population {
    double n0_per_m3_mm = 0;  // N0
    double lambda_per_mm = 0; // Lambda
    double albedo = 0;
    double max_diameter_mm = 0;
  };
  double BeamRadius(double r) const {
    return optics_.beam_radius_exit_m + 0.5 * optics_.beam_divergence_rad * r;
  }
  // Smallest diameter (mm) detectable at range r for a population.
  double MinDiameterMm(const Population& p, double r) const;

  Weather weather_;
  LidarOptics optics_;
  double detection_power_;
  double alpha_ = 0;
  double wetness_ = 0;
  std::vector<Population> populations_;
  // Cumulative expected count of detectable particles (all populations) on a range grid,
  // and per-population weights per grid cell for choosing which population a draw is.
  static constexpr double kGridStepM = 0.05;
  static constexpr double kParticleMaxRangeM = 40.0;
  std::vector<double> cumulative_;
  std::vector<std::vector<double>> population_rate_;
  std::vector<std::vector<double>> population_dmin_mm_;  // detectable minimum per cell
  std::vector<double> gain_;                              // overlap * transmission per cell
  // Fog volume echo.
  double fog_beta_ = 0;
  double fog_peak_range_m_ = 0;
};

}  // namespace whiteout::sim
