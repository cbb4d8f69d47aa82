// Repeat over a whole sequence: a thin loop that reads each frame, preprocesses it and
// pushes it into core/pipeline's Repeat (odometry plus localization against the closest
// map vertex: lidar-to-lidar, radar-to-radar, radar-to-lidar). The results are Boreas
// localization estimates T_s1_s2 (s1: map sensor at the vertex's stamp, s2: live sensor).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "apps/runner/lost_stretches.h"
#include "apps/runner/odometry_config.h"
#include "apps/runner/odometry_runner.h"
#include "apps/runner/repeat_config.h"
#include "core/base/result.h"
#include "core/map/pose_graph.h"
#include "core/pipeline/localizer.h"
#include "core/pipeline/repeat.h"
#include "eval/localization_file.h"
#include "sensors/sequence/sequence.h"

namespace whiteout::runner {

struct RepeatResult {
  std::vector<eval::LocalizationEstimate> estimates;  // one per localized live frame
  std::vector<pipeline::Localization> localizations;  // one per live frame, with its status
  size_t num_frames = 0, num_localized = 0;
  OdometryRun odometry;
  double seconds_localization = 0.0;
  LostStretchSummary lost;  // time to the first localization and the stretches lost after
  // With RepeatRunConfig::add_run: the map with this drive's run, or why it was not grown.
  std::optional<map::PoseGraph> grown_map;
  std::string not_grown_reason;
  size_t run_vertices = 0, spatial_edges = 0;
};

// `map` must carry its sensor (teach sets it). The drive is assumed to start at the map's
// first vertex (within the initial prior).
Result<RepeatResult> RunRepeat(const sensors::Sequence& seq, const map::PoseGraph& map,
                               const RepeatRunConfig& config,
                               const ProgressCallback& progress = {});

}  // namespace whiteout::runner
