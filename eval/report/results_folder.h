// Where a results folder keeps what the report reads. The layout is the one
// `whiteout demo` writes (apps/demo.sh):
//   pred/<sensor>/<sequence>.txt   odometry predictions (+ .config.yaml, .log beside)
//   loc/<live>-to-<map>/<sequence>.txt   localization estimates (+ .log beside)
//   maps/<sensor>/                 taught maps (graph.txt, submaps/; + <sensor>.config.yaml)
//   sim/<sequence>/                the sequences, with their ground truth (or --gt)
// Each part may be missing; the report then says so instead of failing as a whole.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/base/result.h"

namespace whiteout::eval::report {

struct ResultsFolder {
  std::filesystem::path root;
  std::filesystem::path gt_root;  // root/sim unless given

  std::filesystem::path OdometryDir(const std::string& sensor) const {
    return root / "pred" / sensor;
  }
  std::filesystem::path LocalizationDir(const std::string& pipeline) const {
    return root / "loc" / pipeline;
  }
  std::filesystem::path MapDir(const std::string& sensor) const { return root / "maps" / sensor; }
};

// The names of the subfolders of `dir` (sorted), empty when it does not exist.
std::vector<std::string> SubfolderNames(const std::filesystem::path& dir);
// Regular files in `dir` whose name ends with `suffix` (sorted).
std::vector<std::filesystem::path> FilesEndingWith(const std::filesystem::path& dir,
                                                   const std::string& suffix);
// The file's text, or an error naming it.
Result<std::string> ReadTextFile(const std::filesystem::path& path);

// The sequence under gt_root (other than `exclude`) whose applanix/<sensor>_poses.csv has
// a row stamped t_us: the teach sequence of a map or a localization file.
Result<std::string> FindSequenceWithStamp(const std::filesystem::path& gt_root,
                                          const std::string& sensor, int64_t t_us,
                                          const std::string& exclude = "");

}  // namespace whiteout::eval::report
