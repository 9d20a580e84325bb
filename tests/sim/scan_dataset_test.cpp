#include "binpick/sim/scan_dataset.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "binpick/core/error.h"
#include "binpick/scene/bin_map.h"
#include "binpick/scene/scan.h"
#include "sim_test_util.h"
#include "support/scratch.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;
using testing::platform1;
using testing::t_part;

fs::path fresh_dir(const std::string& tag) {
  const fs::path dir = testing::scratch_dir(tag);
  fs::remove(dir);  // the writer creates it
  return dir;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ScanDataset, SimulatedScansLoadAsRecordedScansWithGroundTruth) {
  const fs::path dir = fresh_dir("dataset");
  ScanDatasetOptions o;
  o.scans = 3;
  o.seed = 5;
  o.scanner.downsample = 4;
  const ScanDatasetSummary s = write_scan_dataset(platform1(), {&t_part()}, dir.string(), o);
  ASSERT_EQ(s.scan_dirs.size(), 3u);
  EXPECT_GT(s.estimates, 0);
  EXPECT_LT(s.bytes, 3u * 250u * 1024u);  // 160 x 120 clouds
  EXPECT_TRUE(fs::exists(dir / "dataset.yaml"));
  int previous_parts = -1;
  for (const std::string& d : s.scan_dirs) {
    const Scan scan = load_scan(d);
    EXPECT_EQ(scan.cloud.width, 160);
    EXPECT_EQ(scan.cloud.height, 120);
    EXPECT_GT(scan.cloud.finite_count(), 10000u);
    EXPECT_FALSE(scan.ground_truth.empty());
    EXPECT_EQ(scan.ground_truth[0].object, "t_part");
    EXPECT_EQ(scan.ground_truth[0].frame, PoseFrame::kBase);
    for (const ObjectPose& e : scan.estimates) EXPECT_EQ(e.frame, PoseFrame::kSensor);
    // One part fewer after each pick.
    const int parts = static_cast<int>(scan.ground_truth.size());
    if (previous_parts >= 0) {
      EXPECT_EQ(parts, previous_parts - 1);
    }
    previous_parts = parts;
    // The same path as a real scan: calibration, then the bin map.
    const BinMap map = BinMap::build(scan.cloud, scan.base_from_sensor(platform1().sensor.calibration.sensor_pose),
                                     platform1().bin);
    EXPECT_EQ(map.status(), BinMapStatus::kOk);
    EXPECT_GT(map.stats().points_in_volume, 10000u);
    const std::string sim = read_text(fs::path(d) / "sim.yaml");
    EXPECT_NE(sim.find("visible_fraction"), std::string::npos);
  }
  // Same seed, same files.
  const fs::path again = fresh_dir("dataset_again");
  write_scan_dataset(platform1(), {&t_part()}, again.string(), o);
  EXPECT_EQ(read_text(dir / "0002" / "scan.yaml"), read_text(again / "0002" / "scan.yaml"));
  EXPECT_EQ(read_text(dir / "0002" / "cloud.pcd"), read_text(again / "0002" / "cloud.pcd"));
  fs::remove_all(dir);
  fs::remove_all(again);
}

TEST(ScanDataset, BadOptionsAreReported) {
  ScanDatasetOptions o;
  o.scans = 0;
  try {
    write_scan_dataset(platform1(), {&t_part()}, fresh_dir("bad").string(), o);
    FAIL() << "no error for 0 scans";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "scans");
  }
  o = ScanDatasetOptions{};
  o.scanner.downsample = 40;
  EXPECT_THROW(o.validate(), InputError);
}

}  // namespace
}  // namespace binpick
