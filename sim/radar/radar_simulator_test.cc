#include "sim/radar/radar_simulator.h"

#include "sensors/radar/radar_detect.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace whiteout::sim {
namespace {

using geometry::SE3;
using geometry::SO3;

// Analytic scene: infinite vertical planes (walls, foliage screens) and an optional ground.
struct Plane {
  Eigen::Vector3d point, normal;
  float reflectivity, transmission;
};
class FakeScene : public RadarScene {
 public:
  std::vector<Plane> planes;
  int Trace(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float far_m,
            std::span<RadarHit> out) const override {
    std::vector<RadarHit> hits;
    for (const Plane& p : planes) {
      const double dn = d.cast<double>().dot(p.normal);
      if (std::abs(dn) < 1e-9) continue;
      const double t = (p.point - o.cast<double>()).dot(p.normal) / dn;
      if (t <= 0 || t > far_m) continue;
      RadarHit hit{float(t), float(std::abs(dn)), p.reflectivity, p.transmission};
      hit.normal = (dn > 0 ? -p.normal : p.normal).cast<float>();  // facing the ray's origin
      hits.push_back(hit);
    }
    std::sort(hits.begin(), hits.end(), [](auto& a, auto& b) { return a.range_m < b.range_m; });
    const int n = std::min<int>(hits.size(), out.size());
    std::copy_n(hits.begin(), n, out.begin());
    return n;
  }
};

// Radar at height 2 m, x forward, z down (as on the vehicle), moving along x.
RadarMotionFn Moving(double speed_mps, int64_t t0_us = 0) {
  return [=](int64_t t_us) {
    RadarMotion m;
    const double x = speed_mps * (t_us - t0_us) * 1e-6;
    m.T_scene_radar = SE3(SO3::RotX(M_PI), {x, 0, 2.0});
    m.velocity_scene = {speed_mps, 0, 0};
    return m;
  };
}

RadarConfig QuietConfig() {
  RadarConfig c;
  c.num_bins = 1200;  // 71 m: enough for these scenes, faster tests
  c.fan_min_elevation_deg = -2;
  c.fan_max_elevation_deg = 2;
  return c;
}

int PeakBin(const boreas::RadarScan& s, int azimuth, int from_bin, int to_bin) {
  const uint8_t* row = s.Row(azimuth);
  return int(std::max_element(row + from_bin, row + to_bin) - row);
}

double RowMean(const boreas::RadarScan& s, int azimuth, int from_bin, int to_bin) {
  const uint8_t* row = s.Row(azimuth);
  return std::accumulate(row + from_bin, row + to_bin, 0.0) / (to_bin - from_bin);
}

int BinOf(const RadarConfig& c, double range_m) {
  return int(std::lround((range_m - c.range_offset_m) / c.resolution_m));
}

TEST_CASE("scan format: per-azimuth times, encoder, validity, size") {
  const RadarConfig c = QuietConfig();
  auto sim = RadarSimulator::Create(c);
  REQUIRE(sim.ok());
  FakeScene scene;
  const boreas::RadarScan s = sim->Simulate(scene, Moving(0), 1000000, 1);
  REQUIRE(s.num_azimuths() == 400);
  CHECK(s.num_bins == 1200);
  CHECK(s.power.size() == 400u * 1200u);
  CHECK(s.stamp_us == 1000000);
  CHECK(s.azimuth_times_us[199] == 1000000);  // floor(M/2) - 1
  CHECK(s.azimuth_times_us[1] - s.azimuth_times_us[0] == 625);
  CHECK(s.azimuth_times_us[399] - s.azimuth_times_us[0] == 399 * 625);
  CHECK(s.encoder[0] == 0);
  CHECK(s.encoder[100] == 1400);
  CHECK(s.azimuths_rad[100] == doctest::Approx(M_PI / 2));
  CHECK(std::all_of(s.valid.begin(), s.valid.end(), [](uint8_t v) { return v == 255; }));
  CHECK(s.resolution_m == 0.0596);
}

TEST_CASE("identical seeds give identical scans; other seeds other speckle") {
  auto sim = RadarSimulator::Create(QuietConfig());
  FakeScene scene;
  scene.planes.push_back({{20, 0, 0}, {-1, 0, 0}, 1.0f, 0.0f});
  const auto a = sim->Simulate(scene, Moving(5), 1000000, 7);
  const auto b = sim->Simulate(scene, Moving(5), 1000000, 7);
  const auto d = sim->Simulate(scene, Moving(5), 1000000, 8);
  CHECK(a.power == b.power);
  CHECK(a.power != d.power);
}

TEST_CASE("receiver noise floor and saturation") {
  const RadarConfig c = QuietConfig();
  auto sim = RadarSimulator::Create(c);
  FakeScene empty;
  const auto s = sim->Simulate(empty, Moving(0), 1000000, 3);
  // E[10 log10(Gamma(k, 1/k))] = 10 (psi(k) - ln k) / ln 10. The smooth floor variation
  // is zero-mean in dB at its grid points but is interpolated in linear power (and clipped
  // at 0 counts), which lifts the mean by up to ~1 dB.
  double psi = -0.5772156649;
  for (int i = 1; i < c.noise_looks; ++i) psi += 1.0 / i;
  const double expect_db = 10.0 * (psi - std::log(double(c.noise_looks))) / std::log(10.0);
  double mean = 0;
  for (int a = 0; a < 400; ++a) mean += RowMean(s, a, 200, 1200);
  mean /= 400;
  CHECK(mean - (c.noise_counts + expect_db / c.db_per_count) > -0.5);
  CHECK(mean - (c.noise_counts + expect_db / c.db_per_count) < 1.2 / c.db_per_count);
  // Without the slow floor variation the fast noise alone matches tightly.
  RadarConfig flat = c;
  flat.ambient_noise_db = 0;
  flat.azimuth_gain_jitter_db = 0;
  const auto f = RadarSimulator::Create(flat)->Simulate(empty, Moving(0), 1000000, 3);
  double mean_flat = 0;
  for (int a = 0; a < 400; ++a) mean_flat += RowMean(f, a, 200, 1200);
  mean_flat /= 400;
  CHECK(std::abs(mean_flat - (c.noise_counts + expect_db / c.db_per_count)) < 0.3);
  // Transmitter feed-through makes the first bins bright, as on the real sensor.
  CHECK(RowMean(s, 10, 0, 6) > mean + 30);
  // A very strong wall saturates at 255.
  FakeScene strong;
  strong.planes.push_back({{4, 0, 0}, {-1, 0, 0}, 1e6f, 0.0f});
  const auto t = sim->Simulate(strong, Moving(0), 1000000, 3);
  CHECK(t.Row(0)[PeakBin(t, 0, 30, 1200)] == 255);
}

TEST_CASE("the paper's BFAR detector finds few false alarms in pure receiver noise") {
  // Odometry on simulated drives broke (drift ~70-100 %) when i.i.d. two-look noise made
  // ~250 false alarms a scan; the slowly drifting floor keeps the value spread without
  // them. Here: an empty scene, full Boreas sweep, the paper's detector settings.
  RadarConfig c;
  auto sim = RadarSimulator::Create(c);
  size_t total = 0;
  for (uint64_t seed : {1, 2, 3}) {
    const auto s = sim->Simulate(FakeScene{}, Moving(0), 1000000, seed);
    auto targets = radar::DetectRadarTargets(s);
    REQUIRE(targets.ok());
    total += targets->size();
  }
  MESSAGE("BFAR false alarms per empty scan: ", total / 3.0);
  CHECK(total / 3.0 < 60);
}

TEST_CASE("returns land at their range, in their azimuths, and past a semi-transparent surface") {
  RadarConfig c = QuietConfig();
  c.doppler_beta_s = 0;
  auto sim = RadarSimulator::Create(c);
  // Radar x axis = east; azimuth 0 looks along +x, azimuth 100 along -y (clockwise: z down).
  FakeScene scene;
  scene.planes.push_back({{15, 0, 0}, {-1, 0, 0}, 0.3f, 0.6f});   // foliage screen
  scene.planes.push_back({{35, 0, 0}, {-1, 0, 0}, 1.0f, 0.0f});   // wall behind it
  const auto s = sim->Simulate(scene, Moving(0), 1000000, 5);
  const int b15 = BinOf(c, 15), b35 = BinOf(c, 35);
  CHECK(std::abs(PeakBin(s, 0, 100, b15 + 100) - b15) <= 1);
  CHECK(std::abs(PeakBin(s, 0, b15 + 100, 1200) - b35) <= 1);
  const double floor = RowMean(s, 0, b15 + 50, b35 - 50);
  CHECK(s.Row(0)[b35] > floor + 25);  // the wall is visible through the foliage
  // Looking sideways (azimuth 100) there is nothing: no peak above the floor plus speckle.
  CHECK(RowMean(s, 100, 100, 1200) < floor + 3);
  // An opaque screen hides the wall completely.
  scene.planes[0].transmission = 0.0f;
  const auto o = sim->Simulate(scene, Moving(0), 1000000, 5);
  CHECK(o.Row(0)[b35] < s.Row(0)[b35] - 20);
  // Oblique walls are weaker than normal ones at the same range (incidence).
  const double az45 = 50;  // 45 degrees clockwise
  CHECK(s.Row(int(az45))[BinOf(c, 35 * std::sqrt(2.0))] < s.Row(0)[b35]);
}

TEST_CASE("distributed returns: the road at grazing incidence spreads over its footprint") {
  // Each ray stands for a cell of the fan; on the road at grazing incidence that cell covers
  // metres of range (dR = R tan(i) dElevation), so the road is a smooth clutter, not a spike
  // at each ray's range: spikes sit at ranges fixed to the sensor (h / tan of the ray's
  // elevation) and the BFAR detector finds them in every scan wherever the vehicle is.
  RadarConfig c;  // the Boreas fan, -12..+8 deg
  c.extended_surfaces = true;
  auto sim = RadarSimulator::Create(c);
  FakeScene road;
  road.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0.3f, 0.0f});
  size_t road_targets = 0;
  for (uint64_t seed : {1, 2, 3}) {
    const auto s = sim->Simulate(road, Moving(0), 1000000, seed);
    auto targets = radar::DetectRadarTargets(s);
    REQUIRE(targets.ok());
    for (const auto& t : targets->points) road_targets += t.position.norm() > 15.0;
  }
  // Point deposits gave 1,236 a scan here (1,921 in all, nearly five an azimuth). What is left
  // sits at 10-15 m, where the fan's lower edge (-12 deg from 2 m) meets the road.
  MESSAGE("BFAR targets a scan beyond 15 m on an empty road: ", road_targets / 3.0);
  CHECK(road_targets / 3.0 < 100);
  // A wall seen face-on stays a point return at its range.
  FakeScene wall = road;
  wall.planes.push_back({{30, 0, 0}, {-1, 0, 0}, 1.0f, 0.0f});
  const auto s = sim->Simulate(wall, Moving(0), 1000000, 4);
  CHECK(std::abs(PeakBin(s, 0, BinOf(c, 20), BinOf(c, 40)) - BinOf(c, 30)) <= 2);
}

