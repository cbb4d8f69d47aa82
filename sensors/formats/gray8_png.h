// An 8-bit single-channel PNG (a polar radar image) read with OpenCV; every failure is an
// error naming the file: missing, undecodable, or not 8-bit grey (`layout` names what was
// expected, e.g. "MulRan polar").
#pragma once

#include <opencv2/core.hpp>

#include <filesystem>
#include <string>

#include "core/base/result.h"

namespace whiteout::sensors {

Result<cv::Mat> ReadGray8Png(const std::filesystem::path& png, const std::string& layout);

}  // namespace whiteout::sensors
