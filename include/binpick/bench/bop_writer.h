// Writes simulated scans as a BOP dataset (bench/bop_dataset.h) together with the same
// images in binpick's own scan format: the benchmark data generator.
//
// out_dir/
//   binpick_mapping.yaml           obj_id -> object, world = the robot base
//   models/obj_000001.ply          the object meshes in mm; models/models_info.json
//   test/000001/                   one BOP scene: scene_camera.json, scene_gt.json,
//                                  scene_gt_info.json, depth/000000.png, ...
//   binpick/                       the same images as binpick scan directories
//                                  (dataset.yaml, 0000, 0001, ...)
// The depth is quantised to depth_scale_mm, as a 16-bit sensor delivers it, and the
// binpick clouds are back-projected from the same quantised depth, so both formats hold
// the same points. Estimates in both are the ground-truth poses of the parts whose
// visible fraction reaches min_visible_fraction, scored by that fraction (what the BOP
// reader makes of scene_gt.json and scene_gt_info.json): planning on either gives the
// same plan.
//
//   BopExportOptions o;  o.scans.scans = 10;
//   write_bop_dataset(cell, {&t_part}, "benchmarks/data/platform1", o);
#pragma once

#include <string>
#include <vector>

#include "binpick/sim/scan_dataset.h"

namespace binpick {

struct BopExportOptions {
  ScanDatasetOptions scans;          // its on_scan hook is taken by the writer
  double depth_scale_mm = 0.1;       // mm per PNG unit: 0.1 mm steps up to 6.5 m
  double min_visible_fraction = 0.5;
};

struct BopExportSummary {
  ScanDatasetSummary binpick;  // the binpick/ scan directories
  int images = 0;
  std::string mapping_file;
};

BopExportSummary write_bop_dataset(const Cell& cell, const std::vector<const ObjectModel*>& part_types,
                                   const std::string& out_dir, const BopExportOptions& options = {});

}  // namespace binpick
