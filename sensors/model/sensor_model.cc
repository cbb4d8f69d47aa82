#include "sensors/model/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace whiteout::sensors {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

// Angle in [0, 2 pi).
double Wrap(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}

}  // namespace

std::string RadarModel::Describe() const {
  return name + ": " + (num_bins > 0 ? std::to_string(num_bins) + " bins x " : "bins of ") +
         Num(resolution_m) + " m, offset " + Num(range_offset_m) + " m, " +
         (num_azimuths > 0 ? std::to_string(num_azimuths) : std::string("any number of")) +
         " azimuths, " + Num(1e6 / sweep_period_us) + " Hz (" + source + ")";
}

std::string LidarModel::Describe() const {
  return name + ": " + (num_rings > 0 ? std::to_string(num_rings) : std::string("any")) +
         " rings, " + Num(1e6 / rotation_period_us) + " Hz, point time " +
         (point_time == LidarPointTime::kStored ? "stored" : "from azimuth") + " (" + source +
         ")";
}

RadarModel BoreasRadarModelByDate(int64_t stamp_us) {
  RadarModel m;
  const bool before = stamp_us / 1000000 < boreas::kRadarUpgradeUnixS;
  m.name = before ? "Navtech CIR304-H (Boreas, before the 2021-09-21 upgrade)"
                  : "Navtech (Boreas, after the 2021-09-21 upgrade)";
  m.source = "Boreas default by date: no sensors.yaml in the sequence folder";
  m.resolution_m = boreas::BoreasRadarResolution(stamp_us);
  m.range_offset_m = boreas::kRadarRangeOffsetM;
  m.num_azimuths = 400;
  // Published for the old sensor (docs/BOREAS.md: 3360 bins, 200.256 m); the new sensor's
  // bin count is not documented, so it is not checked.
  m.num_bins = before ? 3360 : 0;
  m.sweep_period_us = 250000;
  return m;
}

RadarModel RadiateRadarModel() {
  RadarModel m;
  m.name = "Navtech CTS350-X (RADIATE)";
  m.source = "RADIATE SDK: 576 range bins to 100 m, 400 azimuths";
  m.resolution_m = 0.173611;
  m.range_offset_m = 0.0;  // RADIATE: "index 0 represents 0 meters"
  m.num_azimuths = 400;
  m.num_bins = 576;
  return m;
}

RadarModel OxfordRadarModel() {
  RadarModel m;
  m.name = "Navtech CTS350-X (Oxford Radar RobotCar)";
  // The dataset paper: 4.38 cm bins, 3768 of them, 165 m. (Its SDK hard-codes 0.0432 m;
  // a sensors.yaml beside the data overrides either.)
  m.source = "Oxford Radar RobotCar dataset paper: 3768 bins of 0.0438 m, 400 azimuths";
  m.resolution_m = 0.0438;
  m.range_offset_m = 0.0;
  m.num_azimuths = 400;
  m.num_bins = 3768;
  return m;
}

RadarModel MulranRadarModel() {
  RadarModel m;
  m.name = "Navtech CIR204-H (MulRan)";
  m.source = "MulRan dataset: polar images of 3360 bins of 0.05952 m, 400 azimuths";
  m.resolution_m = 0.05952;
  m.range_offset_m = 0.0;
  m.num_azimuths = 400;
  m.num_bins = 3360;
  return m;
}

LidarModel AlphaPrimeLidarModel() {
  LidarModel m;
  m.name = "Velodyne Alpha-Prime (Boreas)";
  m.source = "Boreas: 128 lasers, 10 Hz, per-point time in the file";
  m.num_rings = 128;
  m.rotation_period_us = 100000;
  m.point_time = LidarPointTime::kStored;
  return m;
}

LidarModel SpinningLidarModel(std::string name, int rings, int64_t rotation_period_us,
                              double stamp_fraction) {
  LidarModel m;
  m.name = std::move(name);
  m.num_rings = rings;
  m.rotation_period_us = rotation_period_us;
  m.point_time = LidarPointTime::kFromAzimuth;
  m.stamp_fraction = stamp_fraction;
  return m;
}

