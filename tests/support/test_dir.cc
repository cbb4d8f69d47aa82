#include "tests/support/test_dir.h"

#include <cstdlib>

namespace whiteout::testing {

std::filesystem::path FreshTestDir(std::string_view name) {
  const char* tmp = std::getenv("TEST_TMPDIR");
  const std::filesystem::path dir = std::filesystem::path(tmp ? tmp : "/tmp") / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace whiteout::testing
