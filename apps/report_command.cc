// whiteout report DIR --out FILE.html [--gt DIR] [--png]
// One self-contained page of a results folder (the layout `whiteout demo` writes; see
// eval/report/results_folder.h): odometry, localization, maps, the paper's tables beside
// whiteout's, the run's configuration. With --png, headless Chromium also renders each
// plot to FILE_plots/<plot>.png.
#include <fmt/core.h>

#include <unistd.h>

#include <filesystem>
#include <vector>
#include <string>

#include "apps/cli_args.h"
#include "core/base/atomic_file.h"
#include "eval/report/headless_chromium.h"
#include "eval/report/report_page.h"

namespace whiteout::apps {
namespace {

namespace fs = std::filesystem;

// "data:image/png;base64,...." -> bytes.
Result<std::string> DecodePngDataUrl(const std::string& url) {
  static const std::string kPrefix = "data:image/png;base64,";
  if (url.rfind(kPrefix, 0) != 0) return Error{"not a PNG data URL"};
  std::string out;
  int bits = 0, value = 0;
  for (size_t i = kPrefix.size(); i < url.size(); ++i) {
    const char c = url[i];
    int d;
    if (c >= 'A' && c <= 'Z') d = c - 'A';
    else if (c >= 'a' && c <= 'z') d = c - 'a' + 26;
    else if (c >= '0' && c <= '9') d = c - '0' + 52;
    else if (c == '+') d = 62;
    else if (c == '/') d = 63;
    else if (c == '=') break;
    else return Error{"bad base64 character"};
    value = (value << 6) | d;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((value >> bits) & 0xff);
    }
  }
  return out;
}

// The page's render result lists {"name":..,"data":"data:image/png;base64,.."} per plot.
Result<int> WritePlotPngs(const fs::path& page, const fs::path& dir) {
  auto chromium = eval::report::FindChromium();
  if (!chromium) return Error{"no Chromium (/usr/bin/chromium; `./whiteout setup` installs it)"};
  eval::report::ChromiumOptions options;
  options.chromium = *chromium;
  options.profile_dir = fs::temp_directory_path() / ("whiteout-report-" + std::to_string(::getpid()));
  auto dom = eval::report::DumpDom(page, "#png", options);
  if (!dom.ok()) return dom.error();
  auto text = eval::report::ElementText(*dom, "render-result");
  if (!text.ok()) return Error{page.string() + ": " + text.error().message};
  std::error_code ec;
  fs::create_directories(dir, ec);
  int written = 0;
  // The JSON is the page's own: names are plot ids, data are base64 URLs (no escapes).
  size_t at = text->find("\"png\":");
  while (at != std::string::npos) {
    const size_t name_at = text->find("{\"name\":\"", at);
    if (name_at == std::string::npos) break;
    const size_t name_end = text->find('"', name_at + 9);
    const size_t data_at = text->find("\"data\":\"", name_end);
    if (name_end == std::string::npos || data_at == std::string::npos) break;
    const size_t data_end = text->find('"', data_at + 8);
    std::string name = text->substr(name_at + 9, name_end - name_at - 9);
    for (char& c : name)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
    auto png = DecodePngDataUrl(text->substr(data_at + 8, data_end - data_at - 8));
    if (!png.ok()) return Error{"plot " + name + ": " + png.error().message};
    if (Status s = WriteFileAtomically(dir / (name + ".png"), *png); !s.ok()) return s.error();
    ++written;
    at = data_end;
  }
  return written;
}

}  // namespace

int RunReportCommand(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"out", true, true, "HTML page to write (one file, opens offline)"},
      {"gt", true, false, "folder of the sequences' ground truth (default DIR/sim)"},
      {"png", false, false, "also render every plot to <out stem>_plots/<plot>.png (Chromium)"},
  };
  // The results folder comes first, without an option name: `whiteout report out/demo ...`.
  std::string dir_arg;
  std::vector<char*> rest(argv, argv + argc);
  if (argc > 1 && std::string(argv[1]).rfind("--", 0) != 0) {
    dir_arg = argv[1];
    rest.erase(rest.begin() + 1);
  }
  auto args = CliArgs::Parse(static_cast<int>(rest.size()), rest.data(), specs);
  if (!args.ok()) {
    fmt::print(stderr, "{}\n", args.error().message);
    return 2;
  }
  if (args->help_requested()) {
    fmt::print("whiteout report DIR --out FILE.html\n{}", CliArgs::Usage("report", specs));
    return 0;
  }
  if (dir_arg.empty()) {
    fmt::print(stderr, "report: give the results folder first (e.g. whiteout report out/demo "
                       "--out out/demo/report.html)\n");
    return 2;
  }
  eval::report::ResultsFolder folder;
  folder.root = dir_arg;
  folder.gt_root = args->Get("gt") ? fs::path(*args->Get("gt")) : folder.root / "sim";
  std::error_code ec;
  if (!fs::is_directory(folder.root, ec)) {
    fmt::print(stderr, "report: {}: no such folder\n", folder.root.string());
    return 1;
  }
  const fs::path out = *args->Get("out");
  if (Status s = eval::report::WriteReport(folder, out); !s.ok()) {
    fmt::print(stderr, "report: {}\n", s.error().message);
    return 1;
  }
  fmt::print("wrote {} ({:.2f} MB)\n", out.string(), fs::file_size(out, ec) * 1e-6);
  if (args->Has("png")) {
    fs::path dir = out;
    dir.replace_extension();
    dir += "_plots";
    auto n = WritePlotPngs(out, dir);
    if (!n.ok()) {
      fmt::print(stderr, "report: PNG copies: {}\n", n.error().message);
      return 1;
    }
    fmt::print("wrote {} plots to {}\n", *n, dir.string());
  }
  return 0;
}

}  // namespace whiteout::apps
