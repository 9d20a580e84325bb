// Shared fixtures of the bench tests: scratch directories and small generated datasets
// (the bundled cells and parts come from the sim tests' fixtures).
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "binpick/bench/bop_writer.h"
#include "binpick/cell/cell.h"
#include "binpick/objects/object_model.h"
#include "sim/sim_test_util.h"  // platform1(), t_part(), source_path()
#include "support/scratch.h"    // scratch_dir(tag): a fresh directory per test and process

namespace binpick::testing {

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A small generated dataset: BOP in `dir`, binpick twin in dir/binpick.
inline BopExportSummary make_small_dataset(const std::filesystem::path& dir, int scans, std::uint64_t seed = 3) {
  BopExportOptions o;
  o.scans.scans = scans;
  o.scans.seed = seed;
  return write_bop_dataset(platform1(), {&t_part()}, dir.string(), o);
}

}  // namespace binpick::testing
