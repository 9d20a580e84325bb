#include "binpick/sim/scan_dataset.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "binpick/cell/cell.h"
#include "binpick/core/error.h"
#include "binpick/objects/object_model.h"
#include "binpick/scene/scan.h"
#include "core/atomic_file.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::uintmax_t directory_bytes(const fs::path& dir) {
  std::uintmax_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) n += e.file_size();
  }
  return n;
}

}  // namespace

void save_simulated_scan(const std::string& dir, const SimulatedScan& scan, const std::vector<EstimateRecord>& records,
                         CloudEncoding encoding) {
  save_scan(dir, scan.scan, encoding);
  std::ostringstream out;
  out << "# What the simulated cell knows about this scan and the robot does not.\n";
  out << "parts:\n";
  for (size_t i = 0; i < scan.ground_truth_ids.size(); ++i) {
    const int id = scan.ground_truth_ids[i];
    const PartVisibility* v = scan.find_visibility(id);
    out << "  - {id: " << id << ", object: " << scan.scan.ground_truth[i].object
        << ", visible_fraction: " << number(v ? v->visible_fraction() : 0.0)
        << ", silhouette_pixels: " << (v ? v->silhouette_pixels : 0) << "}\n";
  }
  out << "estimates:" << (records.empty() ? " []" : "") << "\n";
  for (const EstimateRecord& r : records) {
    out << "  - {part: " << r.part_id << ", error: " << to_string(r.error);
    if (!r.confusion.empty()) out << ", confusion: \"" << r.confusion << "\"";
    out << ", translation_error: " << number(r.translation_error) << ", rotation_error: " << number(r.rotation_error)
        << "}\n";
  }
  write_file_atomically((fs::path(dir) / "sim.yaml").string(), out.str());
}

void ScanDatasetOptions::validate() const {
  if (scans < 1 || scans > 100000) throw InputError("scan dataset options", "scans", "must be in [1, 100000]");
  pile.validate();
  scanner.validate();
  estimator.validate();
}

ScanDatasetSummary write_scan_dataset(const Cell& cell, const std::vector<const ObjectModel*>& part_types,
                                      const std::string& out_dir, const ScanDatasetOptions& options) {
  options.validate();
  if (cell.scan_poses.empty()) throw InputError(cell.source, "scan_poses", "the cell has no scan pose");
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir, "", "cannot create the dataset directory: " + ec.message());

  // One generator for the pile (its own, inside the simulator) and one for scans and
  // estimates, both from the dataset seed.
  std::mt19937_64 seeder(options.seed);
  const std::uint64_t pile_seed = seeder(), sensor_seed = seeder();
  PileSimulator pile(cell, part_types, options.pile, pile_seed);
  const SimulatedScanner scanner(cell, options.scanner);
  const PoseEstimatorModel estimator(options.estimator);
  std::mt19937_64 rng(sensor_seed);

  ScanDatasetSummary summary;
  pile.fill();
  std::ostringstream index;
  index << "# Simulated scans (binpick sim layer); each directory is a recorded-scan directory.\n";
  index << "cell: " << cell.source << "\n";
  index << "seed: " << options.seed << "\n";
  index << "resolution: [" << scanner.intrinsics().width << ", " << scanner.intrinsics().height << "]\n";
  index << "parts_per_fill: " << pile.parts_per_fill() << "\n";
  index << "scans:\n";
  for (int i = 0; i < options.scans; ++i) {
    SimulatedScan scan = scanner.scan(pile, rng);
    std::vector<EstimateRecord> records = estimator.estimate(pile.parts(), scan, rng);
    if (options.on_scan) options.on_scan(i, scan, records);
    char name[16];
    std::snprintf(name, sizeof name, "%04d", i);
    const std::string dir = (fs::path(out_dir) / name).string();
    save_simulated_scan(dir, scan, records, options.encoding);
    summary.scan_dirs.push_back(dir);
    summary.estimates += static_cast<int>(records.size());
    index << "  - {dir: " << name << ", parts: " << pile.part_count() << ", estimates: " << records.size() << "}\n";
    // A successful pick of the best estimate; with none, the topmost part is cleared
    // away (as an operator would) so that the next scan differs.
    int picked = kNoHit;
    if (!records.empty()) {
      picked = records.front().part_id;
    } else if (pile.part_count() > 0) {
      const auto top = std::max_element(pile.parts().begin(), pile.parts().end(), [](const SimPart& a, const SimPart& b) {
        return a.base_from_object.translation().z() < b.base_from_object.translation().z();
      });
      picked = top->id;
    }
    if (picked != kNoHit) pile.remove(picked);
    if (pile.part_count() == 0) pile.fill();
  }
  write_file_atomically((fs::path(out_dir) / "dataset.yaml").string(), index.str());
  summary.fills = pile.fills();
  summary.bytes = directory_bytes(out_dir);
  return summary;
}

}  // namespace binpick
