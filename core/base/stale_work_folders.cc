#include "core/base/stale_work_folders.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <string>
#include <system_error>

namespace whiteout {

bool ProcessIsAlive(long pid) {
  if (pid <= 0) return false;
  if (::kill(static_cast<pid_t>(pid), 0) == 0) return true;
  return errno == EPERM;  // exists, but belongs to someone else
}

std::vector<std::filesystem::path> RemoveStaleWorkFolders(const std::filesystem::path& parent,
                                                          std::string_view kind) {
  namespace fs = std::filesystem;
  std::vector<fs::path> removed;
  const std::string marker = "." + std::string(kind) + ".";
  const long self = static_cast<long>(::getpid());
  std::error_code ec;
  fs::directory_iterator it(parent.empty() ? fs::path(".") : parent, ec);
  if (ec) return removed;
  for (const fs::directory_entry& entry : it) {
    const std::string name = entry.path().filename().string();
    if (name.size() < 2 || name[0] != '.') continue;
    const size_t at = name.rfind(marker);
    if (at == std::string::npos || at == 0) continue;
    const std::string_view digits = std::string_view(name).substr(at + marker.size());
    long pid = 0;
    const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
    if (digits.empty() || r.ec != std::errc() || r.ptr != digits.data() + digits.size()) continue;
    if (pid == self || ProcessIsAlive(pid)) continue;
    std::error_code rm;
    fs::remove_all(entry.path(), rm);
    if (!rm) removed.push_back(entry.path());
  }
  return removed;
}

}  // namespace whiteout
