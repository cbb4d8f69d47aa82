// The report's odometry part, per sensor: the predicted trajectory against ground truth
// from above, drift against segment length (the devkit's 100..800 m segments), the
// benchmark means and the measured frame rate.
#pragma once

#include <string>

#include "eval/report/results_folder.h"

namespace whiteout::eval::report {

// JSON: {"sensors":[{sensor, dim, t_err_percent, r_err_deg_per_100m, by_length:[...],
// sequences:[{name, gt:[x,y,...], pred:[x,y,...]}], ms_per_frame | fps_missing} or
// {sensor, missing}]}. A sensor whose files are missing or corrupt carries the reason.
std::string OdometrySectionJson(const ResultsFolder& folder);

}  // namespace whiteout::eval::report
