// Hidden work folders `.<name>.<kind>.<pid>` (a sequence being written, a map being
// staged) outlive a process killed mid-write. The next writer in the same parent folder
// removes those whose process is gone, so they never pile up (54-221 MB each for a sim).
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

namespace whiteout {

// True when a process with this id exists (also one of another user).
bool ProcessIsAlive(long pid);

// Removes every entry of `parent` named `.<anything>.<kind>.<pid>` whose pid is not a live
// process (and is not this process); returns the paths it removed. Unreadable folders and
// entries that cannot be removed are left alone. A pid is only meaningful on this machine:
// do not share one output folder between machines or pid namespaces.
std::vector<std::filesystem::path> RemoveStaleWorkFolders(const std::filesystem::path& parent,
                                                          std::string_view kind);

}  // namespace whiteout
