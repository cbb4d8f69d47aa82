#include "sensors/boreas/internal/file_io.h"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>

namespace whiteout::boreas::internal {

namespace fs = std::filesystem;

Result<std::string> ReadFileBytes(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{path.string() + ": file does not exist"};
  if (fs::is_directory(path, ec)) return Error{path.string() + ": is a directory, not a file"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path.string() + ": cannot open for reading: " + std::strerror(errno)};
  std::string bytes;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return Error{path.string() + ": cannot determine file size"};
  in.seekg(0, std::ios::beg);
  bytes.resize(static_cast<size_t>(size));
  if (size > 0 && !in.read(bytes.data(), size)) {
    return Error{path.string() + ": read failed after " + std::to_string(in.gcount()) +
                 " of " + std::to_string(size) + " bytes"};
  }
  return bytes;
}

Result<int64_t> StampFromFileName(const fs::path& path, std::string_view extension) {
  const std::string name = path.filename().string();
  if (name.size() <= extension.size() ||
      name.compare(name.size() - extension.size(), extension.size(), extension) != 0) {
    return Error{path.string() + ": bad file name, expected <timestamp_us>" +
                 std::string(extension)};
  }
  const std::string_view digits(name.data(), name.size() - extension.size());
  const bool all_digits =
      digits.find_first_not_of("0123456789") == std::string_view::npos;
  int64_t stamp = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), stamp);
  if (!all_digits || digits.size() > 19 || ec != std::errc() ||
      end != digits.data() + digits.size()) {
    return Error{path.string() + ": bad file name, '" + std::string(digits) +
                 "' is not a timestamp in microseconds (expected <timestamp_us>" +
                 std::string(extension) + ")"};
  }
  return stamp;
}

std::string FileNameForStamp(int64_t stamp_us, std::string_view extension) {
  return std::to_string(stamp_us) + std::string(extension);
}

}  // namespace whiteout::boreas::internal
