#include "core/base/atomic_file.h"

#include <doctest/doctest.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace whiteout {
namespace {

std::filesystem::path TempDir() {
  const char* t = std::getenv("TEST_TMPDIR");
  return t ? std::filesystem::path(t) : std::filesystem::temp_directory_path();
}

TEST_CASE("atomic write creates folders, replaces the old file and leaves no temporary") {
  const auto dir = TempDir() / "atomic" / "nested";
  const auto path = dir / "result.txt";
  REQUIRE(WriteFileAtomically(path, "first").ok());
  REQUIRE(WriteFileAtomically(path, "second\n").ok());
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  CHECK(ss.str() == "second\n");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  CHECK(files == 1);
}

TEST_CASE("atomic write into an unwritable place names the path") {
  const auto blocker = TempDir() / "not_a_dir";
  REQUIRE(WriteFileAtomically(blocker, "x").ok());
  const Status s = WriteFileAtomically(blocker / "inside.txt", "y");
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().message.find("not_a_dir") != std::string::npos);
}

TEST_CASE("a failed write names the path and the system's reason") {
  const auto dir = TempDir() / "atomic_errno";
  std::filesystem::create_directories(dir / ("result.txt.tmp." + std::to_string(getpid())));
  // The temporary's name is taken by a folder: open fails with EISDIR.
  const Status s = WriteFileAtomically(dir / "result.txt", "x");
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().message.find("Is a directory") != std::string::npos);
  const Status d = WriteFileDurably(dir / "missing" / "f.txt", "x");
  REQUIRE_FALSE(d.ok());
  CHECK(d.error().message.find("No such file or directory") != std::string::npos);
  CHECK(SyncFolder(dir).ok());
  CHECK_FALSE(SyncFolder(dir / "missing").ok());
}

}  // namespace
}  // namespace whiteout
