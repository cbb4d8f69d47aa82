// The report's map part: each taught map's vertices and its teach route from above (in
// the first vertex's frame), the map's storage per km, and one submap with a live scan
// registered onto it by a localization estimate (the paper's Fig. 7; radar over lidar
// when there is a radar-to-lidar result).
#pragma once

#include <string>

#include "eval/report/results_folder.h"

namespace whiteout::eval::report {

// JSON: {"maps":[{sensor, num_vertices, path_length_m, mb_per_km, vertices:[x,y,...],
// route:[x,y,...], route_missing?} or {sensor, missing}]}.
std::string MapSectionJson(const ResultsFolder& folder);

// JSON: {pipeline, sequence, t_test_us, vertex, submap:[x,y,...], scan:[x,y,...],
// submap_points, scan_points} or {missing}.
std::string ScanOnSubmapJson(const ResultsFolder& folder);

}  // namespace whiteout::eval::report