Status ValidateRadarModel(const RadarModel& m, const std::string& where) {
  auto bad = [&](const std::string& what) { return Error{where + ": radar model: " + what}; };
  if (!(m.resolution_m > 0.0) || !std::isfinite(m.resolution_m))
    return bad("resolution_m must be positive, got " + Num(m.resolution_m));
  if (!std::isfinite(m.range_offset_m)) return bad("range_offset_m must be finite");
  if (m.num_azimuths < 0 || m.num_bins < 0) return bad("azimuths and range_bins must be >= 0");
  if (m.encoder_ticks < 1) return bad("encoder_ticks must be positive");
  if (m.sweep_period_us <= 0) return bad("sweep period must be positive");
  return Ok{};
}

Status ValidateLidarModel(const LidarModel& m, const std::string& where) {
  auto bad = [&](const std::string& what) { return Error{where + ": lidar model: " + what}; };
  if (m.num_rings < 0) return bad("rings must be >= 0");
  if (!(m.max_range_m > 0.0) || !std::isfinite(m.max_range_m)) return bad("max_range_m must be positive");
  if (!(m.max_intensity >= 0.0) || !std::isfinite(m.max_intensity)) return bad("max_intensity must be >= 0");
  if (m.rotation_period_us <= 0) return bad("rotation period must be positive");
  if (!(m.stamp_fraction >= 0.0 && m.stamp_fraction <= 1.0))
    return bad("stamp_fraction must be in [0, 1]");
  if (!(m.min_sweep_fraction >= 0.0 && m.min_sweep_fraction <= 1.0))
    return bad("min_sweep_fraction must be in [0, 1]");
  return Ok{};
}

Status CheckRadarScan(const boreas::RadarScan& scan, const RadarModel& model,
                      const std::string& file) {
  const std::string where = file + ": ";
  const int m = scan.num_azimuths();
  if (model.num_azimuths > 0 && m != model.num_azimuths) {
    return Error{where + std::to_string(m) + " azimuth rows, but the " + model.name + " has " +
                 std::to_string(model.num_azimuths) + " per sweep (missing or extra rows)"};
  }
  if (model.num_bins > 0 && scan.num_bins != model.num_bins) {
    return Error{where + std::to_string(scan.num_bins) + " range bins, but the " + model.name +
                 " has " + std::to_string(model.num_bins) + " (another sensor's scan?)"};
  }
  if (m == 0) return Error{where + "no azimuths"};
  if (scan.encoder.size() != size_t(m)) return Error{where + "encoder count differs from rows"};
  // Encoders: in range, and turning once round in order (at most one wrap past zero).
  int wraps = 0;
  for (int a = 0; a < m; ++a) {
    if (scan.encoder[a] >= model.encoder_ticks) {
      return Error{where + "row " + std::to_string(a) + ": encoder value " +
                   std::to_string(scan.encoder[a]) + " outside 0.." +
                   std::to_string(model.encoder_ticks - 1)};
    }
    const bool back = a > 0 && scan.encoder[a] <= scan.encoder[a - 1];
    if ((back && ++wraps > 1) || (wraps == 1 && scan.encoder[a] >= scan.encoder[0])) {
      return Error{where + "row " + std::to_string(a) + ": encoder values do not turn once round " +
                   "in order (" + std::to_string(scan.encoder[a - 1]) + " then " +
                   std::to_string(scan.encoder[a]) + ")"};
    }
  }
  // The rows' times span about one sweep: twice the period means rows from two sweeps.
  const int64_t span = scan.azimuth_times_us.back() - scan.azimuth_times_us.front();
  if (span > 2 * model.sweep_period_us) {
    return Error{where + "azimuth times span " + std::to_string(span) + " us, more than two " +
                 "sweeps of the " + model.name};
  }
  // Each row is within one period of the file's stamp (the time of a row mid-sweep on
  // Boreas; a row at the start or end on other layouts still passes).
  for (int a = 0; a < m; ++a) {
    const int64_t off = scan.azimuth_times_us[a] - scan.stamp_us;
    if (off > model.sweep_period_us || off < -model.sweep_period_us) {
      return Error{where + "row " + std::to_string(a) + ": azimuth time " +
                   std::to_string(scan.azimuth_times_us[a]) + " us is " + std::to_string(off) +
                   " us from the file's stamp, more than one sweep (" +
                   std::to_string(model.sweep_period_us) + " us) of the " + model.name};
    }
  }
  return Ok{};
}

