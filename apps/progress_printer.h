// Progress of a long command (sim, odometry, teach, repeat) on stderr. On a terminal it
// rewrites one line with '\r'; into a file or a pipe it writes plain lines, at most one
// every 10 % of the frames or every 30 s, whichever comes first, and one for the last
// frame, so a log holds a few readable lines instead of one huge one.
#pragma once

#include <cstddef>
#include <cstdio>
#include <functional>
#include <string>

namespace whiteout::apps {

class ProgressPrinter {
 public:
  // Seconds on a monotonic clock.
  using Clock = std::function<double()>;

  // Writes to stderr, rewriting a line when stderr is a terminal (isatty).
  explicit ProgressPrinter(std::string label);
  // For tests: any stream, terminal or not, any clock.
  ProgressPrinter(std::string label, std::FILE* out, bool terminal, Clock now_s);

  // `done` of `total` frames are finished.
  void Update(size_t done, size_t total);
  // Ends the rewritten line on a terminal (nothing to do for plain lines). Idempotent.
  void Finish();

 private:
  std::string Line(size_t done, size_t total, double elapsed_s) const;

  std::string label_;
  std::FILE* out_;
  bool terminal_;
  Clock now_s_;
  double start_s_;
  double last_line_s_;
  size_t last_decile_ = 0;  // the 10 % step of the last plain line
  bool open_line_ = false;  // a '\r' line is on the terminal without its newline
  bool last_printed_ = false;
};

}  // namespace whiteout::apps
