// Results and maps are never left half-written, nor lost by a power cut after "wrote":
// write a temporary file, fsync it, rename it into place, fsync the folder.
#pragma once

#include <filesystem>
#include <string_view>

#include "core/base/result.h"

namespace whiteout {

// The temporary is `<path>.tmp.<pid>`; a failure removes it and names the path and errno.
Status WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

// Writes `contents` to `path` in place and fsyncs it: for files inside a staging folder
// that is itself renamed into place once complete.
Status WriteFileDurably(const std::filesystem::path& path, std::string_view contents);

// fsync of a folder, so the names created or renamed in it survive a power cut.
Status SyncFolder(const std::filesystem::path& dir);

}  // namespace whiteout
