#include "bench/depth_png.h"

#include <png.h>

#include <csetjmp>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "binpick/core/error.h"
#include "core/atomic_file.h"
#include "core/input_file.h"

namespace binpick::bench_internal {
namespace {

// libpng reports errors by longjmp. The functions below that call libpng keep only
// trivially destructible locals between setjmp and the calls that may jump, and hand
// errors back as text; exceptions are thrown outside.

struct MemoryReader {
  const unsigned char* data;
  size_t size;
  size_t offset;
};

void read_from_memory(png_structp png, png_bytep out, png_size_t count) {
  auto* r = static_cast<MemoryReader*>(png_get_io_ptr(png));
  if (r->offset + count > r->size) png_error(png, "the file ends early");
  std::memcpy(out, r->data + r->offset, count);
  r->offset += count;
}

struct ErrorText {
  char text[256];
};

void on_error(png_structp png, png_const_charp message) {
  auto* e = static_cast<ErrorText*>(png_get_error_ptr(png));
  std::snprintf(e->text, sizeof e->text, "%s", message);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

// Returns 0 and fills out (malloc'ed values the caller frees) or an error code with text.
int decode(const unsigned char* data, size_t size, int* width, int* height, std::uint16_t** values, ErrorText* err,
           int* bit_depth_out, int* colour_out) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, err, on_error, on_warning);
  if (!png) return 1;
  png_infop info = png_create_info_struct(png);
  MemoryReader reader{data, size, 0};
  // volatile: these change after setjmp and are read after a longjmp.
  std::uint16_t* volatile pixels = nullptr;
  png_bytep* volatile rows = nullptr;
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    std::free(pixels);
    std::free(rows);
    return 1;
  }
  png_set_read_fn(png, &reader, read_from_memory);
  png_read_info(png, info);
  const int w = static_cast<int>(png_get_image_width(png, info));
  const int h = static_cast<int>(png_get_image_height(png, info));
  *width = w;
  *height = h;
  *bit_depth_out = png_get_bit_depth(png, info);
  *colour_out = png_get_color_type(png, info);
  if (*bit_depth_out != 16 || *colour_out != PNG_COLOR_TYPE_GRAY) {
    png_destroy_read_struct(&png, &info, nullptr);
    return 2;
  }
  if (w <= 0 || h <= 0 || static_cast<size_t>(w) * static_cast<size_t>(h) > (size_t{1} << 26)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return 3;
  }
  if (png_get_interlace_type(png, info) != PNG_INTERLACE_NONE) png_set_interlace_handling(png);
  png_set_swap(png);  // PNG stores 16-bit samples big-endian
  png_read_update_info(png, info);
  pixels = static_cast<std::uint16_t*>(std::malloc(sizeof(std::uint16_t) * static_cast<size_t>(w) * h));
  rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * static_cast<size_t>(h)));
  if (!pixels || !rows) png_error(png, "out of memory");
  for (int r = 0; r < h; ++r) rows[r] = reinterpret_cast<png_bytep>(pixels + static_cast<size_t>(r) * w);
  png_read_image(png, const_cast<png_bytep*>(rows));
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::free(rows);
  *values = pixels;
  return 0;
}

struct MemoryWriter {
  unsigned char* data;
  size_t size;
  size_t capacity;
};

void write_to_memory(png_structp png, png_bytep in, png_size_t count) {
  auto* w = static_cast<MemoryWriter*>(png_get_io_ptr(png));
  if (w->size + count > w->capacity) {
    size_t cap = w->capacity ? w->capacity : 4096;
    while (cap < w->size + count) cap *= 2;
    auto* grown = static_cast<unsigned char*>(std::realloc(w->data, cap));
    if (!grown) png_error(png, "out of memory");
    w->data = grown;
    w->capacity = cap;
  }
  std::memcpy(w->data + w->size, in, count);
  w->size += count;
}

void flush_memory(png_structp) {}

int encode(const std::uint16_t* values, int width, int height, MemoryWriter* out, ErrorText* err) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, err, on_error, on_warning);
  if (!png) return 1;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return 1;
  }
  png_set_write_fn(png, out, write_to_memory, flush_memory);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 16, PNG_COLOR_TYPE_GRAY,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_swap(png);
  for (int r = 0; r < height; ++r) {
    png_write_row(png, reinterpret_cast<png_const_bytep>(values + static_cast<size_t>(r) * width));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return 0;
}

const char* colour_type_name(int colour) {
  switch (colour) {
    case PNG_COLOR_TYPE_GRAY: return "greyscale";
    case PNG_COLOR_TYPE_GRAY_ALPHA: return "greyscale with alpha";
    case PNG_COLOR_TYPE_RGB: return "RGB";
    case PNG_COLOR_TYPE_RGB_ALPHA: return "RGBA";
    case PNG_COLOR_TYPE_PALETTE: return "palette";
    default: return "unknown colour type";
  }
}

}  // namespace

DepthImage read_depth_png(const std::string& path) {
  const std::string bytes = read_input_file(path);
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0) {
    throw InputError(path, "", "not a PNG file");
  }
  ErrorText err{};
  int width = 0, height = 0, depth = 0, colour = 0;
  std::uint16_t* values = nullptr;
  const int rc = decode(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), &width, &height, &values,
                        &err, &depth, &colour);
  if (rc == 2) {
    throw InputError(path, "", "a depth image must be a 16-bit greyscale PNG; this one is " + std::to_string(depth) +
                                   "-bit " + colour_type_name(colour));
  }
  if (rc == 3) throw InputError(path, "", "implausible image size " + std::to_string(width) + " x " + std::to_string(height));
  if (rc != 0) throw InputError(path, "", std::string("unreadable PNG: ") + (err.text[0] ? err.text : "libpng error"));
  DepthImage image;
  image.width = width;
  image.height = height;
  image.values.assign(values, values + static_cast<size_t>(width) * height);
  std::free(values);
  return image;
}

void write_depth_png(const std::string& path, const DepthImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.values.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height)) {
    throw InputError(path, "", "depth image size does not match its values");
  }
  ErrorText err{};
  MemoryWriter out{nullptr, 0, 0};
  const int rc = encode(image.values.data(), image.width, image.height, &out, &err);
  std::string bytes;
  if (rc == 0) bytes.assign(reinterpret_cast<const char*>(out.data), out.size);
  std::free(out.data);
  if (rc != 0) throw InputError(path, "", std::string("cannot encode PNG: ") + err.text);
  write_file_atomically(path, bytes);
}

}  // namespace binpick::bench_internal

namespace binpick::bench_internal {

PointCloud cloud_from_depth(const DepthImage& depth, double fx, double fy, double cx, double cy, double depth_scale_mm) {
  PointCloud cloud;
  cloud.width = depth.width;
  cloud.height = depth.height;
  cloud.points.resize(depth.values.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const size_t i = static_cast<size_t>(v) * depth.width + u;
      const std::uint16_t d = depth.values[i];
      if (d == 0) {
        cloud.points[i] = Eigen::Vector3f(nan, nan, nan);
        continue;
      }
      const double z = d * depth_scale_mm / 1000.0;
      cloud.points[i] = Eigen::Vector3d((u - cx) * z / fx, (v - cy) * z / fy, z).cast<float>();
    }
  }
  return cloud;
}

}  // namespace binpick::bench_internal
