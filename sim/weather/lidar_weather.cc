#include "sim/weather/lidar_weather.h"

#include <algorithm>
#include <cmath>

namespace whiteout::sim {

LidarWeatherModel::LidarWeatherModel(const Weather& weather, const LidarOptics& optics,
                                     double detection_power)
    : weather_(weather), optics_(optics), detection_power_(detection_power) {
  // Extinction efficiency of large particles is 2; alpha = 2 * pi/4 * int D^2 N(D) dD
  // = pi * N0 / Lambda^3 (mm^2/m^3 -> 1e-6 1/m).
  if (weather.snow_mm_h > 0) {
    const double r = weather.snow_mm_h;
    Population p{3800.0 * std::pow(r, -0.87), 2.55 * std::pow(r, -0.48), optics.flake_albedo, 20.0};
    alpha_ += M_PI * p.n0_per_m3_mm / std::pow(p.lambda_per_mm, 3) * 1e-6;
    populations_.push_back(p);
  }
  if (weather.rain_mm_h > 0) {
    const double r = weather.rain_mm_h;
    Population p{8000.0, 4.1 * std::pow(r, -0.21), optics.drop_albedo, 6.0};
    alpha_ += 0.01 * std::pow(r, 0.6);
    populations_.push_back(p);
    wetness_ = std::min(1.0, r / 4.0);
  }
  if (weather.fog_alpha > 0) {
    alpha_ += weather.fog_alpha;
    const double mor = std::log(20.0) / weather.fog_alpha;
    fog_beta_ = 0.046 / mor;
  }
  if (!populations_.empty()) {
    const size_t n = static_cast<size_t>(kParticleMaxRangeM / kGridStepM) + 1;
    cumulative_.assign(n, 0.0);
    population_rate_.assign(populations_.size(), std::vector<double>(n, 0.0));
    population_dmin_mm_.assign(populations_.size(), std::vector<double>(n, 1e30));
    gain_.assign(n, 0.0);
    for (size_t i = 1; i < n; ++i) {
      const double r = (i - 0.5) * kGridStepM;
      gain_[i] = Overlap(r) * Transmission(r);
      double rate = 0;
      for (size_t k = 0; k < populations_.size(); ++k) {
        const Population& p = populations_[k];
        const double dmin = MinDiameterMm(p, r);
        population_dmin_mm_[k][i] = dmin;
        double frac = 0;
        if (dmin < p.max_diameter_mm) {
          frac = std::exp(-p.lambda_per_mm * dmin) - std::exp(-p.lambda_per_mm * p.max_diameter_mm);
        }
        const double w = BeamRadius(r);
        // Number density N0 / Lambda times the fraction above dmin, in the beam's cross-section.
        const double per_m = p.n0_per_m3_mm / p.lambda_per_mm * frac * M_PI * w * w;
        population_rate_[k][i] = per_m;
        rate += per_m;
      }
      cumulative_[i] = cumulative_[i - 1] + rate * kGridStepM;
    }
  }
  if (fog_beta_ > 0) {
    // Volume echo P(r) = pi * beta * dR * overlap(r) * T(r) / r^2: find its peak.
    double best = 0;
    for (double r = optics.overlap_start_m; r < 60.0; r += 0.01) {
      const double p = M_PI * fog_beta_ * optics.pulse_half_length_m * Overlap(r) * Transmission(r) / (r * r);
      if (p > best) best = p, fog_peak_range_m_ = r;
    }
  }
}

double LidarWeatherModel::Overlap(double range_m) const {
  if (range_m <= optics_.overlap_start_m) return 0.0;
  if (range_m >= optics_.overlap_full_m) return 1.0;
  // The beam enters the receiver's field of view gradually (area overlap, ~quadratic).
  const double x = (range_m - optics_.overlap_start_m) / (optics_.overlap_full_m - optics_.overlap_start_m);
  return x * x;
}

double LidarWeatherModel::MinDiameterMm(const Population& p, double r) const {
  const double g = p.albedo * Overlap(r) * Transmission(r);
  if (g <= 0) return 1e30;
  // rho * (D/2w)^2 * g / r^2 >= P_det  ->  D >= 2 w r sqrt(P_det / g).
  return 2.0 * BeamRadius(r) * r * std::sqrt(detection_power_ / g) * 1e3;
}

double LidarWeatherModel::ExpectedDetectableParticles(double range_m) const {
  if (cumulative_.empty()) return 0.0;
  const double x = std::clamp(range_m, 0.0, kParticleMaxRangeM) / kGridStepM;
  const size_t i = std::min(cumulative_.size() - 1, static_cast<size_t>(x));
  return cumulative_[i];
}

std::optional<ParticleEcho> LidarWeatherModel::StrongestParticle(Rng& rng,
                                                                 double range_limit_m) const {
  if (cumulative_.empty()) return std::nullopt;
  const double total = ExpectedDetectableParticles(range_limit_m);
  const int n = rng.Poisson(total);
  std::optional<ParticleEcho> best;
  for (int j = 0; j < n; ++j) {
    // Range by inverting the cumulative count, then which population, then the diameter
    // from the exponential tail above the detectable minimum (memoryless), capped.
    const double target = rng.Uniform() * total;
    const auto it = std::lower_bound(cumulative_.begin(), cumulative_.end(), target);
    const size_t i = std::max<size_t>(1, static_cast<size_t>(it - cumulative_.begin()));
    const double c0 = cumulative_[i - 1], c1 = cumulative_[i];
    const double a = c1 > c0 ? (target - c0) / (c1 - c0) : 0.5;
    const double r = (i - 1 + a) * kGridStepM;
    size_t k = 0;
    if (populations_.size() > 1) {
      double sum = 0;
      for (size_t q = 0; q < populations_.size(); ++q) sum += population_rate_[q][i];
      double u = rng.Uniform() * sum;
      while (k + 1 < populations_.size() && u > population_rate_[k][i]) u -= population_rate_[k++][i];
    }
    const Population& p = populations_[k];
    // Per-cell tables (the cell's centre range stands for the whole 5 cm cell).
    const double dmin = population_dmin_mm_[k][i];
    const double span = p.max_diameter_mm - dmin;
    if (span <= 0) continue;
    const double d = dmin - std::log(1.0 - rng.Uniform() * (1.0 - std::exp(-p.lambda_per_mm * span))) /
                                p.lambda_per_mm;
    const double rc = (i - 0.5) * kGridStepM;
    const double w = BeamRadius(rc);
    const double cover = std::min(1.0, (d * 1e-3) * (d * 1e-3) / (4 * w * w));
    const double power = p.albedo * cover * gain_[i] / (rc * rc);
    if (!best || power > best->power) best = ParticleEcho{r, power};
  }
  return best;
}

std::optional<ParticleEcho> LidarWeatherModel::FogEcho(Rng& rng, double range_limit_m) const {
  if (fog_beta_ <= 0) return std::nullopt;
  // The gated volume echo with a random depth around the peak and log-normal fluctuation.
  const double r = fog_peak_range_m_ * (1.0 + 0.4 * std::abs(rng.Normal()));
  if (r >= range_limit_m) return std::nullopt;
  const double power = M_PI * fog_beta_ * optics_.pulse_half_length_m * Overlap(r) *
                       Transmission(r) / (r * r) * std::exp(0.3 * rng.Normal());
  if (power < detection_power_) return std::nullopt;
  return ParticleEcho{r, power};
}

}  // namespace whiteout::sim
