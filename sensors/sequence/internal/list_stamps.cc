#include "sensors/sequence/internal/list_stamps.h"

#include <algorithm>
#include <system_error>

#include "sensors/boreas/internal/file_io.h"

namespace whiteout::sensors::internal {

namespace fs = std::filesystem;

Result<std::vector<int64_t>> ListStamps(const fs::path& dir, const std::string& ext) {
  std::vector<int64_t> stamps;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return stamps;
  if (!fs::is_directory(dir, ec)) return Error{dir.string() + ": is not a folder"};
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    const std::string name = p.filename().string();
    if (name.empty() || name[0] == '.' || p.extension() != ext) continue;
    auto stamp = boreas::internal::StampFromFileName(p, ext);
    if (!stamp.ok()) return stamp.error();
    stamps.push_back(*stamp);
  }
  if (ec) return Error{dir.string() + ": cannot list folder: " + ec.message()};
  std::sort(stamps.begin(), stamps.end());
  const auto dup = std::adjacent_find(stamps.begin(), stamps.end());
  if (dup != stamps.end()) {
    return Error{dir.string() + ": two files have the timestamp " + std::to_string(*dup)};
  }
  return stamps;
}

}  // namespace whiteout::sensors::internal
