// One entry point for every dataset folder whiteout reads: detects the layout and returns
// the matching Sequence (commands call this rather than a dataset's own reader).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "sensors/sequence/sequence.h"

namespace whiteout::sensors {

enum class DatasetLayout { kBoreas, kRadiate, kOxford, kMulran };

struct OpenedSequence {
  std::unique_ptr<Sequence> sequence;
  DatasetLayout layout = DatasetLayout::kBoreas;
  // The sensor models in use, one line each, with where they came from (a sensors.yaml,
  // the dataset's documented default): worth printing before a run.
  std::string radar_model, lidar_model;
  // What the reader assumed rather than read (e.g. MulRan's published extrinsics).
  std::vector<std::string> warnings;
};

// RADIATE: Navtech_Polar.txt or velo_lidar.txt inside. Oxford Radar RobotCar:
// velodyne_left/ or radar.timestamps inside. MulRan: sensor_data/radar/polar/ or
// sensor_data/Ouster/ inside. Boreas: calib/, applanix/, lidar/ or radar/. Anything else is an error naming the folder and the layouts
// looked for.
Result<OpenedSequence> OpenSequenceDescribed(const std::filesystem::path& dir);

// The same, the Sequence alone: a drop-in for BoreasFolder::Open in the commands.
Result<std::unique_ptr<Sequence>> OpenSequence(const std::filesystem::path& dir);


}  // namespace whiteout::sensors
