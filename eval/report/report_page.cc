#include "eval/report/report_page.h"

#include <string_view>

#include "core/base/atomic_file.h"
#include "eval/report/internal/json_writer.h"
#include "eval/report/localization_section.h"
#include "eval/report/map_section.h"
#include "eval/report/odometry_section.h"
#include "eval/report/paper_figures.h"
#include "eval/report/run_config.h"

namespace whiteout::eval::report {

// Generated from report.js, report.css and Chart.js by //eval/report/internal:embed_file.
extern const std::string_view kReportJs;
extern const std::string_view kReportCss;
extern const std::string_view kChartJs;

std::string ReportDataJson(const ResultsFolder& folder) {
  JsonWriter w;
  w.BeginObject();
  w.Key("title").String("whiteout results: " + folder.root.filename().string());
  w.Key("folder").String(folder.root.string());
  w.Key("gt_root").String(folder.gt_root.string());
  std::error_code ec;
  if (!std::filesystem::is_directory(folder.root, ec))
    w.Key("folder_missing").String(folder.root.string() + ": no such folder");
  w.Key("odometry").Raw(OdometrySectionJson(folder));
  w.Key("localization").Raw(LocalizationSectionJson(folder));
  w.Key("maps").Raw(MapSectionJson(folder));
  w.Key("scan_on_submap").Raw(ScanOnSubmapJson(folder));
  w.Key("paper").Raw(PaperFiguresJson());
  w.Key("config").Raw(RunConfigJson(folder));
  w.EndObject();
  return w.str();
}

std::string ReportHtml(const std::string& data_json) {
  std::string html;
  html.reserve(data_json.size() + kChartJs.size() + kReportJs.size() + 4096);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<title>whiteout report</title>\n<style>\n";
  html += kReportCss;
  // Errors are caught from the first script on, so that the status element (and the
  // browser test that reads it) sees every one.
  html += "</style>\n<script>window.WHITEOUT_ERRORS=[];window.addEventListener('error',"
          "function(e){window.WHITEOUT_ERRORS.push(String(e.message||e));});</script>\n";
  html += "<script>\n";
  html += kChartJs;
  html += "\n</script>\n</head>\n<body>\n<main id=\"report\"></main>\n";
  html += "<script type=\"application/json\" id=\"report-data\">";
  html += data_json;
  html += "</script>\n<script>\n";
  html += kReportJs;
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

Status WriteReport(const ResultsFolder& folder, const std::filesystem::path& out) {
  return WriteFileAtomically(out, ReportHtml(ReportDataJson(folder)));
}

}  // namespace whiteout::eval::report
