#include "binpick/scene/point_cloud.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <random>

#include "binpick/core/error.h"
#include "scene/scene_test_util.h"

namespace binpick {
namespace {

using binpick::testing::scratch_dir;
using binpick::testing::write_text;

// A 7 x 5 organised cloud with NaN pixels at seeded random places.
PointCloud organised_cloud_with_holes() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  PointCloud c;
  c.width = 7;
  c.height = 5;
  for (int i = 0; i < c.width * c.height; ++i) {
    if (i % 4 == 1) {
      c.points.push_back(Eigen::Vector3f::Constant(std::nanf("")));
    } else {
      c.points.emplace_back(u(rng), u(rng), 0.5f + u(rng));
    }
  }
  return c;
}

void expect_same_points(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    if (!a.points[i].allFinite()) {
      EXPECT_FALSE(b.points[i].allFinite()) << "point " << i << " should be NaN";
      continue;
    }
    EXPECT_LT((a.points[i] - b.points[i]).norm(), 1e-5f) << "point " << i;
  }
}

struct FormatCase {
  const char* file;
  CloudEncoding encoding;
  bool keeps_layout;
};

class CloudRoundTrip : public ::testing::TestWithParam<FormatCase> {};

TEST_P(CloudRoundTrip, KeepsNanPointsAndLayout) {
  const auto dir = scratch_dir();
  const std::string path = (dir / GetParam().file).string();
  const PointCloud cloud = organised_cloud_with_holes();
  write_point_cloud(path, cloud, GetParam().encoding);
  const PointCloud back = read_point_cloud(path);
  expect_same_points(cloud, back);
  if (GetParam().keeps_layout) {
    EXPECT_EQ(back.width, 7);
    EXPECT_EQ(back.height, 5);
    EXPECT_TRUE(back.is_organised());
  } else {
    EXPECT_EQ(back.width, 35);
    EXPECT_EQ(back.height, 1);
  }
  EXPECT_EQ(back.finite_count(), cloud.finite_count());
  // No temporary file is left behind.
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, CloudRoundTrip,
                         ::testing::Values(FormatCase{"a.pcd", CloudEncoding::kAscii, true},
                                           FormatCase{"b.pcd", CloudEncoding::kBinary, true},
                                           FormatCase{"c.pcd", CloudEncoding::kBinaryCompressed, true},
                                           FormatCase{"d.ply", CloudEncoding::kAscii, false},
                                           FormatCase{"e.ply", CloudEncoding::kBinary, false}));

TEST(PointCloudIo, ReadsHandWrittenOrganisedAsciiPcdWithNan) {
  const auto dir = scratch_dir();
  write_text(dir / "hand.pcd",
             "# .PCD v0.7 - Point Cloud Data file format\n"
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
             "WIDTH 3\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\nDATA ascii\n"
             "0.1 0.2 0.3\nnan nan nan\n0.4 0.5 0.6\n1 2 3\n-1 -2 -3\nnan nan nan\n");
  const PointCloud c = read_point_cloud((dir / "hand.pcd").string());
  ASSERT_EQ(c.points.size(), 6u);
  EXPECT_EQ(c.width, 3);
  EXPECT_EQ(c.height, 2);
  EXPECT_EQ(c.finite_count(), 4u);
  EXPECT_FALSE(c.points[1].allFinite());
  EXPECT_FLOAT_EQ(c.points[4].y(), -2.0f);
  EXPECT_FLOAT_EQ(c.points[2].z(), 0.6f);
}

TEST(PointCloudIo, MissingFileNamesThePath) {
  try {
    read_point_cloud("/nonexistent/cloud.pcd");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "/nonexistent/cloud.pcd");
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
  }
}

TEST(PointCloudIo, UnknownExtensionIsAnInputError) {
  const auto dir = scratch_dir();
  write_text(dir / "c.xyz", "1 2 3\n");
  EXPECT_THROW(read_point_cloud((dir / "c.xyz").string()), InputError);
  EXPECT_THROW(write_point_cloud((dir / "c.xyz").string(), organised_cloud_with_holes()), InputError);
}

TEST(PointCloudIo, GarbageFileIsAnInputError) {
  const auto dir = scratch_dir();
  write_text(dir / "bad.ply", "this is not a ply file\n");
  EXPECT_THROW(read_point_cloud((dir / "bad.ply").string()), InputError);
}

