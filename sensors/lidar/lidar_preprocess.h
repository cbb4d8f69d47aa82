// Lidar preprocessing (the paper's): range crop, voxel downsampling keeping the point
// nearest each voxel centre, PCA over each kept point's neighbourhood in the raw cropped
// scan, planarity score filter, at most N best points. Each point keeps its own time.
#pragma once

#include <memory>

#include "core/base/result.h"
#include "core/cloud/point_cloud.h"
#include "sensors/boreas/lidar_scan.h"
#include "sensors/lidar/lidar_preprocess_config.h"

namespace whiteout::lidar {

// Checks a configuration; the message names the bad field.
Status ValidateConfig(const LidarPreprocessConfig& config);

// Holds the scratch buffers (hash tables, sorted points) so repeated calls do not
// allocate once warmed up. Not thread-safe; it parallelizes internally with TBB.
class LidarPreprocessor {
 public:
  explicit LidarPreprocessor(LidarPreprocessConfig config = {});
  ~LidarPreprocessor();
  LidarPreprocessor(LidarPreprocessor&&) noexcept;
  LidarPreprocessor& operator=(LidarPreprocessor&&) noexcept;

  // Output points are in the lidar frame, in input order; normal is the unit eigenvector
  // of lmin oriented towards the sensor; score = 1 - lmin / lmax; intensity and dt_s
  // (= the point's t) are the raw point's. Errors: empty scan, non-finite points. A scan
  // with nothing inside the crop range gives an empty cloud.
  Result<cloud::PointCloud> Process(const boreas::LidarScan& scan);

  const LidarPreprocessConfig& config() const { return config_; }

 private:
  struct Scratch;
  LidarPreprocessConfig config_;
  std::unique_ptr<Scratch> scratch_;
};

// One-shot convenience over LidarPreprocessor.
Result<cloud::PointCloud> PreprocessLidar(const boreas::LidarScan& scan,
                                          const LidarPreprocessConfig& config = {});

}  // namespace whiteout::lidar
