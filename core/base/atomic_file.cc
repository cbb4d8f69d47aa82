#include "core/base/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

namespace whiteout {

namespace {

std::string Errno(int e) { return std::strerror(e); }

}  // namespace

Status WriteFileDurably(const std::filesystem::path& path, std::string_view contents) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Error{path.string() + ": cannot open for writing: " + Errno(errno)};
  size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = n < 0 ? errno : EIO;
      ::close(fd);
      return Error{path.string() + ": write failed: " + Errno(e)};
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    return Error{path.string() + ": cannot flush to disk: " + Errno(e)};
  }
  if (::close(fd) != 0) return Error{path.string() + ": close failed: " + Errno(errno)};
  return Ok{};
}

Status SyncFolder(const std::filesystem::path& dir) {
  const std::filesystem::path d = dir.empty() ? std::filesystem::path(".") : dir;
  const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return Error{d.string() + ": cannot open the folder to flush it: " + Errno(errno)};
  // Some file systems cannot fsync a folder (EINVAL); their renames are as durable as they get.
  const int rc = ::fsync(fd);
  const int e = errno;
  ::close(fd);
  if (rc != 0 && e != EINVAL && e != EROFS)
    return Error{d.string() + ": cannot flush the folder to disk: " + Errno(e)};
  return Ok{};
}

Status WriteFileAtomically(const std::filesystem::path& path, std::string_view contents) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) return Error{path.string() + ": cannot create its folder: " + ec.message()};
  const std::filesystem::path tmp =
      path.string() + ".tmp." + std::to_string(static_cast<long>(getpid()));
  if (Status s = WriteFileDurably(tmp, contents); !s.ok()) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    return s;
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    return Error{path.string() + ": cannot move the finished file into place: " + ec.message()};
  }
  return SyncFolder(path.parent_path());
}

}  // namespace whiteout
