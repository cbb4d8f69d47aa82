#include "eval/report/results_folder.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "sensors/boreas/pose_csv.h"

namespace whiteout::eval::report {

namespace fs = std::filesystem;

std::vector<std::string> SubfolderNames(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory(ec)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<fs::path> FilesEndingWith(const fs::path& dir, const std::string& suffix) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file(ec) && name.size() >= suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

Result<std::string> ReadTextFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path.string() + ": cannot open the file"};
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result<std::string> FindSequenceWithStamp(const fs::path& gt_root, const std::string& sensor,
                                          int64_t t_us, const std::string& exclude) {
  const std::vector<std::string> names = SubfolderNames(gt_root);
  if (names.empty()) return Error{gt_root.string() + ": no sequence folders"};
  for (const auto& name : names) {
    if (name == exclude) continue;
    auto poses = boreas::ReadPoseCsv(gt_root / name / "applanix" / (sensor + "_poses.csv"));
    if (!poses.ok()) continue;
    const bool found = std::any_of(poses->begin(), poses->end(),
                                   [&](const boreas::PoseRecord& p) { return p.t_us == t_us; });
    if (found) return name;
  }
  return Error{gt_root.string() + ": no sequence has a " + sensor + " pose stamped " +
               std::to_string(t_us)};
}

}  // namespace whiteout::eval::report
