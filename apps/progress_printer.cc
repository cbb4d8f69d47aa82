#include "apps/progress_printer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>

#include <fmt/format.h>

namespace whiteout::apps {

namespace {

constexpr int kBarWidth = 40;
constexpr double kPlainLineEveryS = 30.0;

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

ProgressPrinter::ProgressPrinter(std::string label)
    : ProgressPrinter(std::move(label), stderr, ::isatty(::fileno(stderr)) == 1, SteadySeconds) {}

ProgressPrinter::ProgressPrinter(std::string label, std::FILE* out, bool terminal, Clock now_s)
    : label_(std::move(label)),
      out_(out),
      terminal_(terminal),
      now_s_(std::move(now_s)),
      start_s_(now_s_()),
      last_line_s_(start_s_) {}

std::string ProgressPrinter::Line(size_t done, size_t total, double elapsed_s) const {
  const double eta_s = done ? elapsed_s / done * double(total - std::min(done, total)) : 0.0;
  const std::string counts = fmt::format("{}/{} frames, {:.0f} s elapsed", done, total, elapsed_s);
  if (!terminal_) {
    return fmt::format("{}: {}{}\n", label_, counts,
                       done < total ? fmt::format(", ~{:.0f} s left", eta_s) : std::string());
  }
  const double f = total ? std::min(1.0, double(done) / total) : 1.0;
  const int fill = int(f * kBarWidth);
  return fmt::format("\r{} [{}{}] {}, ~{:.0f} s left ", label_, std::string(fill, '#'),
                     std::string(kBarWidth - fill, '.'), counts, eta_s);
}

void ProgressPrinter::Update(size_t done, size_t total) {
  const double now = now_s_();
  const bool last = done >= total;
  if (terminal_) {
    std::fputs(Line(done, total, now - start_s_).c_str(), out_);
    std::fflush(out_);
    open_line_ = true;
    return;
  }
  if (last && last_printed_) return;
  const size_t decile = total ? done * 10 / total : 10;
  if (!last && decile <= last_decile_ && now - last_line_s_ < kPlainLineEveryS) return;
  std::fputs(Line(done, total, now - start_s_).c_str(), out_);
  std::fflush(out_);
  last_decile_ = decile;
  last_line_s_ = now;
  last_printed_ = last;
}

void ProgressPrinter::Finish() {
  if (!open_line_) return;
  std::fputs("\n", out_);
  std::fflush(out_);
  open_line_ = false;
}

}  // namespace whiteout::apps
