// The scans of a planning benchmark: a directory of binpick's recorded scans or a BOP
// dataset, opened once and read scan by scan (so a dataset of thousands of images never
// sits in memory at once).
//
// `dir` may be
//  - a binpick dataset: dataset.yaml listing scan directories (binpick_make_scans), or a
//    directory whose sub-directories hold scan.yaml (in name order), or one scan;
//  - a BOP split or scene: sub-directories with scene_camera.json (scenes in name
//    order, images by id), or one scene directory. The mapping file is `mapping_path`,
//    else binpick_mapping.yaml in `dir` or in its parent (a BOP dataset's root).
// Problems of single scans (a missing file, inconsistent image ids, a depth PNG of the
// wrong bit depth, an unknown object id) are not errors: open() lists them in skipped(),
// and load() throws InputError naming the file for the run to count and go on. A set
// with no usable scan is an InputError.
//
//   ScanSet set = ScanSet::open("benchmarks/data/platform1_bop", cell);
//   for (size_t i = 0; i < set.size(); ++i) Scan s = set.load(i);
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "binpick/cell/cell.h"
#include "binpick/scene/scan.h"

namespace binpick {

struct BopMapping;

enum class ScanFormat { kBinpick, kBop };
const char* to_string(ScanFormat format);

struct SkippedScan {
  std::string name;
  std::string reason;
};

class ScanSet {
 public:
  static ScanSet open(const std::string& dir, const Cell& cell, const std::string& mapping_path = "");
  ~ScanSet();
  ScanSet(ScanSet&&) noexcept;
  ScanSet& operator=(ScanSet&&) noexcept;

  ScanFormat format() const;
  const std::string& dir() const;
  size_t size() const;
  // "0003" for a binpick scan directory, "000001/000042" (scene/image) for BOP.
  const std::string& name(size_t i) const;
  // Thread-safe. Throws InputError naming the file and key when the scan is unusable.
  Scan load(size_t i) const;
  // Scans found unusable while opening (reason names the file).
  const std::vector<SkippedScan>& skipped() const;
  // The binpick objects the scans' estimates name (from the mapping for BOP, from each
  // scan.yaml otherwise), sorted.
  const std::vector<std::string>& object_names() const;
  // The mapping file used and its contents (BOP only; nullptr otherwise).
  const std::string& mapping_file() const;
  const BopMapping* mapping() const;

 private:
  ScanSet();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace binpick
