#include "sim/sequence/simulated_sequence.h"

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "sensors/radar/radar_detect.h"
#include "sensors/sequence/boreas_folder.h"
#include "sensors/sequence/write_sequence.h"
#include "tests/support/shared_data.h"

namespace whiteout::sim {
namespace {

namespace fs = std::filesystem;
using sensors::Sensor;

Route ShortRoute() {
  auto calib = LoadBoreasCalibration(testing::SharedDataPath("boreas-calib"));
  REQUIRE(calib.ok());
  SyntheticRouteConfig rc;
  rc.waypoints_en = {{0, 0}, {12, 0}, {24, 2}};
  rc.cruise_speed_mps = 8;
  rc.accel_mps2 = 4;
  rc.calibration = *calib;
  auto route = MakeSyntheticRoute(rc);
  REQUIRE_MESSAGE(route.ok(), route.error().message);
  // Keep the test quick: three lidar and two radar frames.
  route->lidar_times_us.resize(3);
  route->radar_times_us.resize(2);
  return std::move(*route);
}

SimulationOptions SmallOptions(uint64_t seed) {
  SimulationOptions o;
  o.seed = seed;
  o.lidar.firings_per_revolution = 600;  // 0.6 deg steps: a third of the rays
  o.radar.num_bins = 1680;               // 100 m
  return o;
}

fs::path TempDir(const std::string& name) {
  const char* tmp = std::getenv("TEST_TMPDIR");
  return fs::path(tmp ? tmp : "/tmp") / name;
}

TEST_CASE("identical seeds give identical frames; another seed other noise") {
  auto a = SimulatedSequence::Create(ShortRoute(), SmallOptions(5));
  auto b = SimulatedSequence::Create(ShortRoute(), SmallOptions(5));
  auto c = SimulatedSequence::Create(ShortRoute(), SmallOptions(6));
  REQUIRE_MESSAGE(a.ok(), a.error().message);
  REQUIRE(b.ok());
  REQUIRE(c.ok());
  auto la = (*a)->Lidar(1), lb = (*b)->Lidar(1), lc = (*c)->Lidar(1);
  REQUIRE(la.ok());
  REQUIRE(la->points.size() > 1000);
  REQUIRE(la->points.size() == lb->points.size());
  bool same = true;
  for (size_t i = 0; i < la->points.size(); ++i)
    same = same && la->points[i].x == lb->points[i].x && la->points[i].intensity == lb->points[i].intensity;
  CHECK(same);
  bool all_same_c = la->points.size() == lc->points.size();
  for (size_t i = 0; all_same_c && i < la->points.size(); ++i)
    all_same_c = la->points[i].x == lc->points[i].x;
  CHECK_FALSE(all_same_c);
  auto ra = (*a)->Radar(0), rb = (*b)->Radar(0), rc = (*c)->Radar(0);
  REQUIRE(ra.ok());
  CHECK(ra->power == rb->power);
  CHECK(ra->power != rc->power);
  // Frames differ from one another (noise streams are per frame).
  auto ra1 = (*a)->Radar(1);
  CHECK(ra1->power != ra->power);
  CHECK_FALSE((*a)->Lidar(99).ok());
  CHECK_FALSE((*a)->Radar(99).ok());
}

TEST_CASE("ground truth is exactly the pose each frame was rendered with") {
  auto seq = SimulatedSequence::Create(ShortRoute(), SmallOptions(3));
  REQUIRE(seq.ok());
  const SimulatedSequence& s = **seq;
  const Route& r = s.route();
  REQUIRE(s.GroundTruth(Sensor::kLidar).size() == s.FrameTimes(Sensor::kLidar).size());
  REQUIRE(s.GroundTruth(Sensor::kRadar).size() == s.FrameTimes(Sensor::kRadar).size());
  for (size_t i = 0; i < s.FrameTimes(Sensor::kLidar).size(); ++i) {
    const auto& gt = s.GroundTruth(Sensor::kLidar)[i];
    CHECK(gt.t_us == s.FrameTimes(Sensor::kLidar)[i]);
    const SensorState st = r.trajectory.LidarStateAt(gt.t_us);
    CHECK((gt.T_enu_sensor.Matrix() - st.T_enu_sensor.Matrix()).norm() < 1e-9);
  }
  for (size_t i = 0; i < s.FrameTimes(Sensor::kRadar).size(); ++i) {
    const auto& gt = s.GroundTruth(Sensor::kRadar)[i];
    const SensorState st = r.trajectory.StateAt(gt.t_us, r.T_lidar_radar());
    CHECK((gt.T_enu_sensor.Matrix() - st.T_enu_sensor.Matrix()).norm() < 1e-9);
    CHECK((gt.velocity_enu - st.velocity_enu).norm() < 1e-9);
    auto scan = s.Radar(i);
    REQUIRE(scan.ok());
    CHECK(scan->stamp_us == gt.t_us);
    CHECK(scan->azimuth_times_us[199] == gt.t_us);
  }
  // The rendered points agree with that pose: lidar points fired near the sweep middle,
  // moved to the local frame with the ground-truth pose, lie on the World's ground.
  auto scan = s.Lidar(1);
  REQUIRE(scan.ok());
  const geometry::SE3 T_local_lidar = s.T_local_enu() * s.GroundTruth(Sensor::kLidar)[1].T_enu_sensor;
  int n = 0, on_ground = 0;
  for (const auto& p : scan->points) {
    if (std::abs(p.t) > 0.004 || p.z > -1.0) continue;  // near mid-sweep, pointing down
    const Eigen::Vector3d q = T_local_lidar * Eigen::Vector3d(p.x, p.y, p.z);
    if (Eigen::Vector2d(p.x, p.y).norm() > 12) continue;
    ++n;
    if (std::abs(q.z() - s.world().GroundZ(q.x(), q.y())) < 0.15) ++on_ground;
  }
  REQUIRE(n > 20);
  CHECK(on_ground > 0.8 * n);
}

// Fraction of the strong BFAR targets of radar frame 1 that lie within 0.5 m of a
// (non-ground) surface in their beam, each target placed with the pose at its azimuth's
// time (or at the frame stamp when per_azimuth_pose is false).
double TargetsOnSurfaces(const SimulatedSequence& s, bool per_azimuth_pose, int* count) {
  const Route& r = s.route();
  auto scan = s.Radar(1);
  REQUIRE(scan.ok());
  radar::RadarDetectConfig det;
  det.min_range_m = 5.0;
  det.max_range_m = 60.0;
  auto targets = radar::DetectRadarTargets(*scan, det);
  REQUIRE(targets.ok());
  REQUIRE(targets->size() > 50);
  int n = 0, on_surface = 0;
  for (const auto& p : targets->points) {
    // Strong targets only (about 20 dB over the noise floor): weak detections include BFAR
    // false alarms on speckled noise and ground returns of the downward part of the fan.
    if (p.intensity < 0.3f) continue;
    const int64_t t = per_azimuth_pose ? scan->stamp_us + int64_t(std::llround(p.dt_s * 1e6))
                                       : scan->stamp_us;
    const SensorState st = r.trajectory.StateAt(t, r.T_lidar_radar());
    const geometry::SE3 T_local_radar = s.T_local_enu() * st.T_enu_sensor;
    const Eigen::Vector3d a_radar = p.position.cast<double>().normalized();
    const Eigen::Vector3d a_local = T_local_radar.Rotation() * a_radar;
    const double range = p.position.norm();
    // Is there a surface at that range (plus the Doppler shift) anywhere in the vertical
    // fan of that azimuth? Low objects (cars, hedges, curbs) are seen only by the
    // downward rays; foliage lets later surfaces through.
    const double doppler = s.options().radar.doppler_beta_s * st.velocity_enu.dot(a_local);
    const double az = std::atan2(a_radar.y(), a_radar.x());
    bool found = false;
    for (double e_deg = -12; e_deg <= 8 && !found; e_deg += 0.5) {
      const double e = e_deg * M_PI / 180;
      const Eigen::Vector3d d_radar(std::cos(az) * std::cos(e), std::sin(az) * std::cos(e), -std::sin(e));
      const Eigen::Vector3f d = (T_local_radar.Rotation() * d_radar).cast<float>();
      std::array<SurfaceHit, 4> hits;
      const int k = s.world().AllHits(T_local_radar.Translation().cast<float>(), d, 100.0f, hits);
      for (int h = 0; h < k; ++h) {
        // Not the road: at some elevation the ground lies at almost any range.
        if (s.world().objects()[hits[h].geometry_id].kind == ObjectKind::kGround) continue;
        if (std::abs(range - (hits[h].range_m + doppler)) < 0.5) found = true;
      }
    }
    ++n;
    if (found) ++on_surface;
  }
  *count = n;
  return n ? double(on_surface) / n : 0.0;
}

TEST_CASE("radar targets found by the real detector sit on the World's surfaces") {
  // End to end through the reader-side conventions: azimuth direction (x = r cos, y = r sin
  // in the radar frame), per-azimuth times, the radar extrinsic and the Doppler sign.
  auto seq = SimulatedSequence::Create(ShortRoute(), SmallOptions(4));
  REQUIRE(seq.ok());
  int n = 0;
  const double f = TargetsOnSurfaces(**seq, true, &n);
  MESSAGE((f * 100), " % of ", n, " strong BFAR targets within 0.5 m of a surface in their beam");
  REQUIRE(n > 20);
  // Measured 96 % (161 of 168); with the azimuth mirrored (a sign error in the angle
  // convention) it falls to 32 %. The rest: double-bounce ghosts and range sidelobes.
  CHECK(f > 0.8);

  // Ablation: without motion distortion every azimuth is rendered from the stamp pose,
  // and without Doppler the ranges are unshifted.
  SimulationOptions still = SmallOptions(4);
  still.motion_distortion = false;
  still.radar.doppler_beta_s = 0.0;
  auto frozen = SimulatedSequence::Create(ShortRoute(), still);
  REQUIRE(frozen.ok());
  CHECK(TargetsOnSurfaces(**frozen, false, &n) > 0.8);
  CHECK((*frozen)->Radar(1)->power != (*seq)->Radar(1)->power);
}

TEST_CASE("written to disk and read back it is the same sequence; the folder passes the readers") {
  auto seq = SimulatedSequence::Create(ShortRoute(), SmallOptions(9));
  REQUIRE(seq.ok());
  const SimulatedSequence& s = **seq;
  const fs::path out = TempDir("sim_seq_roundtrip") / s.Name();
  fs::remove_all(out.parent_path());
  fs::create_directories(out.parent_path());
  size_t calls = 0;
  Status st = sensors::WriteSequence(s, out, [&](size_t, size_t) { ++calls; });
  REQUIRE_MESSAGE(st.ok(), st.error().message);
  CHECK(calls == 5);
  CHECK(fs::exists(out / "applanix/lidar_poses.csv"));
  CHECK(fs::exists(out / "applanix/radar_poses.csv"));
  CHECK(fs::exists(out / "calib/T_radar_lidar.txt"));
  auto folder = sensors::BoreasFolder::Open(out);
  REQUIRE_MESSAGE(folder.ok(), folder.error().message);
  const auto& f = **folder;
  CHECK(f.Name() == s.Name());
  for (Sensor sensor : {Sensor::kLidar, Sensor::kRadar}) {
    REQUIRE(f.FrameTimes(sensor).size() == s.FrameTimes(sensor).size());
    for (size_t i = 0; i < s.FrameTimes(sensor).size(); ++i) {
      CHECK(f.FrameTimes(sensor)[i] == s.FrameTimes(sensor)[i]);
      const auto& a = f.GroundTruth(sensor)[i];
      const auto& b = s.GroundTruth(sensor)[i];
      CHECK(a.t_us == b.t_us);
      CHECK((a.T_enu_sensor.Matrix() - b.T_enu_sensor.Matrix()).norm() < 1e-9);
      CHECK((a.velocity_enu - b.velocity_enu).norm() < 1e-12);
    }
  }
  CHECK((f.Calibration().T_radar_lidar.Matrix() - s.Calibration().T_radar_lidar.Matrix()).norm() < 1e-9);
  CHECK((f.Calibration().T_applanix_lidar.Matrix() - s.Calibration().T_applanix_lidar.Matrix()).norm() < 1e-9);
  for (size_t i = 0; i < s.FrameTimes(Sensor::kRadar).size(); ++i) {
    auto a = f.Radar(i);
    auto b = s.Radar(i);
    REQUIRE_MESSAGE(a.ok(), a.error().message);
    CHECK(a->power == b->power);
    CHECK(a->azimuth_times_us == b->azimuth_times_us);
    CHECK(a->encoder == b->encoder);
    CHECK(a->resolution_m == doctest::Approx(b->resolution_m));
  }
  for (size_t i = 0; i < s.FrameTimes(Sensor::kLidar).size(); ++i) {
    auto a = f.Lidar(i);
    auto b = s.Lidar(i);
    REQUIRE(a.ok());
    REQUIRE(a->points.size() == b->points.size());
    bool same = true;
    for (size_t k = 0; k < a->points.size(); ++k)
      same = same && a->points[k].x == b->points[k].x && a->points[k].y == b->points[k].y &&
             a->points[k].z == b->points[k].z && a->points[k].t == b->points[k].t &&
             a->points[k].laser_id == b->points[k].laser_id;
    CHECK(same);
  }
}

}  // namespace
}  // namespace whiteout::sim