TEST_CASE("Doppler shifts ranges by beta times the radial velocity") {
  RadarConfig c = QuietConfig();
  auto with = RadarSimulator::Create(c);
  c.doppler_beta_s = 0;
  auto without = RadarSimulator::Create(c);
  FakeScene scene;
  scene.planes.push_back({{30, 0, 0}, {-1, 0, 0}, 1.0f, 0.0f});   // ahead
  scene.planes.push_back({{-30, 0, 0}, {1, 0, 0}, 1.0f, 0.0f});   // behind
  const double v = 15.0;
  const auto s1 = with->Simulate(scene, Moving(v), 1000000, 9);
  const auto s0 = without->Simulate(scene, Moving(v), 1000000, 9);
  const double shift_bins = 0.049 * v / c.resolution_m;  // 12.3 bins
  // Ahead (azimuth 0): the sensor closes on the wall, radial velocity +v: range grows.
  const int a0 = PeakBin(s1, 0, 100, 1200) - PeakBin(s0, 0, 100, 1200);
  CHECK(std::abs(a0 - shift_bins) <= 1.5);
  // Behind (azimuth 200): radial velocity -v.
  const int a2 = PeakBin(s1, 200, 100, 1200) - PeakBin(s0, 200, 100, 1200);
  CHECK(std::abs(a2 + shift_bins) <= 1.5);
}

