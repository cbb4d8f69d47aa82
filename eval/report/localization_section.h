// The report's localization part, per pipeline (<live>-to-<map>) and repeat sequence:
// lateral / longitudinal / heading error of every localized frame against time (the
// paper's Fig. 6 and, as histograms, Fig. 5), the share of live frames localized, the
// stretches of consecutive frames without a localization ("lost"), the devkit's RMSE and
// consistency (when the file carries 6x6 information matrices), and the frame rate.
#pragma once

#include <string>

#include "eval/report/results_folder.h"

namespace whiteout::eval::report {

// JSON: {"pipelines":[{name, live, map, ref_sequence, rmse:[lat,long,heading],
// consistency?, ms_per_frame | fps_missing, sequences:[{name, t_s:[], lateral_m:[],
// longitudinal_m:[], heading_deg:[], num_estimates, num_frames, localized_percent,
// lost:[[t0,t1],...]}]} or {name, missing}]}.
std::string LocalizationSectionJson(const ResultsFolder& folder);

}  // namespace whiteout::eval::report
