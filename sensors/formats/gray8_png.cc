#include "sensors/formats/gray8_png.h"

#include <opencv2/imgcodecs.hpp>

namespace whiteout::sensors {

Result<cv::Mat> ReadGray8Png(const std::filesystem::path& png, const std::string& layout) {
  const std::string where = png.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(png, ec)) return Error{where + ": no such file"};
  cv::Mat img;
  try {
    img = cv::imread(where, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return Error{where + ": cannot decode PNG: " + e.what()};
  }
  if (img.empty()) return Error{where + ": cannot decode as an image"};
  if (img.type() != CV_8UC1)
    return Error{where + ": expected an 8-bit single-channel PNG (" + layout + "), got " +
                 std::to_string(img.channels()) + " channel(s) of depth code " +
                 std::to_string(img.depth())};
  return img;
}

}  // namespace whiteout::sensors