TEST_CASE("each azimuth is cast from the pose at its own time (motion distortion)") {
  RadarConfig c = QuietConfig();
  c.doppler_beta_s = 0;
  auto sim = RadarSimulator::Create(c);
  FakeScene scene;
  scene.planes.push_back({{40, 0, 0}, {-1, 0, 0}, 1.0f, 0.0f});
  const double v = 20.0;
  const auto s = sim->Simulate(scene, Moving(v, 1000000), 1000000, 2);
  // Azimuths 0 and 399 both look (almost) straight ahead but 249.4 ms apart.
  const int first = PeakBin(s, 0, 100, 1200), last = PeakBin(s, 399, 100, 1200);
  const double expect_bins = v * 399 * 625e-6 / c.resolution_m / std::cos(0.9 * M_PI / 180);
  CHECK(std::abs((first - last) - expect_bins) <= 2.0);
  // The stamped azimuth 199 is at the stamp's pose; it looks backwards (180 deg - 0.9).
}

TEST_CASE("weather: attenuation dims far targets, precipitation clutters the near range") {
  const RadarConfig c = QuietConfig();
  auto sim = RadarSimulator::Create(c);
  FakeScene scene;
  scene.planes.push_back({{60, 0, 0}, {-1, 0, 0}, 1.0f, 0.0f});
  const int b60 = BinOf(c, 60);
  RadarWeather heavy;
  heavy.attenuation_db_per_km = 50.0;  // 6 dB two-way at 60 m
  const auto clear = sim->Simulate(scene, Moving(0), 1000000, 4);
  const auto dim = sim->Simulate(scene, Moving(0), 1000000, 4, heavy);
  double d = 0;
  for (int a = 0; a < 5; ++a) d += clear.Row(a)[b60] - dim.Row(a)[b60];
  CHECK(d / 5 == doctest::Approx(6.0 / c.db_per_count).epsilon(0.25));
  const RadarWeather wet = RadarWeatherFor(0, 5.0, 0, /*wet_snow=*/true);
  CHECK(wet.HasClutter());
  const auto cl = sim->Simulate(FakeScene{}, Moving(0), 1000000, 4, wet);
  const auto cq = sim->Simulate(FakeScene{}, Moving(0), 1000000, 4);
  double near_c = 0, near_q = 0, far_c = 0, far_q = 0;
  for (int a = 0; a < 400; ++a) {
    near_c += RowMean(cl, a, BinOf(c, 3), BinOf(c, 8));
    near_q += RowMean(cq, a, BinOf(c, 3), BinOf(c, 8));
    far_c += RowMean(cl, a, BinOf(c, 40), BinOf(c, 60));
    far_q += RowMean(cq, a, BinOf(c, 40), BinOf(c, 60));
  }
  CHECK(near_c / 400 > near_q / 400 + 5);
  CHECK(std::abs(far_c - far_q) / 400 < 1.0);
  // Physics of the conversions: rain attenuates more than dry snow; fog barely at all.
  CHECK(RadarWeatherFor(10, 0, 0).attenuation_db_per_km > RadarWeatherFor(0, 10, 0).attenuation_db_per_km);
  CHECK(RadarWeatherFor(0, 0, 0.06).attenuation_db_per_km < 0.5);
  CHECK_FALSE(RadarWeatherFor(0, 0, 0.06).HasClutter());
}

