// Simulated scans in the recorded-scan format (scene/scan.h), with ground truth, and
// small seeded datasets of them for the planning benchmarks.
//
// A simulated scan directory holds what a recorded one holds (scan.yaml: cloud, flange
// pose, estimates in the sensor frame, ground truth in the base frame; the cloud file)
// plus sim.yaml, which says what the scene layer cannot know: the part id and
// visibility behind each ground-truth entry and what each estimate really is:
//   parts:     [{id: 3, object: t_part, visible_fraction: 0.93, silhouette_pixels: 1012}]
//   estimates: [{part: 3, error: none, translation_error: 0.0011, rotation_error: 0.02}]
//
// A dataset is out_dir/dataset.yaml (cell, seed, options, scan list) and out_dir/0000,
// 0001, ...: a pile is filled, scanned, the best-scored estimate's part is picked (taken
// out, the pile re-settles, refilled when empty) and the next scan taken. Clouds are
// binary PCD at the sensor resolution divided by scanner.downsample (4 by default:
// 160 x 120, 225 KiB per scan, a pixel about 3.5 mm wide on platform 1's bin floor,
// finer than the 5 mm map voxels). Compression does not pay: the depth noise leaves
// LZF little to find (a 320 x 240 cloud shrinks from 900 to 870 KiB).
//
//   ScanDatasetOptions o;
//   o.scans = 20;
//   ScanDatasetSummary s = write_scan_dataset(cell, {&t_part}, "data/scans_p1", o);
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "binpick/scene/point_cloud.h"
#include "binpick/sim/pile_simulator.h"
#include "binpick/sim/pose_estimator_model.h"
#include "binpick/sim/simulated_scanner.h"

namespace binpick {

// Writes dir/scan.yaml, the cloud and dir/sim.yaml (creates dir). `records` are the
// pose-estimation model's records for scan.scan.estimates (may be empty when there are
// no estimates). Throws InputError naming the file when writing fails.
void save_simulated_scan(const std::string& dir, const SimulatedScan& scan, const std::vector<EstimateRecord>& records,
                         CloudEncoding encoding = CloudEncoding::kBinaryCompressed);

struct ScanDatasetOptions {
  int scans = 20;
  std::uint64_t seed = 1;
  PileOptions pile;
  ScannerOptions scanner = [] {
    ScannerOptions o;
    o.downsample = 4;
    return o;
  }();
  PoseErrorOptions estimator;
  CloudEncoding encoding = CloudEncoding::kBinary;
  // Called for every scan before it is saved (and before the pick that follows it); may
  // change the scan and its estimate records, e.g. to quantise the depth as a 16-bit
  // sensor does, or to export the scan in another format too (bench/bop_writer.h).
  std::function<void(int index, SimulatedScan& scan, std::vector<EstimateRecord>& records)> on_scan;

  // Throws InputError("scan dataset options", <field>, ...), and validates the parts.
  void validate() const;
};

struct ScanDatasetSummary {
  std::vector<std::string> scan_dirs;  // absolute or as given under out_dir
  std::uintmax_t bytes = 0;            // all files written
  int fills = 0;                       // piles dropped
  int estimates = 0;                   // over all scans
};

ScanDatasetSummary write_scan_dataset(const Cell& cell, const std::vector<const ObjectModel*>& part_types,
                                      const std::string& out_dir, const ScanDatasetOptions& options = {});

}  // namespace binpick
