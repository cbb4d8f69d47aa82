// What a radar or lidar produces (bin size, range, azimuth count, timing), declared by the
// dataset's metadata, a sensors.yaml beside the data, or an option; never guessed. Each
// Sequence reader checks every scan against its declared model, so a scan that disagrees
// (missing azimuth rows, a truncated sweep, another sensor's bins) is an error naming the
// file instead of a silently wrong odometry.
#pragma once

#include <cstdint>
#include <string>

#include "core/base/result.h"
#include "sensors/boreas/lidar_scan.h"
#include "sensors/boreas/radar_scan.h"

namespace whiteout::sensors {

struct RadarModel {
  std::string name;              // e.g. "Navtech CIR304-H"
  std::string source;            // where the model came from, for messages and logs
  double resolution_m = 0.0;     // metres per range bin
  double range_offset_m = 0.0;   // range_m = bin * resolution_m + range_offset_m
  int num_azimuths = 0;          // rows per sweep; 0: not checked
  int num_bins = 0;              // range bins per azimuth; 0: not checked
  int encoder_ticks = 5600;      // encoder counts per turn
  int64_t sweep_period_us = 250000;

  double MaxRangeM() const { return num_bins * resolution_m + range_offset_m; }
  std::string Describe() const;  // one line: name, bins, resolution, azimuths, source
};

// How per-point time is obtained when a format stores none.
enum class LidarPointTime {
  kStored,       // the file stores each point's time (Boreas .bin field t)
  kFromAzimuth,  // from the point's azimuth, the rotation direction and the sweep's seam
};

struct LidarModel {
  std::string name;               // e.g. "Velodyne Alpha-Prime"
  std::string source;
  int num_rings = 0;              // laser_id must be an integer in [0, num_rings); 0: any
  int64_t rotation_period_us = 100000;
  LidarPointTime point_time = LidarPointTime::kStored;
  // For kFromAzimuth: the frame stamp is the time of this fraction of the turn (0: first
  // point, 0.5: middle, 1: last), and the sensor turns clockwise seen from above (every
  // Velodyne and Ouster does) unless told otherwise.
  double stamp_fraction = 0.5;
  bool clockwise = true;
  // A sweep whose points span less than this fraction of a turn (in time, or in azimuth
  // for kFromAzimuth) is rejected as truncated. 0.5 still accepts a sensor blocked over
  // half its field of view (snow on the window).
  double min_sweep_fraction = 0.5;
  // The farthest return the sensor reports; a point beyond it is a corrupt record. The
  // default is the Velodyne Alpha-Prime's specified 300 m (docs/BOREAS.md) plus 10 %, the
  // longest-range lidar the project reads or simulates (the simulator stops at 300 m).
  double max_range_m = 330.0;
  // Intensity as stored: a Velodyne reports calibrated reflectivity in one byte (0-100
  // diffuse, 101-255 retro-reflective); the simulator writes 0..255, the real RADIATE
  // HDL-32 sweeps (../shared/data/radiate-fog) hold 0..145.
  double max_intensity = 255.0;

  std::string Describe() const;
};

// The Boreas Navtech: CIR304-H (0.0596 m x 3360 bins) before the 2021-09-21 upgrade,
// 0.04381 m after; 400 azimuths, -0.31 m offset, 4 Hz. The Boreas default by date is used
// only when nothing else declares the model, and says so in `source`.
RadarModel BoreasRadarModelByDate(int64_t stamp_us);
// RADIATE's Navtech CTS350-X: 576 bins x 0.173611 m (100 m), 400 azimuths, 4 Hz.
RadarModel RadiateRadarModel();
// Oxford Radar RobotCar's Navtech CTS350-X: 3768 bins x 0.0438 m, 400 azimuths, 4 Hz.
RadarModel OxfordRadarModel();
// MulRan's Navtech CIR204-H: 3360 bins x 0.05952 m, 400 azimuths, 4 Hz.
RadarModel MulranRadarModel();

// The Boreas Velodyne Alpha-Prime: 128 rings, 10 Hz, per-point time stored.
LidarModel AlphaPrimeLidarModel();
// A spinning lidar with `rings` lasers and no stored time (HDL-32/64, OS1-64 CSV/bin).
LidarModel SpinningLidarModel(std::string name, int rings, int64_t rotation_period_us,
                              double stamp_fraction);

// Checks the model itself (positive resolution, ...); `where` names its source.
Status ValidateRadarModel(const RadarModel& model, const std::string& where);
Status ValidateLidarModel(const LidarModel& model, const std::string& where);

// Checks a scan against its model: azimuth count, bin count, encoder values in
// [0, ticks) turning once round in order, azimuth times spanning about one sweep and
// every row within one sweep period of the file's stamp. The error names `file`.
Status CheckRadarScan(const boreas::RadarScan& scan, const RadarModel& model,
                      const std::string& file);
// Checks a scan against its model: finite coordinates within the sensor's range,
// intensity within 0..max_intensity, laser ids integers below the ring count, each
// point's time within the sweep (the stamp's fraction of the turn, half a turn of
// margin either side), and the sweep's extent (a sweep cut short, e.g. a file truncated
// on a point boundary, is an error). The error names `file`, the point and the field.
Status CheckLidarScan(const boreas::LidarScan& scan, const LidarModel& model,
                      const std::string& file);

// Gives every point its time within the sweep from its azimuth (for formats with none):
// the first point of the file is taken as the start of the turn (files list points in
// firing order), each point's time is its clockwise (or counter-clockwise) angle from
// there over 2 pi times the rotation period, minus the stamp's own fraction of the turn.
void AssignPointTimesFromAzimuth(const LidarModel& model, boreas::LidarScan* scan);

}  // namespace whiteout::sensors
