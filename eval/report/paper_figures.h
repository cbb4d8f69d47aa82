// The paper's own figures, to print beside whiteout's (Burnett, Wu et al., RA-L 2022;
// ../shared/paper/burnett2022-radar-vs-lidar.tex Tables I and II, ../shared/docs/BOREAS.md):
// Table I, mean RMSE over the six repeat sequences against the 2020-11-26 map; Table II,
// frame rates on an i7-9750H laptop without GPU and map storage per km.
#pragma once

#include <string>

namespace whiteout::eval::report {

// JSON: {"table1":{pipeline:[lateral_m, longitudinal_m, heading_deg]},
//        "table2":{pipeline:[odom_fps|null, loc_fps, mb_per_km]},
//        "odometry":{sensor:[t_err_percent, r_err_deg_per_100m]}}.
std::string PaperFiguresJson();

}  // namespace whiteout::eval::report
