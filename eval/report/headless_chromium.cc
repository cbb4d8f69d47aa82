#include "eval/report/headless_chromium.h"

#include <cstdio>
#include <cstdlib>
#include <vector>

namespace whiteout::eval::report {
namespace {

namespace fs = std::filesystem;

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string FileUrl(const fs::path& page) {
  std::error_code ec;
  const fs::path abs = fs::absolute(page, ec);
  std::string url = "file://";
  for (const char c : abs.string()) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
      url += c;
    } else {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", u);
      url += buf;
    }
  }
  return url;
}

// Runs chromium with `extra` flags on the page; stdout is returned, stderr discarded
// (Chromium logs there freely).
Result<std::string> Run(const ChromiumOptions& o, const std::vector<std::string>& extra,
                        const std::string& url) {
  std::error_code ec;
  fs::remove_all(o.profile_dir, ec);
  fs::create_directories(o.profile_dir, ec);
  if (ec) return Error{o.profile_dir.string() + ": cannot create the profile folder: " + ec.message()};
  std::string cmd = "timeout " + std::to_string(o.timeout_s) + " " + ShellQuote(o.chromium.string());
  for (const char* flag : {"--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                           "--no-first-run", "--disable-background-networking",
                           "--disable-component-update", "--disable-sync",
                           "--hide-scrollbars", "--allow-file-access-from-files"})
    cmd += std::string(" ") + flag;
  cmd += " " + ShellQuote("--user-data-dir=" + o.profile_dir.string());
  cmd += " " + ShellQuote("--window-size=" + std::to_string(o.width) + "," + std::to_string(o.height));
  for (const auto& f : extra) cmd += " " + ShellQuote(f);
  cmd += " " + ShellQuote(url) + " 2>/dev/null";
  std::FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return Error{"cannot start " + o.chromium.string()};
  std::string out;
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  const int status = ::pclose(pipe);
  fs::remove_all(o.profile_dir, ec);
  if (status != 0)
    return Error{o.chromium.string() + " on " + url + " failed (exit status " +
                 std::to_string(status) + ")"};
  return out;
}

}  // namespace

std::optional<fs::path> FindChromium() {
  if (const char* env = std::getenv("WHITEOUT_CHROMIUM"); env && *env) return fs::path(env);
  std::error_code ec;
  if (fs::exists("/usr/bin/chromium", ec)) return fs::path("/usr/bin/chromium");
  return std::nullopt;
}

Result<std::string> DumpDom(const fs::path& page, const std::string& url_suffix,
                            const ChromiumOptions& options) {
  // The page draws synchronously; the budget only lets the load event settle.
  return Run(options, {"--dump-dom", "--virtual-time-budget=5000"}, FileUrl(page) + url_suffix);
}

Status Screenshot(const fs::path& page, const fs::path& png, const ChromiumOptions& options) {
  std::error_code ec;
  const fs::path abs = fs::absolute(png, ec);
  auto run = Run(options, {"--screenshot=" + abs.string(), "--virtual-time-budget=5000"},
                 FileUrl(page));
  if (!run.ok()) return run.error();
  if (!fs::exists(abs, ec) || fs::file_size(abs, ec) == 0)
    return Error{options.chromium.string() + " wrote no screenshot " + abs.string()};
  return Ok{};
}

Result<std::string> ElementText(const std::string& dom, const std::string& id) {
  const std::string key = "id=\"" + id + "\"";
  const size_t at = dom.find(key);
  if (at == std::string::npos) return Error{"the page has no element #" + id};
  const size_t open = dom.find('>', at);
  const size_t close = dom.find('<', open);
  if (open == std::string::npos || close == std::string::npos)
    return Error{"element #" + id + " is not closed"};
  std::string raw = dom.substr(open + 1, close - open - 1), out;
  for (size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] != '&') {
      out += raw[i];
      continue;
    }
    const size_t semi = raw.find(';', i);
    const std::string ent = raw.substr(i, semi - i + 1);
    if (ent == "&amp;") out += '&';
    else if (ent == "&lt;") out += '<';
    else if (ent == "&gt;") out += '>';
    else if (ent == "&quot;") out += '"';
    else if (ent == "&#39;") out += '\'';
    else if (ent == "&nbsp;") out += ' ';
    else { out += '&'; continue; }
    i = semi;
  }
  return out;
}

}  // namespace whiteout::eval::report