TEST_CASE("bad configurations are errors naming the field; RADIATE preset") {
  RadarConfig c;
  c.num_bins = 0;
  auto r = RadarSimulator::Create(c);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("num_bins") != std::string::npos);
  c = RadarConfig{};
  c.rays_azimuth = 0;
  CHECK_FALSE(RadarSimulator::Create(c).ok());
  const RadarConfig rad = RadarConfig::RadiateCts350x();
  CHECK(rad.num_bins == 576);
  CHECK(rad.MaxRangeM() == doctest::Approx(100.0).epsilon(0.001));
}

}  // namespace
}  // namespace whiteout::sim

namespace whiteout::sim {
namespace {

// A facade along the road (scene y = -4 m, concrete) and a wall across it at x = 40 m.
class CanyonScene : public RadarScene {
 public:
  int Trace(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float far_m,
            std::span<RadarHit> out) const override {
    std::vector<RadarHit> hits;
    if (d.y() < -1e-6) {
      const float t = (-4.0f - o.y()) / d.y();
      if (t > 0 && t < far_m) {
        RadarHit h{t, std::abs(d.y()), 0.3f, 0.0f};
        h.permittivity = 5.24f;
        h.normal = Eigen::Vector3f(0, 1, 0);
        hits.push_back(h);
      }
    }
    if (d.x() > 1e-6) {
      const float t = (40.0f - o.x()) / d.x();
      if (t > 0 && t < far_m) hits.push_back({t, std::abs(d.x()), 1.0f, 0.0f});
    }
    std::sort(hits.begin(), hits.end(), [](auto& a, auto& b) { return a.range_m < b.range_m; });
    const int n = std::min<int>(hits.size(), out.size());
    std::copy_n(hits.begin(), n, out.begin());
    return n;
  }
};

TEST_CASE("facade multipath: the wall across the street appears behind the facade, off by default") {
  CanyonScene scene;
  RadarConfig c = QuietConfig();
  c.doppler_beta_s = 0;
  auto plain = RadarSimulator::Create(c);
  c.facade_multipath = true;
  auto mirrored = RadarSimulator::Create(c);
  REQUIRE(plain.ok());
  REQUIRE(mirrored.ok());
  const auto a = plain->Simulate(scene, Moving(0), 0, 4);
  const auto b = mirrored->Simulate(scene, Moving(0), 0, 4);
  // Azimuth 10 deg (radar y is scene -y): the facade at 4 / sin(10 deg) = 23.0 m blocks the
  // direct view; the mirrored path reaches the cross wall at 40.6 m.
  const int az = 11;
  const double theta = a.azimuths_rad[az];
  const double R = 4.0 / std::sin(theta) + (40.0 - 4.0 / std::tan(theta)) / std::cos(theta);
  const int bin = BinOf(c, R);
  const double off = RowMean(a, az, bin - 3, bin + 4), on = RowMean(b, az, bin - 3, bin + 4);
  MESSAGE("mirrored path " << R << " m: mean counts off " << off << ", on " << on);
  CHECK(on > off + 10);
  // At the facade itself nothing changes.
  const int wall = BinOf(c, 4.0 / std::sin(theta));
  CHECK(std::abs(PeakBin(a, az, wall - 10, wall + 10) - PeakBin(b, az, wall - 10, wall + 10)) <= 1);
}

}  // namespace
}  // namespace whiteout::sim
