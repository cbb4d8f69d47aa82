#include "eval/report/run_log.h"

#include <regex>

#include "eval/report/results_folder.h"

namespace whiteout::eval::report {

namespace {

Result<std::smatch> Find(const std::string& text, const std::regex& re,
                         const std::filesystem::path& log, const char* what) {
  std::smatch m;
  if (!std::regex_search(text, m, re))
    return Error{log.string() + ": no '" + what + "' line (not a log of that command)"};
  return m;
}

}  // namespace

Result<double> OdometryMsPerFrame(const std::filesystem::path& log) {
  auto text = ReadTextFile(log);
  if (!text.ok()) return text.error();
  static const std::regex re(
      R"(preprocessing ([0-9.]+) ms, CT-ICP ([0-9.]+) ms, map ([0-9.]+) ms a frame)");
  auto m = Find(*text, re, log, "preprocessing .. ms, CT-ICP .. ms, map .. ms a frame");
  if (!m.ok()) return m.error();
  return std::stod((*m)[1]) + std::stod((*m)[2]) + std::stod((*m)[3]);
}

Result<double> LocalizationMsPerFrame(const std::filesystem::path& log) {
  auto text = ReadTextFile(log);
  if (!text.ok()) return text.error();
  static const std::regex re(R"(frames localized \(([0-9.]+) ms a frame\))");
  auto m = Find(*text, re, log, "N of M frames localized (X ms a frame)");
  if (!m.ok()) return m.error();
  return std::stod((*m)[1]);
}

}  // namespace whiteout::eval::report