Status CheckLidarScan(const boreas::LidarScan& scan, const LidarModel& model,
                      const std::string& file) {
  const std::string where = file + ": ";
  if (scan.points.empty()) return Error{where + "no points"};
  const double period_s = model.rotation_period_us * 1e-6;
  // A point's time lies within its turn: from the stamp's fraction of the turn back to the
  // turn's start, forward to its end; half a turn of margin either side for a stamp set a
  // little off the sweep's middle.
  const double t_lo = -(model.stamp_fraction + 0.5) * period_s;
  const double t_hi = (1.5 - model.stamp_fraction) * period_s;
  auto bad = [&](size_t i, const std::string& what) {
    return Error{where + "point " + std::to_string(i) + ": " + what};
  };
  float t_min = scan.points[0].t, t_max = t_min;
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const boreas::LidarPoint& p = scan.points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      return bad(i, "coordinates not finite");
    const double range = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
    if (range > model.max_range_m) {
      return bad(i, "range " + Num(range) + " m is beyond the " + Num(model.max_range_m) +
                        " m the " + model.name + " can return");
    }
    if (!(p.intensity >= 0.0f && p.intensity <= model.max_intensity)) {
      return bad(i, "intensity " + Num(p.intensity) + " outside 0.." + Num(model.max_intensity) +
                        " (" + model.name + ")");
    }
    const float id = p.laser_id;
    if (!(id >= 0.0f) || id != std::floor(id) ||
        (model.num_rings > 0 && !(id < float(model.num_rings)))) {
      const std::string want = model.num_rings > 0
                                   ? "an integer in 0.." + std::to_string(model.num_rings - 1)
                                   : std::string("a non-negative integer");
      return bad(i, "laser id " + Num(id) + " is not " + want + " (" + model.name + ")");
    }
    if (!std::isfinite(p.t)) return bad(i, "time not finite");
    if (!(p.t >= t_lo && p.t <= t_hi)) {
      return bad(i, "time " + Num(p.t) + " s from the stamp is outside the sweep (" + Num(t_lo) +
                        ".." + Num(t_hi) + " s for a " + Num(period_s) + " s turn of the " +
                        model.name + ")");
    }
    t_min = std::min(t_min, p.t);
    t_max = std::max(t_max, p.t);
  }
  const double span_s = double(t_max) - double(t_min);
  if (span_s > 1.5 * period_s) {
    return Error{where + "points span " + Num(span_s) + " s, more than one turn (" +
                 Num(period_s) + " s) of the " + model.name};
  }
  if (span_s < model.min_sweep_fraction * period_s) {
    return Error{where + "points span only " + Num(span_s) + " s of a " + Num(period_s) +
                 " s turn (" + std::to_string(scan.points.size()) +
                 " points): the sweep is cut short (file truncated?)"};
  }
  return Ok{};
}

void AssignPointTimesFromAzimuth(const LidarModel& model, boreas::LidarScan* scan) {
  auto& pts = scan->points;
  if (pts.empty()) return;
  const double period_s = model.rotation_period_us * 1e-6;
  const double sign = model.clockwise ? -1.0 : 1.0;  // clockwise: azimuth decreases in time
  const double start = std::atan2(pts[0].y, pts[0].x);
  const size_t n = pts.size();
  auto turned = [&](size_t i) { return Wrap(sign * (std::atan2(pts[i].y, pts[i].x) - start)) / kTwoPi; };
  // Only a file that reached past half a turn by its last quarter can end back at the seam.
  const bool whole_turn = turned(3 * n / 4) > 0.5;
  for (size_t i = 0; i < n; ++i) {
    double frac = turned(i);
    // Firing order: a point near the seam belongs to the end it is listed at (lasers of
    // one firing sit at slightly different azimuths, so the first ones can read ~1).
    if (frac > 0.75 && i < n / 4) frac = 0.0;
    if (frac < 0.25 && i > 3 * n / 4 && whole_turn) frac = 1.0;
    pts[i].t = static_cast<float>((frac - model.stamp_fraction) * period_s);
  }
}

}  // namespace whiteout::sensors
