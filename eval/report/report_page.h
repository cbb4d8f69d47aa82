// `whiteout report`: one self-contained HTML page from a results folder. The page holds
// its data (one JSON block), Chart.js (Debian's libjs-chart.js) and its own script and
// styles inline, so it opens offline from disk. A part whose inputs are missing or corrupt
// is shown as missing with the reason; the rest of the page still renders.
#pragma once

#include <filesystem>
#include <string>

#include "core/base/result.h"
#include "eval/report/results_folder.h"

namespace whiteout::eval::report {

// The JSON data block: {title, folder, odometry, localization, maps, scan_on_submap,
// paper, config}; every part always present, possibly as {missing: reason}.
std::string ReportDataJson(const ResultsFolder& folder);

// The whole page around a data block.
std::string ReportHtml(const std::string& data_json);

// ReportHtml(ReportDataJson(folder)) written atomically to out.
Status WriteReport(const ResultsFolder& folder, const std::filesystem::path& out);

}  // namespace whiteout::eval::report
