#include "apps/progress_printer.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace whiteout::apps {
namespace {

// Runs `frames` updates, one every `seconds_per_frame`, and returns what was written.
std::string Run(bool terminal, size_t frames, double seconds_per_frame) {
  char* buf = nullptr;
  size_t size = 0;
  std::FILE* out = open_memstream(&buf, &size);
  REQUIRE(out != nullptr);
  double now = 100.0;
  {
    ProgressPrinter p("teach", out, terminal, [&] { return now; });
    for (size_t i = 1; i <= frames; ++i) {
      now += seconds_per_frame;
      p.Update(i, frames);
    }
    p.Finish();
    p.Finish();
  }
  std::fclose(out);
  std::string text(buf, size);
  std::free(buf);
  return text;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST_CASE("into a file: a plain line every 10 % of the frames and one for the last") {
  const std::string text = Run(false, 1000, 0.01);
  CHECK(text.find('\r') == std::string::npos);
  const auto lines = Lines(text);
  REQUIRE(lines.size() == 10);
  CHECK(lines[0] == "teach: 100/1000 frames, 1 s elapsed, ~9 s left");
  CHECK(lines[4] == "teach: 500/1000 frames, 5 s elapsed, ~5 s left");
  CHECK(lines.back() == "teach: 1000/1000 frames, 10 s elapsed");
}

TEST_CASE("into a file: slow frames give a line every 30 s between the 10 % steps") {
  // 50 frames of 4 s: 10 % is 5 frames = 20 s, so the steps come first; 20 frames of 40 s:
  // each frame passes 30 s, so every frame gets a line.
  CHECK(Lines(Run(false, 50, 4.0)).size() == 10);
  const auto slow = Lines(Run(false, 20, 40.0));
  CHECK(slow.size() == 20);
  // 1000 frames of 1 s: 10 % is 100 s, so a line every 30 s (frames 30, 60, 90), then 100.
  const auto lines = Lines(Run(false, 1000, 1.0));
  REQUIRE(lines.size() >= 4);
  CHECK(lines[0] == "teach: 30/1000 frames, 30 s elapsed, ~970 s left");
  CHECK(lines[1] == "teach: 60/1000 frames, 60 s elapsed, ~940 s left");
  CHECK(lines[3] == "teach: 100/1000 frames, 100 s elapsed, ~900 s left");
  CHECK(lines.back() == "teach: 1000/1000 frames, 1000 s elapsed");
  CHECK(lines.size() <= 1000 / 30 + 10 + 1);
}

TEST_CASE("into a file: a run of fewer than 10 frames prints each, the last once") {
  const auto lines = Lines(Run(false, 3, 0.5));
  REQUIRE(lines.size() == 3);
  CHECK(lines[2] == "teach: 3/3 frames, 2 s elapsed");
}

TEST_CASE("on a terminal: one line rewritten with \\r, ended once by Finish") {
  const std::string text = Run(true, 4, 1.0);
  CHECK(std::count(text.begin(), text.end(), '\r') == 4);
  CHECK(std::count(text.begin(), text.end(), '\n') == 1);
  CHECK(text.back() == '\n');
  CHECK(text.find("\rteach [##########..............................] 1/4 frames, 1 s elapsed, ~3 s left ") == 0);
  CHECK(text.find("4/4 frames, 4 s elapsed, ~0 s left \n") != std::string::npos);
}

TEST_CASE("nothing printed: Finish writes nothing") {
  CHECK(Run(true, 0, 1.0).empty());
  CHECK(Run(false, 0, 1.0).empty());
}

}  // namespace
}  // namespace whiteout::apps
