#include "sensors/formats/gray8_png.h"

#include <libdeflate.h>
#include <png.h>
#include <zlib.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <vector>

namespace whiteout::sensors {
namespace {

constexpr unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

uint32_t BigEndian32(const char* p) {
  const auto* u = reinterpret_cast<const unsigned char*>(p);
  return uint32_t{u[0]} << 24 | uint32_t{u[1]} << 16 | uint32_t{u[2]} << 8 | uint32_t{u[3]};
}

std::string Describe(const PngLayout& l) {
  return std::to_string(l.channels) + " channel(s) of " + std::to_string(l.bit_depth) +
         " bits" + (l.palette ? " (palette)" : "");
}

// A non-interlaced 8-bit grey PNG decoded whole: its image data inflated in one call by
// libdeflate, about twice zlib's speed (a simulated Navtech scan: 400 rows of 3371 bytes),
// and the rows unfiltered here. nullopt: a layout this path leaves to libpng (interlaced).
std::optional<Result<cv::Mat>> DecodeWholeGray8(std::string_view bytes, const PngLayout& l,
                                                const std::string& name) {
  if (bytes.size() > 28 && bytes[28] != 0) return std::nullopt;  // Adam7 interlace
  std::string data;  // the IDAT chunks' contents, in order: one zlib stream
  bool ended = false;
  for (size_t at = 8; !ended;) {
    if (at + 12 > bytes.size()) return Error{name + ": cannot decode PNG (the file is truncated)"};
    const uint32_t length = BigEndian32(bytes.data() + at);
    if (length > bytes.size() - at - 12)
      return Error{name + ": cannot decode PNG (the file is truncated)"};
    const std::string_view type = bytes.substr(at + 4, 4);
    const char* body = bytes.data() + at + 8;
    if (libdeflate_crc32(0, bytes.data() + at + 4, length + 4) != BigEndian32(body + length))
      return Error{name + ": cannot decode PNG (CRC error in its " + std::string(type) + " chunk)"};
    if (type == "IDAT") data.append(body, length);
    ended = type == "IEND";
    at += 12 + length;
  }
  const size_t row_bytes = static_cast<size_t>(l.width) + 1;  // a filter byte, then the row
  // Filled whole by the inflate (checked below), so not zeroed first: 1.35 MB a radar scan.
  const size_t raw_size = row_bytes * static_cast<size_t>(l.height);
  const std::unique_ptr<uint8_t[]> raw(new uint8_t[raw_size]);
  thread_local std::unique_ptr<libdeflate_decompressor, void (*)(libdeflate_decompressor*)>
      inflater(libdeflate_alloc_decompressor(), libdeflate_free_decompressor);
  if (!inflater) return Error{name + ": cannot decode PNG (libdeflate could not start)"};
  size_t produced = 0;
  const libdeflate_result r = libdeflate_zlib_decompress(inflater.get(), data.data(), data.size(),
                                                         raw.get(), raw_size, &produced);
  if (r == LIBDEFLATE_INSUFFICIENT_SPACE || (r == LIBDEFLATE_SUCCESS && produced != raw_size))
    return Error{name + ": cannot decode PNG (its image data is not " +
                 std::to_string(l.height) + " rows of " + std::to_string(l.width) + " bytes)"};
  if (r != LIBDEFLATE_SUCCESS) return Error{name + ": cannot decode PNG (corrupt image data)"};
  cv::Mat img(l.height, l.width, CV_8UC1);
  const size_t w = static_cast<size_t>(l.width);
  const std::vector<uint8_t> zeros(w, 0);
  for (int y = 0; y < l.height; ++y) {
    const uint8_t* in = raw.get() + static_cast<size_t>(y) * row_bytes;
    uint8_t* out = img.ptr<uint8_t>(y);
    const uint8_t* up = y > 0 ? img.ptr<uint8_t>(y - 1) : zeros.data();
    const uint8_t filter = in[0];
    ++in;
    // The five filters of the PNG specification (section 9), one byte a pixel.
    switch (filter) {
      case 0: std::memcpy(out, in, w); break;
      case 1:
        out[0] = in[0];
        for (size_t x = 1; x < w; ++x) out[x] = static_cast<uint8_t>(in[x] + out[x - 1]);
        break;
      case 2:
        for (size_t x = 0; x < w; ++x) out[x] = static_cast<uint8_t>(in[x] + up[x]);
        break;
      case 3:
        out[0] = static_cast<uint8_t>(in[0] + (up[0] >> 1));
        for (size_t x = 1; x < w; ++x)
          out[x] = static_cast<uint8_t>(in[x] + ((out[x - 1] + up[x]) >> 1));
        break;
      case 4:
        out[0] = static_cast<uint8_t>(in[0] + up[0]);
        for (size_t x = 1; x < w; ++x) {
          const int a = out[x - 1], b = up[x], c = up[x - 1];
          const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
          const int predictor = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
          out[x] = static_cast<uint8_t>(in[x] + predictor);
        }
        break;
      default:
        return Error{name + ": cannot decode PNG (row " + std::to_string(y) +
                     " has filter type " + std::to_string(filter) + ", not 0-4)"};
    }
  }
  return img;
}

}  // namespace

Result<PngLayout> ReadPngLayout(std::string_view bytes, const std::string& name) {
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kPngSignature, 8) != 0) {
    return Error{name + ": not a PNG file (bad signature)"};
  }
  // The PNG specification puts IHDR first: length 13, "IHDR", width, height, bit depth,
  // colour type, compression, filter, interlace.
  if (bytes.size() < 8 + 8 + 13 || BigEndian32(bytes.data() + 8) != 13 ||
      std::memcmp(bytes.data() + 12, "IHDR", 4) != 0) {
    return Error{name + ": cannot decode PNG (no IHDR header chunk)"};
  }
  PngLayout l;
  const uint32_t w = BigEndian32(bytes.data() + 16), h = BigEndian32(bytes.data() + 20);
  if (w == 0 || h == 0 || w > 1u << 24 || h > 1u << 24) {
    return Error{name + ": cannot decode PNG (size " + std::to_string(w) + " x " +
                 std::to_string(h) + ")"};
  }
  l.width = static_cast<int>(w);
  l.height = static_cast<int>(h);
  l.bit_depth = static_cast<unsigned char>(bytes[24]);
  switch (static_cast<unsigned char>(bytes[25])) {
    case 0: l.channels = 1; break;
    case 2: l.channels = 3; break;
    case 3: l.channels = 1; l.palette = true; break;
    case 4: l.channels = 2; break;
    case 6: l.channels = 4; break;
    default:
      return Error{name + ": cannot decode PNG (colour type " +
                   std::to_string(static_cast<unsigned char>(bytes[25])) + ")"};
  }
  return l;
}

