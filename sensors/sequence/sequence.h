// The one sequence interface the pipeline consumes: sensor frames in time order,
// calibration, and ground truth where there is one. A Boreas folder on disk is one
// implementation; the simulator (frames made on demand) is another.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "core/base/result.h"
#include "sensors/boreas/calibration.h"
#include "sensors/boreas/lidar_scan.h"
#include "sensors/boreas/pose.h"
#include "sensors/boreas/radar_scan.h"

namespace whiteout::sensors {

enum class Sensor { kLidar, kRadar };

class Sequence {
 public:
  virtual ~Sequence() = default;

  // e.g. "boreas-2021-08-05-13-34".
  virtual std::string Name() const = 0;
  virtual const boreas::Calibration& Calibration() const = 0;

  // Frame stamps (microseconds) of one sensor, ascending; empty if the sensor is absent.
  virtual std::span<const int64_t> FrameTimes(Sensor sensor) const = 0;
  // Frame `index` of FrameTimes(kLidar) / FrameTimes(kRadar); an Error names what failed.
  virtual Result<boreas::LidarScan> Lidar(size_t index) const = 0;
  virtual Result<boreas::RadarScan> Radar(size_t index) const = 0;

  // Ground truth at that sensor's frame times (T_enu_sensor), in the same order as
  // FrameTimes(sensor); empty when the sequence has none. A sequence with poses but no
  // frames of that sensor (a ground-truth-only Boreas folder) returns all its poses.
  virtual std::span<const boreas::PoseRecord> GroundTruth(Sensor sensor) const = 0;
};

}  // namespace whiteout::sensors
