// `whiteout register` end to end, from two cloud files to T_target_source: the project's
// reader (sensors/formats:cloud_file), voxel downsampling and PCA normals
// (sensors/lidar:cloud_features) and scan registration (core/estimation:scan_registration).
// The register benchmark times this same function.
#pragma once

#include <filesystem>

#include "core/base/result.h"
#include "core/estimation/scan_registration.h"
#include "core/geometry/se3.h"

namespace whiteout::apps {

struct RegisterOptions {
  std::filesystem::path source, target;
  geometry::SE3 T_ts_init;
  estimation::RegistrationCost cost = estimation::RegistrationCost::kPlaneToPlane;
  double voxel_m = 0.3;     // downsampling voxel of both clouds
  double max_dist_m = 1.0;  // pairing distance of the first (coarsest) level
  int max_iterations = 30;  // per level
  int num_threads = 1;
  // Tuning knobs the command does not expose (benchmarks and tests set them).
  double neighbour_radius_voxels = 3.0;              // PCA radius in voxels
  estimation::RobustLoss loss = estimation::RobustLoss::Cauchy(0.1);
  std::vector<double> schedule_m;                    // empty: PairingSchedule()
  // Levels before the last pair every tenth source point (a few hundred, plenty for the six
  // unknowns): the last level, from a start within its pairing distance, ends where it did
  // with all (register_bench: every error the same to the digit shown with 3 and with 10,
  // 8.6 -> 7.7 ms a real pair).
  int coarse_source_stride = 10;
};

// The levels' pairing distances for a first distance and a voxel.
std::vector<double> PairingSchedule(double max_dist_m, double voxel_m);

struct RegisterOutput {
  estimation::ScanRegistrationResult registration;  // T_ts in the files' frames
  size_t source_points = 0, target_points = 0;      // read
  size_t source_features = 0, target_features = 0;  // after downsampling and PCA
  double read_ms = 0.0, features_ms = 0.0, register_ms = 0.0;
};

Result<RegisterOutput> RegisterCloudFiles(const RegisterOptions& options);

}  // namespace whiteout::apps
