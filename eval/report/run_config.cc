#include "eval/report/run_config.h"

#include <algorithm>

#include "eval/report/internal/json_writer.h"

namespace whiteout::eval::report {

namespace fs = std::filesystem;

std::string RunConfigJson(const ResultsFolder& folder) {
  // Sequences (sim/) hold scans, not configuration: skip them so the walk stays short.
  constexpr size_t kMaxBytes = 64 * 1024;
  std::vector<fs::path> found;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(folder.root, ec), end; !ec && it != end;
       it.increment(ec)) {
    if (it->is_directory(ec) &&
        (it->path() == folder.gt_root || it->path().filename() == "submaps")) {
      it.disable_recursion_pending();
      continue;
    }
    const std::string name = it->path().filename().string();
    if (name.size() > 12 && name.ends_with(".config.yaml")) found.push_back(it->path());
  }
  std::sort(found.begin(), found.end());
  JsonWriter w;
  w.BeginObject();
  if (found.empty())
    w.Key("missing").String(folder.root.string() + ": no *.config.yaml beside the results");
  w.Key("files").BeginArray();
  for (const auto& path : found) {
    w.BeginObject().Key("path").String(fs::relative(path, folder.root, ec).string());
    auto text = ReadTextFile(path);
    if (!text.ok())
      w.Key("missing").String(text.error().message);
    else if (text->size() > kMaxBytes)
      w.Key("text").String(text->substr(0, kMaxBytes) + "\n... (cut at 64 KiB)");
    else
      w.Key("text").String(*text);
    w.EndObject();
  }
  w.EndArray().EndObject();
  return w.str();
}

}  // namespace whiteout::eval::report
