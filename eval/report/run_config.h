// The run's configuration: every *.config.yaml the commands wrote into the results folder
// (beside odometry predictions and maps), shown verbatim in the report.
#pragma once

#include <string>

#include "eval/report/results_folder.h"

namespace whiteout::eval::report {

// JSON: {"files":[{path (relative to the folder), text} or {path, missing}]} or {missing}.
std::string RunConfigJson(const ResultsFolder& folder);

}  // namespace whiteout::eval::report
