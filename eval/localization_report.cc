#include "eval/localization_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>

namespace whiteout::eval {
namespace {

std::string Consistency(const std::optional<double>& c, const char* missing) {
  return c ? fmt::format("{:.3f}", *c) : std::string(missing);
}

}  // namespace

std::string FormatLocalizationReport(const LocalizationBenchmarkResult& r, ReportFormat format) {
  std::string s;
  auto out = std::back_inserter(s);
  switch (format) {
    case ReportFormat::kCsv:
      fmt::format_to(out, "sequence,estimates,lateral_m,longitudinal_m,vertical_m,roll_deg,"
                          "pitch_deg,heading_deg,consistency\n");
      for (const auto& q : r.sequences) {
        fmt::format_to(out, "{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{}\n", q.sequence,
                       q.num_estimates, q.rmse[0], q.rmse[1], q.rmse[2], q.rmse[3], q.rmse[4],
                       q.rmse[5], Consistency(q.consistency, ""));
      }
      fmt::format_to(out, "mean,,{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{}\n", r.rmse[0],
                     r.rmse[1], r.rmse[2], r.rmse[3], r.rmse[4], r.rmse[5],
                     Consistency(r.consistency, ""));
      break;
    case ReportFormat::kMarkdown:
      fmt::format_to(out, "| sequence | lateral (m) | longitudinal (m) | heading (deg) | "
                          "consistency |\n|---|---:|---:|---:|---:|\n");
      for (const auto& q : r.sequences) {
        fmt::format_to(out, "| {} | {:.3f} | {:.3f} | {:.3f} | {} |\n", q.sequence, q.rmse[0],
                       q.rmse[1], q.rmse[5], Consistency(q.consistency, "-"));
      }
      fmt::format_to(out, "| **mean** | **{:.3f}** | **{:.3f}** | **{:.3f}** | {} |\n", r.rmse[0],
                     r.rmse[1], r.rmse[5], Consistency(r.consistency, "-"));
      break;
    case ReportFormat::kText: {
      size_t w = 8;
      for (const auto& q : r.sequences) w = std::max(w, q.sequence.size());
      fmt::format_to(out, "{:<{}}  {:>9}  {:>11}  {:>16}  {:>12}  {:>10}  {:>11}  {:>13}  {:>11}\n",
                     "sequence", w, "estimates", "lateral (m)", "longitudinal (m)",
                     "vertical (m)", "roll (deg)", "pitch (deg)", "heading (deg)",
                     "consistency");
      const auto row = [&](const std::string& name, const std::string& n,
                           const LocalizationComponents& e, const std::optional<double>& c) {
        fmt::format_to(out,
                       "{:<{}}  {:>9}  {:>11.4f}  {:>16.4f}  {:>12.4f}  {:>10.4f}  {:>11.4f}  "
                       "{:>13.4f}  {:>11}\n",
                       name, w, n, e[0], e[1], e[2], e[3], e[4], e[5], Consistency(c, "-"));
      };
      for (const auto& q : r.sequences)
        row(q.sequence, std::to_string(q.num_estimates), q.rmse, q.consistency);
      row("mean", "", r.rmse, r.consistency);
      break;
    }
  }
  return s;
}

std::string FormatEstimateErrors(const LocalizationBenchmarkResult& r) {
  std::string s = "sequence,t_test_us,t_ref_us,lateral_m,longitudinal_m,vertical_m,roll_deg,"
                  "pitch_deg,heading_deg\n";
  auto out = std::back_inserter(s);
  for (const auto& q : r.sequences) {
    for (const auto& e : q.errors) {
      fmt::format_to(out, "{},{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n", q.sequence,
                     e.t_test_us, e.t_ref_us, e.error[0], e.error[1], e.error[2], e.error[3],
                     e.error[4], e.error[5]);
    }
  }
  return s;
}

}  // namespace whiteout::eval
