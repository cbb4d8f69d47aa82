#include "sim/weather/lidar_weather.h"

#include <doctest/doctest.h>

#include <cmath>

namespace whiteout::sim {
namespace {

constexpr double kDetect = 0.1 / (220.0 * 220.0);

LidarWeatherModel Snow(double rate) {
  Weather w;
  w.snow_mm_h = rate;
  return LidarWeatherModel(w, LidarOptics{}, kDetect);
}

TEST_CASE("clear weather: no extinction, no particles, no fog") {
  LidarWeatherModel m(Weather{}, LidarOptics{}, kDetect);
  CHECK(m.extinction_per_m() == 0.0);
  CHECK(m.Transmission(200.0) == 1.0);
  Rng rng(1);
  CHECK_FALSE(m.StrongestParticle(rng, 40.0).has_value());
  CHECK_FALSE(m.FogEcho(rng, 40.0).has_value());
}

TEST_CASE("snow extinction follows Gunn-Marshall: pi N0 / Lambda^3") {
  for (double rate : {0.5, 2.5, 10.0}) {
    const double n0 = 3800.0 * std::pow(rate, -0.87);
    const double lambda = 2.55 * std::pow(rate, -0.48);  // 25.5 R^-0.48 1/cm in 1/mm
    CHECK(Snow(rate).extinction_per_m() == doctest::Approx(M_PI * n0 / std::pow(lambda, 3) * 1e-6));
  }
  // Heavier snow attenuates more.
  CHECK(Snow(10).Transmission(100) < Snow(2.5).Transmission(100));
  CHECK(Snow(2.5).Transmission(100) < Snow(0.5).Transmission(100));
}

TEST_CASE("rain: alpha = 0.01 R^0.6 and a wet road") {
  Weather w;
  w.rain_mm_h = 8.0;
  LidarWeatherModel m(w, LidarOptics{}, kDetect);
  CHECK(m.extinction_per_m() == doctest::Approx(0.01 * std::pow(8.0, 0.6)));
  CHECK(m.road_wetness() == doctest::Approx(1.0));
  CHECK(m.ExpectedDetectableParticles(40) > 0);
}

TEST_CASE("fog: exp(-2 alpha R) and a backscatter echo near the sensor") {
  Weather w;
  w.fog_alpha = 0.06;
  LidarWeatherModel m(w, LidarOptics{}, kDetect);
  CHECK(m.Transmission(30.0) == doctest::Approx(std::exp(-2 * 0.06 * 30.0)));
  Rng rng(7);
  int n = 0;
  double mean_r = 0;
  for (int i = 0; i < 2000; ++i) {
    if (auto e = m.FogEcho(rng, 300.0)) ++n, mean_r += e->range_m;
  }
  REQUIRE(n > 1000);  // dense fog (MOR 50 m) answers almost every beam
  mean_r /= n;
  CHECK(mean_r > LidarOptics{}.overlap_start_m);
  CHECK(mean_r < 15.0);
  // Light fog (MOR 1 km) is too thin to echo.
  w.fog_alpha = 0.003;
  LidarWeatherModel light(w, LidarOptics{}, kDetect);
  int n_light = 0;
  for (int i = 0; i < 2000; ++i) n_light += light.FogEcho(rng, 300.0).has_value();
  CHECK(n_light < 20);
}

TEST_CASE("snow particles: more detectable flakes with heavier snow, concentrated near the sensor") {
  double prev = 0;
  for (double rate : {0.5, 2.5, 10.0}) {
    const LidarWeatherModel m = Snow(rate);
    const double expected = m.ExpectedDetectableParticles(40.0);
    CHECK(expected > prev);
    prev = expected;
    // Sampled echoes match the expected count and sit mostly in the first 20 m.
    Rng rng(42);
    int beams_with_echo = 0, near = 0;
    const int kBeams = 20000;
    for (int i = 0; i < kBeams; ++i) {
      if (auto e = m.StrongestParticle(rng, 40.0)) {
        ++beams_with_echo;
        near += e->range_m < 20.0;
        CHECK(e->power >= kDetect * 0.999);
        CHECK(e->range_m >= LidarOptics{}.overlap_start_m);
      }
    }
    const double p_any = 1.0 - std::exp(-expected);
    CHECK(beams_with_echo == doctest::Approx(p_any * kBeams).epsilon(0.1));
    if (beams_with_echo > 50) CHECK(near > 0.8 * beams_with_echo);
  }
}

TEST_CASE("particle draws are a function of the generator seed only") {
  const LidarWeatherModel m = Snow(5.0);
  for (uint64_t seed = 0; seed < 200; ++seed) {
    Rng a(seed), b(seed);
    const auto ea = m.StrongestParticle(a, 30.0), eb = m.StrongestParticle(b, 30.0);
    REQUIRE(ea.has_value() == eb.has_value());
    if (ea) CHECK(ea->range_m == eb->range_m);
  }
}

}  // namespace
}  // namespace whiteout::sim
