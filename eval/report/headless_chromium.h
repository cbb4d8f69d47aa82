// Debian's Chromium run headless on a local page: the DOM after the page's scripts ran
// (--dump-dom) and a screenshot. Used to check the report in a real browser and to take
// PNG copies of its plots. Started with the flags this machine's closed network needs
// (no background networking, component updates or sync) and a fresh empty profile.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "core/base/result.h"

namespace whiteout::eval::report {

// $WHITEOUT_CHROMIUM, else /usr/bin/chromium when it exists.
std::optional<std::filesystem::path> FindChromium();

struct ChromiumOptions {
  std::filesystem::path chromium;     // from FindChromium()
  std::filesystem::path profile_dir;  // created empty; removed afterwards
  int width = 1280, height = 2400;
  int timeout_s = 120;
};

// The serialized DOM of file://<page><url_suffix> (e.g. "#png").
Result<std::string> DumpDom(const std::filesystem::path& page, const std::string& url_suffix,
                            const ChromiumOptions& options);

Status Screenshot(const std::filesystem::path& page, const std::filesystem::path& png,
                  const ChromiumOptions& options);

// The text of the element with this id in a dumped DOM (HTML entities decoded).
Result<std::string> ElementText(const std::string& dom, const std::string& id);

}  // namespace whiteout::eval::report