TEST(PointCloudIo, CompressedPlyIsRefused) {
  const auto dir = scratch_dir();
  EXPECT_THROW(write_point_cloud((dir / "c.ply").string(), organised_cloud_with_holes(), CloudEncoding::kBinaryCompressed),
               InputError);
}

TEST(PointCloudIo, LayoutThatDoesNotMatchThePointsIsRefused) {
  const auto dir = scratch_dir();
  PointCloud c = organised_cloud_with_holes();
  c.width = 6;
  EXPECT_THROW(write_point_cloud((dir / "c.pcd").string(), c), InputError);
}

// --- Headers that lie (each of these crashed Open3D's reader or was read short) -----

std::string file_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The error reading `contents` as `name` gives ("" when it reads).
std::string read_error(const std::string& name, const std::string& contents) {
  const auto dir = scratch_dir();
  std::ofstream(dir / name, std::ios::binary) << contents;
  try {
    read_point_cloud((dir / name).string());
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << "the message names the file: " << e.what();
    return e.what();
  }
  return "";
}

std::string written(const std::string& name, CloudEncoding encoding) {
  const auto dir = scratch_dir();
  write_point_cloud((dir / name).string(), organised_cloud_with_holes(), encoding);
  return file_text(dir / name);
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(PointCloudIo, TruncatedOrShortPcdIsRefusedNotReadShort) {
  const std::string binary = written("c.pcd", CloudEncoding::kBinary);
  ASSERT_EQ(read_error("c.pcd", binary), "");
  EXPECT_NE(read_error("c.pcd", binary.substr(0, binary.size() - 10)).find("truncated"), std::string::npos);
  EXPECT_NE(read_error("c.pcd", replaced(binary, "POINTS 35", "POINTS 1")).find("does not equal POINTS"), std::string::npos);
  const std::string ascii = written("a.pcd", CloudEncoding::kAscii);
  ASSERT_EQ(read_error("a.pcd", ascii), "");
  std::string short_ascii = ascii.substr(0, ascii.rfind('\n', ascii.size() - 2) + 1);
  EXPECT_NE(read_error("a.pcd", short_ascii).find("34 point lines"), std::string::npos);
}

TEST(PointCloudIo, AbsurdFieldSizesAndCountsAreRefusedBeforeOpen3dSeesThem) {
  const std::string compressed = written("z.pcd", CloudEncoding::kBinaryCompressed);
  ASSERT_EQ(read_error("z.pcd", compressed), "");
  EXPECT_NE(read_error("z.pcd", replaced(compressed, "SIZE 4 4 4", "SIZE 400000 4 4")).find("SIZE"), std::string::npos);
  EXPECT_NE(read_error("z.pcd", replaced(compressed, "COUNT 1 1 1", "COUNT 1000000 1 1")).find("COUNT"), std::string::npos);
  EXPECT_NE(read_error("z.pcd", replaced(compressed, "COUNT 1 1 1", "COUNT -1 1 1")).find("COUNT"), std::string::npos);
  EXPECT_NE(read_error("z.pcd", replaced(compressed, "SIZE 4 4 4", "SIZE -4 4 4")).find("SIZE"), std::string::npos);
  EXPECT_NE(read_error("z.pcd", replaced(compressed, "SIZE 4 4 4", "SIZE 1 1 1")).find("single float"), std::string::npos);
  // The compressed block's own sizes: one more byte declared than the file holds.
  std::string lying = compressed;
  const size_t data = lying.find("DATA binary_compressed\n") + std::string("DATA binary_compressed\n").size();
  lying[data] = static_cast<char>(static_cast<unsigned char>(lying[data]) + 1);
  EXPECT_NE(read_error("z.pcd", lying).find("compressed size"), std::string::npos);
}

TEST(PointCloudIo, PlyWhoseHeaderLiesAboutItsFormatIsRefused) {
  const std::string ascii = written("c.ply", CloudEncoding::kAscii);
  ASSERT_EQ(read_error("c.ply", ascii), "");
  EXPECT_NE(read_error("c.ply", replaced(ascii, "format ascii", "format binary_little_endian")), "");
  const std::string binary = written("b.ply", CloudEncoding::kBinary);
  ASSERT_EQ(read_error("b.ply", binary), "");
  EXPECT_NE(read_error("b.ply", binary.substr(0, binary.size() - 4)).find("fewer items"), std::string::npos);
}

}  // namespace
}  // namespace binpick