Result<cv::Mat> DecodeGray8Png(std::string_view bytes, const std::string& name,
                               const std::string& layout) {
  auto l = ReadPngLayout(bytes, name);
  if (!l.ok()) return l.error();
  if (l->channels != 1 || l->bit_depth != 8 || l->palette) {
    return Error{name + ": expected an 8-bit single-channel PNG (" + layout + "), got " +
                 Describe(*l)};
  }
  if (auto whole = DecodeWholeGray8(bytes, *l, name)) return std::move(*whole);
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) {
    return Error{name + ": cannot decode PNG: " + image.message};
  }
  image.format = PNG_FORMAT_GRAY;  // already grey: no conversion
  cv::Mat img(static_cast<int>(image.height), static_cast<int>(image.width), CV_8UC1);
  if (!png_image_finish_read(&image, nullptr, img.data, static_cast<png_int_32>(img.step[0]),
                             nullptr)) {
    const std::string why = image.message;
    png_image_free(&image);
    return Error{name + ": cannot decode PNG: " + why};
  }
  return img;
}

Result<cv::Mat> ReadGray8Png(const std::filesystem::path& png, const std::string& layout) {
  const std::string where = png.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(png, ec)) return Error{where + ": no such file"};
  std::ifstream in(png, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) return Error{where + ": cannot read the file"};
  return DecodeGray8Png(bytes, where, layout);
}

Result<std::string> EncodeGray8Png(const cv::Mat& img, const std::string& name) {
  if (img.type() != CV_8UC1 || img.empty()) {
    return Error{name + ": PNG encoding needs a non-empty 8-bit single-channel image"};
  }
  // libpng's full interface: its simplified writer has no zlib settings and takes 2.5x as
  // long on a Navtech scan. These are OpenCV's PNG defaults (zlib level 1, run-length
  // strategy, the Sub filter), so the files are the same bytes as OpenCV wrote them.
  struct Sink {
    std::string bytes;
    std::string error;
  } sink;
  png_structp png = png_create_write_struct(
      PNG_LIBPNG_VER_STRING, &sink,
      [](png_structp p, png_const_charp message) {
        static_cast<Sink*>(png_get_error_ptr(p))->error = message;
        png_longjmp(p, 1);
      },
      [](png_structp, png_const_charp) {});
  if (png == nullptr) return Error{name + ": PNG encoding failed: libpng could not start"};
  png_infop info = png_create_info_struct(png);
  // No C++ object with a destructor may be created between setjmp and the last libpng call.
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return Error{name + ": PNG encoding failed: " + sink.error};
  }
  png_set_write_fn(
      png, &sink,
      [](png_structp p, png_bytep data, size_t n) {
        static_cast<Sink*>(png_get_io_ptr(p))->bytes.append(reinterpret_cast<char*>(data), n);
      },
      [](png_structp) {});
  png_set_IHDR(png, info, static_cast<png_uint_32>(img.cols), static_cast<png_uint_32>(img.rows),
               8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 1);
  png_set_compression_strategy(png, Z_RLE);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_write_info(png, info);
  for (int r = 0; r < img.rows; ++r) png_write_row(png, img.ptr<png_byte>(r));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return std::move(sink.bytes);
}

}  // namespace whiteout::sensors
