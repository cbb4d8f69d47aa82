// A small valid file of every kind the project reads, written with the project's own
// writers, for the mutation suite to corrupt.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "sensors/model/sensor_model.h"

namespace whiteout::mutation {

enum class FileKind {
  kLidarBin,      // lidar/<t>.bin
  kRadarPng,      // radar/<t>.png, Boreas layout (one row per azimuth, 11 metadata bytes)
  kRadiatePng,    // RADIATE layout (576 range rows x 400 azimuth columns)
  kPoseCsv,       // applanix/lidar_poses.csv
  kCalib,         // calib/T_applanix_lidar.txt
  kYamlConfig,    // odometry configuration
  kOdometryFile,  // devkit odometry prediction
  kLocalization,  // devkit localization estimates with inverse covariances
  kGraphTxt,      // <map>/graph.txt
  kSubmap,        // <map>/submaps/<id>.bin
};

const char* KindName(FileKind kind);
std::vector<FileKind> AllKinds();
bool IsText(FileKind kind);

struct CorpusFile {
  FileKind kind;
  std::filesystem::path path;  // the file to mutate
  std::filesystem::path root;  // what the reader opens (the map folder for map files)
};

// The sensors the corpus' scans are read as, as a sequence folder declares them: the
// Boreas Alpha-Prime, and the Boreas Navtech of the corpus' date cut to 120 range bins
// (a sensors.yaml declaring them, as the simulator writes for its scans).
sensors::LidarModel CorpusLidarModel();
sensors::RadarModel CorpusRadarModel();

// Writes one valid file of each kind under `dir`.
Result<std::vector<CorpusFile>> WriteCorpus(const std::filesystem::path& dir);

}  // namespace whiteout::mutation
