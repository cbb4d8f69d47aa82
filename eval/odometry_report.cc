#include "eval/odometry_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>

namespace whiteout::eval {

std::string FormatOdometryReport(const OdometryBenchmarkResult& r, ReportFormat format) {
  const char* dim = r.dim == OdometryDim::kSE2 ? "SE(2)" : "SE(3)";
  std::string s;
  auto out = std::back_inserter(s);
  switch (format) {
    case ReportFormat::kCsv:
      fmt::format_to(out, "sequence,dim,frames,interpolated,path_m,segments,t_err_percent,"
                          "r_err_deg_per_100m\n");
      for (const auto& q : r.sequences) {
        fmt::format_to(out, "{},{},{},{},{:.3f},{},{:.6f},{:.6f}\n", q.sequence, dim,
                       q.num_frames, q.num_interpolated, q.path_length_m, q.error.num_segments,
                       q.error.t_err_percent, q.error.r_err_deg_per_100m());
      }
      fmt::format_to(out, "mean,{},,,,,{:.6f},{:.6f}\n", dim, r.t_err_percent,
                     r.r_err_deg_per_100m());
      break;
    case ReportFormat::kMarkdown:
      fmt::format_to(out, "| sequence ({}) | frames | path (km) | t_err (%) | r_err (deg/100 m) |\n"
                          "|---|---:|---:|---:|---:|\n", dim);
      for (const auto& q : r.sequences) {
        fmt::format_to(out, "| {} | {} | {:.2f} | {:.2f} | {:.2f} |\n", q.sequence, q.num_frames,
                       q.path_length_m / 1000.0, q.error.t_err_percent,
                       q.error.r_err_deg_per_100m());
      }
      fmt::format_to(out, "| **mean** | | | **{:.2f}** | **{:.2f}** |\n", r.t_err_percent,
                     r.r_err_deg_per_100m());
      break;
    case ReportFormat::kText: {
      size_t w = 8;
      for (const auto& q : r.sequences) w = std::max(w, q.sequence.size());
      fmt::format_to(out, "{:<{}}  {:>7}  {:>9}  {:>8}  {:>10}  {:>17}\n", "sequence", w,
                     "frames", "path (km)", "segments", "t_err (%)", "r_err (deg/100 m)");
      for (const auto& q : r.sequences) {
        fmt::format_to(out, "{:<{}}  {:>7}  {:>9.2f}  {:>8}  {:>10.4f}  {:>17.4f}\n", q.sequence, w,
                       q.num_frames, q.path_length_m / 1000.0, q.error.num_segments,
                       q.error.t_err_percent, q.error.r_err_deg_per_100m());
      }
      fmt::format_to(out, "{:<{}}  {:>7}  {:>9}  {:>8}  {:>10.4f}  {:>17.4f}   [{}]\n", "mean", w,
                     "", "", "", r.t_err_percent, r.r_err_deg_per_100m(), dim);
      break;
    }
  }
  return s;
}

}  // namespace whiteout::eval
