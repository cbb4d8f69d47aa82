#include "sensors/boreas/internal/file_io.h"
#include "tests/support/test_dir.h"

#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace whiteout::boreas::internal {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const char* name) { return testing::FreshTestDir(name); }

TEST_CASE("whole-file read returns every byte") {
  const fs::path dir = TempDir("file_io_read");
  std::string bytes = "abc";
  bytes.push_back('\0');
  bytes += "\xff\x01tail";
  {
    std::ofstream out(dir / "x.bin", std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  const auto back = ReadFileBytes(dir / "x.bin");
  REQUIRE(back.ok());
  CHECK(*back == bytes);
}

TEST_CASE("reading a missing file names it") {
  const fs::path dir = TempDir("file_io_missing");
  const auto r = ReadFileBytes(dir / "nope.bin");
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("nope.bin") != std::string::npos);
  CHECK(r.error().message.find("does not exist") != std::string::npos);
}

TEST_CASE("stamps parse from file names and bad names are errors") {
  CHECK(*StampFromFileName("/a/b/1628184886518266.bin", ".bin") == 1628184886518266);
  CHECK(*StampFromFileName("0.png", ".png") == 0);
  CHECK(FileNameForStamp(1628184886518266, ".bin") == "1628184886518266.bin");
  for (const char* bad : {"x.bin", "12a.bin", ".bin", "-5.bin", "12.png", "99999999999999999999.bin",
                          "1.5.bin"}) {
    const auto r = StampFromFileName(bad, ".bin");
    CAPTURE(bad);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find(bad) != std::string::npos);
    CHECK(r.error().message.find("bad file name") != std::string::npos);
  }
}

}  // namespace
}  // namespace whiteout::boreas::internal
