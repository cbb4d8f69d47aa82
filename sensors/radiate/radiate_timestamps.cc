#include "sensors/radiate/radiate_timestamps.h"

#include <cctype>
#include <fstream>
#include <sstream>
#include <string>

namespace whiteout::radiate {
namespace {

bool AllDigits(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

}  // namespace

Result<FrameTime> ParseFrameTimeLine(const std::string& line, const std::string& where) {
  std::istringstream in(line);
  std::string frame_word, frame_str, time_word, time_str, extra;
  in >> frame_word >> frame_str >> time_word >> time_str;
  if (frame_word != "Frame:" || time_word != "Time:" || (in >> extra))
    return Error{where + ": expected \"Frame: <n> Time: <seconds>\", got \"" + line + "\""};
  if (!AllDigits(frame_str) || frame_str.size() > 9) return Error{where + ": bad frame number \"" + frame_str + "\""};
  const size_t dot = time_str.find('.');
  const std::string whole = time_str.substr(0, dot);
  std::string frac = dot == std::string::npos ? "" : time_str.substr(dot + 1);
  if (!AllDigits(whole) || whole.size() > 10 || (!frac.empty() && !AllDigits(frac)) || frac.size() > 9)
    return Error{where + ": bad time \"" + time_str + "\" (want decimal seconds, at most 9 decimals)"};
  frac.resize(9, '0');
  FrameTime ft;
  ft.frame = std::stoi(frame_str);
  ft.time_ns = std::stoll(whole) * 1'000'000'000LL + std::stoll(frac);
  return ft;
}

Result<std::vector<FrameTime>> ReadFrameTimes(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return Error{path.string() + ": cannot open"};
  std::vector<FrameTime> frames;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    auto ft = ParseFrameTimeLine(line, path.string() + ":" + std::to_string(line_no));
    if (!ft.ok()) return ft.error();
    if (!frames.empty() && ft->time_ns <= frames.back().time_ns)
      return Error{path.string() + ":" + std::to_string(line_no) + ": time does not increase"};
    frames.push_back(*ft);
  }
  if (frames.empty()) return Error{path.string() + ": no frame timestamps"};
  return frames;
}

}  // namespace whiteout::radiate
