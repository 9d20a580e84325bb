// 16-bit depth images as PNG files (the BOP format's depth maps), read and written with
// libpng. Internal header (png.h stays out of binpick's headers).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace binpick::bench_internal {

struct DepthImage {
  int width = 0, height = 0;
  std::vector<std::uint16_t> values;  // row-major; 0 = no measurement
};

// Reads a single-channel 16-bit PNG. Throws InputError(path, "", ...) when the file is
// missing or unreadable, is not a PNG, or is not 16-bit greyscale (the message names the
// bit depth and colour type found).
DepthImage read_depth_png(const std::string& path);

// Writes a 16-bit greyscale PNG atomically. Throws InputError(path, "", ...) on failure.
void write_depth_png(const std::string& path, const DepthImage& image);

}  // namespace binpick::bench_internal

#include "binpick/scene/point_cloud.h"

namespace binpick::bench_internal {

// Back-projects a depth image (OpenCV pinhole: pixel (u, v) centred at (u, v)) into an
// organised cloud in metres: z = value * depth_scale_mm / 1000, x = (u - cx) z / fx,
// y = (v - cy) z / fy; 0 becomes a NaN point.
PointCloud cloud_from_depth(const DepthImage& depth, double fx, double fy, double cx, double cy, double depth_scale_mm);

}  // namespace binpick::bench_internal
