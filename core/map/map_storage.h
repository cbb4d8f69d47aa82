// Map storage per kilometre of taught path, the figure the paper reports (lidar 86.4 MB/km,
// radar 5.6 MB/km), measured from a saved map directory.
#pragma once

#include <cstdint>
#include <filesystem>

#include "core/base/result.h"
#include "core/map/pose_graph.h"

namespace whiteout::map {

struct MapStorage {
  uint64_t graph_bytes = 0;    // graph.txt
  uint64_t submap_bytes = 0;   // every submaps/<id>.bin
  uint64_t total_bytes = 0;    // every regular file under the directory
  double teach_path_length_m = 0.0;  // sum of |t| over the teach run's temporal edges
  double bytes_per_km = 0.0;         // total_bytes per km of teach path

  double MegabytesPerKm() const { return bytes_per_km * 1e-6; }  // MB = 10^6 bytes
};

// Teach path length of a graph: the sum of the temporal edges' translations in run 0.
double TeachPathLengthM(const PoseGraph& graph);

// Loads (and so validates) the map, then sums the sizes of its files. Fails on a map whose
// teach path has zero length.
Result<MapStorage> MeasureMapStorage(const std::filesystem::path& map_dir);

}  // namespace whiteout::map