namespace whiteout::sim {
namespace {

TEST_CASE("traffic: frames deterministic from the seed, parked cars drawn per drive, off unchanged") {
  SimulationOptions on = SmallOptions(5);
  on.traffic = true;
  auto a = SimulatedSequence::Create(ShortRoute(), on);
  auto b = SimulatedSequence::Create(ShortRoute(), on);
  auto plain = SimulatedSequence::Create(ShortRoute(), SmallOptions(5));
  on.seed = 6;
  auto other = SimulatedSequence::Create(ShortRoute(), on);
  REQUIRE_MESSAGE(a.ok(), a.error().message);
  REQUIRE(b.ok());
  REQUIRE(plain.ok());
  REQUIRE(other.ok());
  REQUIRE((*a)->traffic() != nullptr);
  CHECK((*plain)->traffic() == nullptr);
  CHECK(!(*a)->traffic()->agents().empty());
  for (size_t i : {size_t(0), size_t(2)}) {
    auto la = (*a)->Lidar(i), lb = (*b)->Lidar(i);
    REQUIRE(la.ok());
    REQUIRE(la->points.size() == lb->points.size());
    CHECK(std::memcmp(la->points.data(), lb->points.data(), la->points.size() * sizeof(boreas::LidarPoint)) == 0);
  }
  auto ra = (*a)->Radar(1), rb = (*b)->Radar(1);
  REQUIRE(ra.ok());
  CHECK(ra->power == rb->power);
  // Each drive its own parked cars: the two seeds' parked cars are not where the other's are.
  auto parked = [](const SimulatedSequence& s) {
    std::vector<Eigen::Vector3f> out;
    for (const auto& o : s.world().objects())
      if (o.kind == ObjectKind::kParkedCar) out.push_back(o.center_local);
    return out;
  };
  const auto pa = parked(**a), po = parked(**other), pp = parked(**plain);
  CHECK(pa != po);
  CHECK(pa != pp);
}

}  // namespace
}  // namespace whiteout::sim
