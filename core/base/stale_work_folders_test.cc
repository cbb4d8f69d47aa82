#include "core/base/stale_work_folders.h"

#include <doctest/doctest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "tests/support/dead_process.h"

namespace whiteout {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const char* name) {
  const char* t = std::getenv("TEST_TMPDIR");
  const fs::path d = fs::path(t ? t : "/tmp") / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST_CASE("work folders of dead processes are removed; live ones and look-alikes stay") {
  const fs::path dir = FreshDir("stale");
  const long dead = testing::DeadProcessId();
  REQUIRE_FALSE(ProcessIsAlive(dead));
  const long live = static_cast<long>(getppid());
  REQUIRE(ProcessIsAlive(live));
  const fs::path stale = dir / (".seq.partial." + std::to_string(dead));
  fs::create_directories(stale / "lidar");
  std::ofstream(stale / "lidar" / "1.bin") << "x";
  const fs::path busy = dir / (".seq2.partial." + std::to_string(live));
  const fs::path mine = dir / (".seq3.partial." + std::to_string(static_cast<long>(getpid())));
  const fs::path other_kind = dir / (".map.staging." + std::to_string(dead));
  const fs::path not_hidden = dir / ("seq.partial." + std::to_string(dead));
  const fs::path not_pid = dir / ".seq.partial.12x";
  for (const auto& p : {busy, mine, other_kind, not_hidden, not_pid}) fs::create_directories(p);

  const auto removed = RemoveStaleWorkFolders(dir, "partial");
  REQUIRE(removed.size() == 1);
  CHECK(removed[0] == stale);
  CHECK_FALSE(fs::exists(stale));
  for (const auto& p : {busy, mine, other_kind, not_hidden, not_pid}) CHECK(fs::exists(p));
  CHECK(RemoveStaleWorkFolders(dir, "staging").size() == 1);
  CHECK_FALSE(fs::exists(other_kind));
  CHECK(RemoveStaleWorkFolders(dir / "missing", "partial").empty());
}

}  // namespace
}  // namespace whiteout
