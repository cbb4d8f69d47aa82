// Teach over a whole sequence: a thin loop that reads each frame, preprocesses it and
// pushes it into core/pipeline's Teach, which grows the topometric map.
#pragma once

#include "apps/runner/odometry_config.h"
#include "apps/runner/odometry_runner.h"
#include "core/base/result.h"
#include "core/map/pose_graph.h"
#include "core/pipeline/teach.h"
#include "sensors/sequence/sequence.h"

namespace whiteout::runner {

struct TeachRunConfig {
  OdometryRunConfig odometry;
  pipeline::TeachConfig teach;

  static TeachRunConfig Lidar();
  static TeachRunConfig Radar();
};

struct TeachResult {
  map::PoseGraph graph;  // run map::kTeachRun, sensor and mounting set
  OdometryRun odometry;
};

Result<TeachResult> RunTeach(const sensors::Sequence& seq, const TeachRunConfig& config,
                             const ProgressCallback& progress = {});

}  // namespace whiteout::runner
