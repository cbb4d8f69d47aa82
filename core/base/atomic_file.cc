#include "core/base/atomic_file.h"

#include <unistd.h>

#include <fstream>
#include <system_error>

namespace whiteout {

Status WriteFileAtomically(const std::filesystem::path& path, std::string_view contents) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) return Error{path.string() + ": cannot create its folder: " + ec.message()};
  const std::filesystem::path tmp =
      path.string() + ".tmp." + std::to_string(static_cast<long>(getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Error{tmp.string() + ": cannot open for writing"};
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      std::filesystem::remove(tmp, ec);
      return Error{tmp.string() + ": write failed (disk full?)"};
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return Error{path.string() + ": cannot move the finished file into place: " + ec.message()};
  }
  return Ok{};
}

}  // namespace whiteout
